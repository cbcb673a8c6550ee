"""Can this arm grasp a §4.3 cube anywhere in the area? The evolved §4.3 controllers hold most
cubes near the area's middle and few near its x edges (RESULTS.md, §4.3). For the middle of
each band that studies/regions.py counts (x near, middle, far; z side, middle, side) and for
the area's four corners, a short random search (bar_plans.climb, as for the bars) finds an
open-loop plan (world.Keyframes, no sensing) that lifts a 20 cm cube there and holds it
after the plane goes, in §4.3's world (gravity 0.25, base twist 195). The first search
starts from world.SCRIPTED_GRASP (made for a cube at x 1.0 m, z 0); each of the others from
the plan found for its neighbour nearer the middle, and, where none of three searches from
it holds, three more from the nearest plan found so far (from that one only where the
neighbour found none). Each plan found is then tried on cubes at the same place at yaw 0, 45
and 90 deg and at §4.3's lightest and heaviest density. Not a controller: a plan that knows
where the cube is, and so the test of whether the edges the evolved controllers miss are
within this arm's reach. Writes results/studies/cube_plans.csv (about 40 minutes on one core
that shares the machine with a run):

    python studies/cube_plans.py
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import world  # noqa: E402
from studies import bar_plans, no_arguments, write_csv  # noqa: E402

OUT = ROOT / "results" / "studies" / "cube_plans.csv"
EXPERIMENT = grasp.EXPERIMENTS["4.3"]
SIDE = 0.20                             # m, §4.3's cube
YAW, DENSITY = 45.0, 300.0              # deg, kg/m^3: the middle of §4.3's 0-90 and 100-500
RESTARTS = 3                            # searches at most for one place
EVALUATIONS = 300                       # trials a search may spend
# (x, z) in m, and the place whose plan the search starts from (None: SCRIPTED_GRASP). The
# bands' middles (regions.py: x 0.75-0.875, 0.875-1.125, 1.125-1.25; z -0.5 to -0.25,
# -0.25-0.25, 0.25-0.5), the far band last (it is reached from the z sides' plans
# too), then the corners, a centimetre inside the area.
PLACES = {
    (1.0, 0.0): None,
    (0.8125, 0.0): (1.0, 0.0), (1.0, -0.375): (1.0, 0.0), (1.0, 0.375): (1.0, 0.0),
    (0.8125, -0.375): (0.8125, 0.0), (0.8125, 0.375): (0.8125, 0.0),
    (1.1875, -0.375): (1.0, -0.375), (1.1875, 0.375): (1.0, 0.375), (1.1875, 0.0): (1.0, 0.0),
    (0.76, -0.49): (0.8125, -0.375), (0.76, 0.49): (0.8125, 0.375),
    (1.24, -0.49): (1.1875, -0.375), (1.24, 0.49): (1.1875, 0.375),
}


def trial_of(keyframes, w, x: float, z: float, yaw: float = YAW, density: float = DENSITY):
    cube = world.Trial("cube", (SIDE,), density, yaw, x=x, z=z)
    return grasp.run_trial(w, world.Keyframes(keyframes), cube, EXPERIMENT.steps,
                           EXPERIMENT.remove_at)


def plan(arm) -> tuple:
    return bar_plans.plan(arm, world.SCRIPTED_GRASP)


def search(place, w, start, seed: int):
    """bar_plans.climb for a cube at `place` (x, z), from the arm angles `start`."""
    x, z = place            # a stream per place: mm, z shifted by 1 m (seeds must be >= 0)
    rng = np.random.default_rng([seed, round(1000 * x), round(1000 * z) + 1000])
    return bar_plans.climb(lambda arm: bar_plans.score(trial_of(plan(arm), w, x, z)), start,
                           rng, EVALUATIONS)


def name(place) -> str:
    return f"x {place[0]:.3f}, z {place[1]:+.3f}"


def main():
    w = world.World(EXPERIMENT.physics())
    scripted = bar_plans.moved_arm(world.SCRIPTED_GRASP)
    held_arms, rows = {}, []
    for place, parent in PLACES.items():
        # the neighbour's plan first (if it held); if none holds from it, the nearest plan
        # found so far
        if parent is None:
            starts = [("SCRIPTED_GRASP", scripted)]
        elif parent in held_arms:
            starts = [(name(parent), held_arms[parent])]
        else:
            starts = []
        nearest = sorted(held_arms, key=lambda p: np.hypot(p[0] - place[0], p[1] - place[1]))
        starts += [(name(p), held_arms[p]) for p in nearest if p != parent][:1]
        starts = starts or [("SCRIPTED_GRASP", scripted)]     # nothing held yet
        arm, spent, found_from = bar_plans.find(lambda s, seed: search(place, w, s, seed),
                                                starts, RESTARTS, EVALUATIONS)
        if spent >= 0:
            held_arms[place] = arm
        keyframes = plan(arm)
        tries = {f"yaw {yaw:.0f}, {density:.0f} kg/m^3": trial_of(keyframes, w, *place, yaw,
                                                                   density)
                 for yaw in (0.0, 45.0, 90.0) for density in (100.0, 500.0)}
        held = [k for k, out in tries.items() if out.gp("held")]
        x, z = place
        rows.append(dict(x=x, z=z, held_after_evaluations=spent, searched_from=found_from or "",
                         held_of_6_there=len(held), held_there="; ".join(held),
                         plan=repr(keyframes)))
        print(f"x {x:.3f} m, z {z:+.3f} m: " +
              (f"held after {spent} evaluations (from {found_from}'s plan)" if spent >= 0 else
               f"not held in {len(starts) * RESTARTS * EVALUATIONS} evaluations") +
              f"; the plan holds {len(held)} of the 6 cubes there at yaw 0, 45, 90 and "
              f"density 100, 500", flush=True)
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
