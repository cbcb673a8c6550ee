"""How wide a band of bar orientations does one fixed behaviour hold? Each open-loop plan
that studies/bar_plans.py found for one yaw (results/studies/bar_plans.csv) is replayed on
§4.2 bars at every 5 deg of starting yaw, 0-175, at the middle density (150 kg/m^3), in
§4.2's world (base twist 210). An evolved §4.2 controller misses one band of about 60 deg
(RESULTS.md, §4.2): if one plan, which senses nothing, holds a band that wide, then covering
the half turn takes only a few behaviours, and the question is whether a controller can
choose among them by what it senses. Then, to ask whether a wider single movement is near, a
random search mutates the arm's angles of the two widest plans (MUTANTS each, scored on 12
yaws, every 15 deg) and keeps a mutant that holds as many or more. Writes
results/studies/plan_coverage.csv (a row per plan and yaw; `searched` is 1 in the rows of a
plan the search made from the plan found for `plan_for_yaw`; about 30 minutes on one core
that shares the machine with a run, nearly all of it the search):

    python studies/plan_coverage.py
"""
import ast
import csv
import sys
from itertools import combinations
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import numpy as np  # noqa: E402

import world  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402
from studies.bar_plans import (DENSITY, EXPERIMENT, OUT as PLANS, moved_arm, plan,  # noqa: E402
                               trial_of)

OUT = ROOT / "results" / "studies" / "plan_coverage.csv"
YAWS = [5.0 * k for k in range(36)]     # deg, the half turn every 5 deg
COARSE = [15.0 * k + 7.5 for k in range(12)]    # deg, the search's yaws (none of YAWS)
MUTANTS = 300                           # plans each search tries


def read_plans(path: Path = PLANS) -> dict:
    """{yaw the plan was found for: its keyframes} from bar_plans.py's CSV."""
    if not path.exists():
        sys.exit(f"{path} is missing: run `python studies/bar_plans.py` first")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    try:
        return {float(r["yaw"]): ast.literal_eval(r["plan"]) for r in rows
                if int(r["held_after_evaluations"]) >= 0}
    except (KeyError, ValueError, SyntaxError) as e:
        sys.exit(f"{path} is not bar_plans.py's table ({e!r}): run "
                 f"`python studies/bar_plans.py` again to rewrite it")


def coverage(plans: dict, yaws=YAWS, w=None, searched: int = 0) -> list:
    """A row per plan and starting yaw: whether the plan holds that bar after the plane goes."""
    w = w or world.World(EXPERIMENT.physics())
    return [dict(plan_for_yaw=found_for, searched=searched, yaw=yaw,
                 held=int(trial_of(keyframes, w, yaw, DENSITY).gp("held")))
            for found_for, keyframes in plans.items() for yaw in yaws]


def held_yaws(rows) -> dict:
    """{(plan_for_yaw, searched): the set of starting yaws that plan holds}."""
    held = {}
    for r in rows:
        held.setdefault((r["plan_for_yaw"], r["searched"]), set())
        if r["held"]:
            held[(r["plan_for_yaw"], r["searched"])].add(r["yaw"])
    return held


def widen(keyframes, w, seed: int, mutants: int = MUTANTS):
    """The keyframes of a random search from `keyframes`: each mutant moves some of the
    arm's angles at bar_plans' keyframes (sigma 6 or 15 deg, in turn), and is kept when it
    holds as many of the COARSE bars or more (ties broken by the bars' heights)."""
    def score(arm):
        outs = [trial_of(plan(arm), w, yaw, DENSITY) for yaw in COARSE]
        return sum(o.gp("held") for o in outs) + 0.01 * sum(min(o.height, 0.6) for o in outs)

    rng = np.random.default_rng(seed)
    arm = moved_arm(keyframes)
    best = score(arm)
    for i in range(mutants):
        sigma = 6.0 if i % 2 == 0 else 15.0
        mutant = arm + rng.normal(0.0, sigma, arm.shape) * (rng.random(arm.shape) < 0.3)
        s = score(mutant)
        if s >= best:
            arm, best = mutant, s
    return plan(arm)


def main():
    plans = read_plans()
    w = world.World(EXPERIMENT.physics())
    rows = coverage(plans, w=w)
    widest = sorted(held_yaws(rows).items(), key=lambda kv: -len(kv[1]))[:2]
    for (found_for, _), _ in widest:
        wider = widen(plans[found_for], w, seed=int(found_for))
        rows += coverage({found_for: wider}, w=w, searched=1)
    write_csv(OUT, rows)
    held = held_yaws(rows)
    print("plan (found for yaw): the starting yaws, every 5 deg, it holds at 150 kg/m^3")
    for (found_for, searched), yaws in held.items():
        line = "".join("#" if y in yaws else "." for y in YAWS)
        name = f"{'searched from ' if searched else ''}{found_for:.0f}"
        print(f"{name:>17}  {line}  {len(yaws):2d} of {len(YAWS)}")
    found = [p for p in held if not p[1]]                      # bar_plans.py's own plans
    best = max(combinations(found, 2), key=lambda pair: len(held[pair[0]] | held[pair[1]]))
    print(f"the best two of bar_plans.py's ({best[0][0]:.0f} and {best[1][0]:.0f}) hold "
          f"{len(held[best[0]] | held[best[1]])} of {len(YAWS)}; all of them "
          f"{len(set().union(*(held[p] for p in found)))}")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
