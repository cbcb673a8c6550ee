"""The instructors' figures of ASSIGNMENTS.md that need no evolution: the shipped controllers
replayed in changed worlds (exercise 2), without some of their inputs (exercise 3), with
their memory taken away (exercise 5), and on cylinders, an object they never met
(exercise 6, whose reference solution this file holds). Writes
results/studies/assignments.csv; run from the repository root (about 15 minutes on one core):

    python studies/assignments.py
"""
import csv
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
import world  # noqa: E402

OUT = ROOT / "results" / "studies" / "assignments.csv"


def held(setup, make_controller, trials, w=None) -> int:
    """Test trials of `trials` that `make_controller()` holds (A7) in `setup`'s world."""
    w = w or world.World(setup.physics)
    count = 0
    for trial in trials:
        out = grasp.run_trial(w, make_controller(), trial, setup.steps, setup.remove_at,
                              setup.experiment.sensors)
        count += out.gp(setup.gp)
    return count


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


def main():
    rows = []
    for exercise in (exercise_2, exercise_3, exercise_5, exercise_6):
        exercise(rows)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(("exercise", "what", "held of 100 test trials (or the value)"))
        writer.writerows(rows)


if __name__ == "__main__":
    main()
