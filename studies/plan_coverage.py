"""How wide a band of bar orientations does one fixed behaviour hold? Each open-loop plan
that studies/bar_plans.py found for one yaw (results/studies/bar_plans.csv) is replayed on
§4.2 bars at every 5 deg of starting yaw, 0-175, at the middle density (150 kg/m^3), in
today's default world. An evolved §4.2 controller misses one band of about 60 deg
(RESULTS.md, §4.2): if one plan, which senses nothing, holds a band that wide, then covering
the half turn takes only a few behaviours, and the question is whether a controller can
choose among them by touch. Writes results/studies/plan_coverage.csv (a row per plan and
yaw; about 5-10 minutes on one core):

    python studies/plan_coverage.py
"""
import ast
import csv
import sys
from itertools import combinations
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import world  # noqa: E402
from studies import write_csv  # noqa: E402
from studies.bar_plans import DENSITY, OUT as PLANS, trial_of  # noqa: E402

OUT = ROOT / "results" / "studies" / "plan_coverage.csv"
YAWS = [5.0 * k for k in range(36)]     # deg, the half turn every 5 deg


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


def coverage(plans: dict, yaws=YAWS, w=None) -> list:
    """A row per plan and starting yaw: whether the plan holds that bar after the plane goes."""
    w = w or world.World(world.Physics())
    return [dict(plan_for_yaw=found_for, yaw=yaw,
                 held=int(trial_of(keyframes, w, yaw, DENSITY).gp("held")))
            for found_for, keyframes in plans.items() for yaw in yaws]


def held_yaws(rows) -> dict:
    """{plan: the set of starting yaws it holds}."""
    held = {}
    for r in rows:
        held.setdefault(r["plan_for_yaw"], set())
        if r["held"]:
            held[r["plan_for_yaw"]].add(r["yaw"])
    return held


def main():
    rows = coverage(read_plans())
    write_csv(OUT, rows)
    held = held_yaws(rows)
    print("plan found for yaw: the starting yaws (every 5 deg) it holds at 150 kg/m^3")
    for found_for, yaws in held.items():
        line = "".join("#" if y in yaws else "." for y in YAWS)
        print(f"{found_for:5.0f}  {line}  {len(yaws):2d} of {len(YAWS)}")
    best = max(combinations(held, 2), key=lambda pair: len(held[pair[0]] | held[pair[1]]))
    print(f"the best two plans ({best[0]:.0f} and {best[1]:.0f}) hold "
          f"{len(held[best[0]] | held[best[1]])} of {len(YAWS)}; all of them "
          f"{len(set().union(*held.values()))}")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
