"""Can this arm grasp a §4.2 bar at every orientation? For one starting yaw in each 30 deg
band, a short random search finds an open-loop plan (world.Keyframes, no sensing) that lifts
the bar and holds it after the plane goes, in §4.2's world (gravity 0.25, base twist 210:
EXPERIMENT.physics(), the world the evolved §4.2 controllers ran in). The searches go round
the half turn, yaw 0, 15, 45, ..., 165, each starting from the plan the one before ended
with (the first from world.SCRIPTED_BAR_GRASP, made for yaw 0 at gravity 0.5), and change
the arm's six angles at its three keyframes; a mutant is kept when it scores as well or
better (10 for a held bar, plus the bar's height up to 0.6 m and 0.001 a finger touch). A
search that finds no held plan in its evaluations starts again from the same plan with other
random numbers, twice at most, and then, three times at most, from the plan found nearest
round the half turn (bar_plans.csv's searched_from). Each plan found is then tried on bars 5
deg either side and at §4.2's lightest and heaviest density. Not a controller: a plan that
knows the yaw in advance, and so the proof that a band the evolved controllers miss
(RESULTS.md, §4.2) is there to be grasped. Writes results/studies/bar_plans.csv (10-40
minutes on one core):

    python studies/bar_plans.py
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import world  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402

OUT = ROOT / "results" / "studies" / "bar_plans.csv"
YAWS = (0.0, 15.0, 45.0, 75.0, 105.0, 135.0, 165.0)  # deg: SCRIPTED_BAR_GRASP's, then the
                                                    # middle of each 30 deg band
RESTARTS = 3                            # searches at most for one yaw
EVALUATIONS = 400                       # trials a search may spend
DENSITY = 150.0                         # kg/m^3, the middle of §4.2's 100-200
EXPERIMENT = grasp.EXPERIMENTS["4.2"]
STEPS, REMOVE_AT = EXPERIMENT.steps, EXPERIMENT.remove_at
MOVED = (1, 2, 4)                       # SCRIPTED_BAR_GRASP's keyframes whose arm angles change:
                                        # down beside the bar, closing (the same), lifting
LOW = np.array([r[0] for r in world.JOINT_RANGES_DEG], dtype=float)
HIGH = np.array([r[1] for r in world.JOINT_RANGES_DEG], dtype=float)


def plan(arm: np.ndarray, scripted=world.SCRIPTED_BAR_GRASP) -> tuple:
    """`scripted` (SCRIPTED_BAR_GRASP, or SCRIPTED_GRASP: the same five keyframes) with the
    arm's six angles of keyframes 1, 2 (and 3, where the fingers close without the arm
    moving) and 4 taken from `arm` (3 x 6, deg)."""
    frames = [np.array(angles, dtype=float) for _, angles in scripted]
    for row, k in zip(arm, MOVED):
        frames[k][:6] = row
    frames[3][:6] = frames[2][:6]
    return tuple((step, tuple(np.clip(a, LOW, HIGH).tolist()))
                 for (step, _), a in zip(scripted, frames))


def moved_arm(keyframes) -> np.ndarray:
    """The arm's six angles at the MOVED keyframes of `keyframes` (3 x 6, deg): what plan()
    takes back."""
    return np.array([keyframes[k][1][:6] for k in MOVED], dtype=float)


def trial_of(keyframes, w, yaw: float, density: float = DENSITY):
    bar = world.Trial("bar", grasp.BAR_SIZE, density, yaw)
    return grasp.run_trial(w, world.Keyframes(keyframes), bar, STEPS, REMOVE_AT)


def score(out) -> float:
    return 10.0 * out.gp("held") + min(out.height, 0.6) + 0.001 * out.touches


def search(yaw: float, w, start, seed: int):
    """(arm angles, score, mutants evaluated before the plan first held, or -1) of one search
    of EVALUATIONS mutants for a bar at `yaw`, from the arm angles `start` (3 x 6 deg)."""
    return climb(lambda arm: score(trial_of(plan(arm), w, yaw)), start,
                 np.random.default_rng([seed, int(yaw)]), EVALUATIONS)


def climb(scored, start, rng, evaluations: int):
    """The random search itself: mutate some of the arm angles (3 x 6 deg, from `start`),
    keep a mutant that `scored` as well or better. (arm, score, mutants evaluated before
    the plan first held (score >= 10), or -1)."""
    arm = np.array(start, dtype=float)
    best, found = scored(arm), -1
    for evaluation in range(evaluations):
        if found < 0 and best >= 10.0:
            found = evaluation
        sigma = 4.0 if best >= 10.0 else 12.0            # deg; finer once it holds
        mutant = arm + rng.normal(0.0, sigma, arm.shape) * (rng.random(arm.shape) < 0.3)
        s = scored(mutant)
        if s >= best:
            arm, best = mutant, s
    if found < 0 and best >= 10.0:
        found = evaluations
    return arm, best, found


def find(search_from, starts: list, restarts: int = RESTARTS, evaluations: int = EVALUATIONS):
    """Search from each (name, arm angles) of `starts` in turn, `restarts` times each with
    other random numbers (`search_from(arm, seed)` is one search of `evaluations` mutants),
    until a plan holds. (arm, evaluations spent before it first held or -1, the name of the
    start that found it or None); when none holds, the arm is the first start's last
    search's."""
    spent, failed = 0, None
    for k, (name, start) in enumerate(starts):
        for attempt in range(restarts):
            arm, best, found = search_from(start, k * restarts + attempt)
            if found >= 0:
                return arm, spent + found, name
            spent += evaluations
            if k == 0:
                failed = arm
    return failed, -1, None


def main():
    w = world.World(EXPERIMENT.physics())
    rows, held_arms = [], {}
    start, previous = ("SCRIPTED_BAR_GRASP", moved_arm(world.SCRIPTED_BAR_GRASP)), None
    for yaw in YAWS:
        # the yaw before's plan first; if none holds from it, the nearest other plan found so
        # far round the half turn (for 165 deg: 0, 15 deg away)
        nearest = sorted(held_arms, key=lambda y: min(abs(y - yaw), 180 - abs(y - yaw)))
        starts = [start] + [(f"yaw {y:.0f}", held_arms[y]) for y in nearest
                            if y != previous][:1]
        arm, spent, found_from = find(lambda s, seed: search(yaw, w, s, seed), starts)
        if spent >= 0:
            held_arms[yaw] = arm
        keyframes = plan(arm)
        tries = {f"yaw {yaw + dy:.0f}, {density:.0f} kg/m^3": trial_of(keyframes, w, yaw + dy,
                                                                         density)
                 for dy in (-5.0, 0.0, 5.0) for density in (100.0, DENSITY, 200.0)}
        held = [name for name, out in tries.items() if out.gp("held")]
        rows.append(dict(yaw=yaw, held_after_evaluations=spent, searched_from=found_from or "",
                         held_of_9_nearby=len(held), nearby_held="; ".join(held),
                         plan=repr(keyframes)))
        print(f"yaw {yaw:3.0f}: " + (f"held after {spent} evaluations (from {found_from}'s plan)"
                                      if spent >= 0 else
                                      f"not held in {len(starts) * RESTARTS * EVALUATIONS} "
                                      f"evaluations")
              + f"; the plan holds {len(held)} of the 9 bars at yaw +-5 deg and density 100, "
              f"150, 200", flush=True)
        start, previous = (f"yaw {yaw:.0f}", arm), yaw   # the next yaw's search starts here
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
