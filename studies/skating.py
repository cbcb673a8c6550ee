"""How far does a touched object go? (RESULTS.md, the screening's candidate (d))

At A1's gravity (0.25 m/s^2) the plane's friction holds an object 39 times more weakly than
on Earth, so a touch sends it far. The science issue proposed, as a screening candidate, an
object-plane friction that keeps a touched object in place. This script measures whether
it would: a §4.1 object of 1 kg is given 0.5 m/s along +x (a finger's touch; the arm is in
its initial posture; the CSV counts the steps it touches the object), and the world runs 4 s (800 steps). For each
object-plane friction coefficient (both bodies get its square root, as World.build does;
Bullet multiplies the two) and gravity, it writes how far the object went, how far it
tilted, and whether it came to rest, to results/studies/skating.csv. Run from the
repository root: python studies/skating.py (a few seconds).
"""
import dataclasses
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "results" / "studies"
sys.path.insert(0, str(ROOT))
from world import Physics, Trial, World  # noqa: E402  (first: it silences PyBullet's banner)
from studies import no_arguments, write_csv  # noqa: E402
import pybullet  # noqa: E402

PUSH = 0.5                      # m/s along +x, the speed of a brisk touch
STEPS = 800                     # 4 s, a §4.1 trial
OBJECTS = {"cube 20 cm": Trial("cube", (0.2,), 125.0, 0.0),          # 1 kg
           "sphere r 12.4 cm": Trial("sphere", (0.124,), 125.0, 0.0)}  # 1 kg
CASES = [(0.25, 0.7), (0.25, 1.0), (0.25, 2.0), (0.25, 10.0), (9.81, 0.7)]   # (gravity, friction)


def push(trial: Trial, gravity: float, friction: float) -> dict:
    w = World(dataclasses.replace(Physics(), gravity=gravity))
    w.build(trial)
    c, mu = w.client, math.sqrt(friction)
    for body in (w.object, w.plane):
        c.changeDynamics(body, -1, lateralFriction=mu)
    start = c.getBasePositionAndOrientation(w.object)[0]
    c.resetBaseVelocity(w.object, (PUSH, 0.0, 0.0), (0.0, 0.0, 0.0))
    tilt, rest_at, arm_touches = 0.0, None, 0
    for step in range(STEPS):
        w.step()
        arm_touches += bool(c.getContactPoints(w.robot, w.object))
        position, orientation = c.getBasePositionAndOrientation(w.object)
        roll, _, pitch = pybullet.getEulerFromQuaternion(orientation)   # about X and Z
        tilt = max(tilt, abs(math.degrees(roll)), abs(math.degrees(pitch)))
        speed = math.dist(c.getBaseVelocity(w.object)[0], (0.0, 0.0, 0.0))
        if rest_at is None and speed < 1e-3:
            rest_at = step
        elif speed >= 1e-3:
            rest_at = None
    return dict(distance_m=round(math.dist(position[::2], start[::2]), 3),
                max_tilt_deg=round(tilt), at_rest_from_step=rest_at if rest_at is not None else "",
                steps_the_arm_touched_it=arm_touches,
                sliding_formula_m=round(PUSH ** 2 / (2 * friction * gravity), 3))


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, trial in OBJECTS.items():
        for gravity, friction in CASES:
            row = dict(object=name, gravity=gravity, object_plane_friction=friction,
                       **push(trial, gravity, friction))
            rows.append(row)
            print(row)
    write_csv(OUT / "skating.csv", rows)
    print(f"wrote {OUT / 'skating.csv'}")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
