"""The instructors' figures of ASSIGNMENTS.md that need no evolution: the shipped controllers
replayed in changed worlds (exercise 2), without some of their inputs (exercise 3), with
their memory taken away (exercise 5), on cylinders, an object they never met (exercise 6,
whose reference solution this file holds), seven §4.2 controllers' bars counted by their
starting orientation (exercise 7), and two §4.3 controllers' cubes moved (exercise 8).
Writes results/studies/assignments.csv; run from the repository root (about 25 minutes on
one core):

    python studies/assignments.py        # every exercise
    python studies/assignments.py 7      # exercise 7 again; the other rows are kept
"""
import csv
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import figures  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
import world  # noqa: E402

OUT = ROOT / "results" / "studies" / "assignments.csv"


def outcomes(setup, make_controller, trials, w=None) -> list:
    """The Outcome of each of `trials` with a fresh `make_controller()` in `setup`'s world."""
    w = w or world.World(setup.physics)
    return [grasp.run_trial(w, make_controller(), trial, setup.steps, setup.remove_at,
                            setup.experiment.sensors) for trial in trials]


def held(setup, make_controller, trials, w=None) -> int:
    """Test trials of `trials` that `make_controller()` holds (A7) in `setup`'s world."""
    return sum(out.gp(setup.gp) for out in outcomes(setup, make_controller, trials, w))


def shipped(exp):
    genome, saved = runs.load_genome(ROOT / "results" / f"best-{exp}.npz")
    return genome, grasp.setup_from_dict(saved)


def exercise_2(rows):
    genome, setup = shipped("4.1")
    tests = grasp.test_trials("4.1", 100)
    make = lambda s: (lambda: grasp.controller_for(s, genome))
    worlds = [("as evolved", {})]
    worlds += [(f"gravity {g}", dict(gravity=g)) for g in (0.225, 0.275)]
    worlds += [(f"friction {f}", dict(friction=f)) for f in (0.6, 0.8)]
    worlds += [(f"motor gain {k}", dict(motor_gain=k)) for k in (9.0, 11.0)]
    for name, change in worlds:
        s = dataclasses.replace(setup, physics=dataclasses.replace(setup.physics, **change))
        rows.append(("2", f"shipped 4.1, {name}", held(s, make(s), tests)))
        print(rows[-1], flush=True)
    for dx, dz in ((0.02, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.0, -0.02)):
        moved = [dataclasses.replace(t, x=t.x + dx, z=t.z + dz) for t in tests]
        rows.append(("2", f"shipped 4.1, objects moved dx {dx:+} dz {dz:+}",
                     held(setup, make(setup), moved)))
        print(rows[-1], flush=True)


def exercise_3(rows):
    for exp in ("4.1", "4.3"):
        genome, setup = shipped(exp)
        tests = grasp.test_trials(exp, 100)
        for silence in ("none", "contact", "proprio"):
            s = dataclasses.replace(setup, silence=silence)
            rows.append(("3", f"shipped {exp}, silence {silence}",
                         held(s, lambda: grasp.controller_for(s, genome), tests)))
            print(rows[-1], flush=True)


def exercise_5(rows):
    genome, setup = shipped("4.3")
    tests = grasp.test_trials("4.3", 100)
    net = grasp.controller_for(setup, genome)
    rows.append(("5", "shipped 4.3, tau of the 4 internal neurons",
                 " ".join(f"{t:.2f}" for t in net.tau)))
    print(rows[-1], flush=True)
    for name, tau in (("tau as evolved", net.tau.copy()), ("tau 0 (no memory)", np.zeros(4))):
        def make(tau=tau):
            n = grasp.controller_for(setup, genome)
            n.tau, n.keep = tau, 1.0 - tau
            return n
        rows.append(("5", f"shipped 4.3, {name}", held(setup, make, tests)))
        print(rows[-1], flush=True)


class CylinderWorld(world.World):
    """The reference solution of exercise 6: World.add_object learns a standing cylinder."""

    def add_object(self, trial):
        if trial.shape != "cylinder":
            return super().add_object(trial)
        c = self.client
        radius, height = trial.size
        shape = c.createCollisionShape(world.pybullet.GEOM_CYLINDER, radius=radius, height=height)
        # PyBullet's cylinder stands along its local Z; turned about X it stands along Y (up)
        orientation = world.pybullet.getQuaternionFromEuler((-math.pi / 2, 0.0, 0.0))
        mass = trial.density * math.pi * radius ** 2 * height
        body = c.createMultiBody(mass, shape, -1, (trial.x, height / 2, trial.z), orientation)
        c.changeDynamics(body, -1, lateralFriction=math.sqrt(self.physics.friction))
        return body


@dataclasses.dataclass(frozen=True)
class Cylinder(world.Trial):
    def half_height(self):
        return self.size[1] / 2


def exercise_6(rows):
    genome, setup = shipped("4.1")
    rng = np.random.default_rng(6)
    for radius_range, height_range in (((0.075, 0.10), (0.15, 0.20)),
                                       ((0.10, 0.15), (0.20, 0.30))):
        trials = [Cylinder("cylinder", (rng.uniform(*radius_range), rng.uniform(*height_range)),
                           rng.uniform(100, 500), 0.0) for _ in range(50)]
        w = CylinderWorld(setup.physics)
        rows.append(("6", f"shipped 4.1 on 50 cylinders, radius {radius_range[0]}-"
                          f"{radius_range[1]} m, height {height_range[0]}-{height_range[1]} m",
                     held(setup, lambda: grasp.controller_for(setup, genome), trials, w)))
        print(rows[-1], flush=True)


# Exercise 7's controllers: the best generation of each §4.2 replication that grasps, named
# by their files (a later --ship leaves them alone; it may replace results/best-4.2.npz).
BAR_CONTROLLERS = (("seed 1, gen 98", "results/4.2/seed-1/genomes/gen-0098.npz"),
                   ("seed 2, gen 99", "results/4.2/seed-2/genomes/gen-0099.npz"),
                   ("seed 3, gen 83", "results/4.2/seed-3/genomes/gen-0083.npz"),
                   ("seed 4, gen 78", "results/4.2/seed-4/genomes/gen-0078.npz"))
# The bests of seeds 6, 9 and 10, which finished after the four above (seed 9's generation 97,
# the last of its four at 84%, is the one --ship picked on 2026-12-24); the table has all seven.
LATER_BAR_CONTROLLERS = (("seed 6, gen 71", "results/4.2/seed-6/genomes/gen-0071.npz"),
                         ("seed 9, gen 97", "results/4.2/seed-9/genomes/gen-0097.npz"),
                         ("seed 10, gen 79", "results/4.2/seed-10/genomes/gen-0079.npz"))
FRESH_SEED = 12345                      # exercise 7's other trials: --test-seed 12345


def exercise_7(rows, n_trials=100, controllers=BAR_CONTROLLERS + LATER_BAR_CONTROLLERS):
    """Held bars in each 30 deg band of starting yaw, and where the held bars end up, on the
    test trials and on trials the controller never met."""
    for name, path in controllers:
        genome, saved = runs.load_genome(ROOT / path)
        setup = grasp.setup_from_dict(saved)
        for seed, which in ((grasp.TEST_SEED, "test trials"),
                            (FRESH_SEED, f"trials of --test-seed {FRESH_SEED}")):
            trials = grasp.test_trials("4.2", max(n_trials, setup.test_trials), seed)[:n_trials]
            outs = outcomes(setup, lambda: grasp.controller_for(setup, genome), trials)
            bars = [(t.yaw_deg, out.gp(setup.gp)) for t, out in zip(trials, outs)]
            bands = figures.yaw_bands(bars)
            rows.append(("7", f"{name}, {n_trials} {which}, held by starting yaw 0-30 30-60 "
                              f"60-90 90-120 120-150 150-180",
                         " ".join(f"{got}/{total}" for got, total in bands)))
            print(rows[-1], flush=True)
            ends = [out.yaw for out in outs if out.gp(setup.gp)]
            mean, concentration = figures.axial_mean(ends) if ends else (math.nan, math.nan)
            rows.append(("7", f"{name}, {n_trials} {which}, held bars' yaw at the end: mean "
                              f"(deg) and concentration", f"{mean:.0f} {concentration:.2f}"))
            print(rows[-1], flush=True)


# Exercise 8's controllers: two §4.3 bests that miss different edges of the area (RESULTS.md,
# §4.3: seed 2's the near and far x edges, seed 3's the far one), named by their files.
AREA_CONTROLLERS = (("seed 2, gen 53", "results/4.3/seed-2/genomes/gen-0053.npz"),
                    ("seed 3, gen 143", "results/4.3/seed-3/genomes/gen-0143.npz"))
SHIFTS = ((0.0, 0.0), (-0.1, 0.0), (0.1, 0.0), (0.0, -0.1), (0.0, 0.1))   # m, as --shift DX DZ


def exercise_8(rows, n_trials=100, controllers=AREA_CONTROLLERS):
    """Test cubes held by two §4.3 controllers with every cube moved 10 cm nearer the arm or
    farther from it (x), or to either side (z): does what they hold follow the place?"""
    for name, path in controllers:
        genome, saved = runs.load_genome(ROOT / path)
        setup = grasp.setup_from_dict(saved)
        tests = grasp.test_trials("4.3", setup.test_trials)[:n_trials]
        for dx, dz in SHIFTS:
            moved = [dataclasses.replace(t, x=t.x + dx, z=t.z + dz) for t in tests]
            rows.append(("8", f"{name}, {n_trials} test trials, cubes moved dx {dx:+} dz {dz:+}",
                         held(setup, lambda: grasp.controller_for(setup, genome), moved)))
            print(rows[-1], flush=True)


EXERCISES = {"2": exercise_2, "3": exercise_3, "5": exercise_5, "6": exercise_6,
             "7": exercise_7, "8": exercise_8}
HEADER = ("exercise", "what", "held of 100 test trials (or the value)")


def main(argv=()):
    chosen = list(dict.fromkeys(argv)) or list(EXERCISES)      # each exercise once
    unknown = [a for a in chosen if a not in EXERCISES]
    if unknown:
        raise SystemExit(f"studies/assignments.py: no exercise {' '.join(unknown)} here; "
                         f"choose from {' '.join(EXERCISES)} (exercises 1 and 4 evolve: "
                         f"ASSIGNMENTS.md gives their commands)")
    kept = []
    if argv and OUT.exists():           # rerunning some exercises keeps the others' rows
        with open(OUT, newline="") as f:
            old = list(csv.reader(f))
        if not old or tuple(old[0]) != HEADER:
            raise SystemExit(f"{OUT}: not this script's table (its first line should be "
                             f"{','.join(HEADER)}); move it away or run every exercise")
        damaged = [row for row in old[1:] if len(row) != 3 or row[0] not in EXERCISES]
        if damaged:
            raise SystemExit(f"{OUT}: a row that is not exercise, what, value of exercise "
                             f"{' '.join(EXERCISES)}: {damaged[0]}; run every exercise anew")
        kept = [row for row in old[1:] if row[0] not in chosen]
    rows = []
    for number in chosen:
        EXERCISES[number](rows)
    order = list(EXERCISES)
    rows = sorted(kept + [list(map(str, row)) for row in rows], key=lambda r: order.index(r[0]))
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(HEADER)
        writer.writerows(rows)


if __name__ == "__main__":
    main(sys.argv[1:])
