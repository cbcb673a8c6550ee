"""Where the hand first meets a §4.2 bar, and how the bar has turned by the time the plane
goes: a probe of why each evolved controller misses one band of starting yaw (RESULTS.md,
§4.2; ASSIGNMENTS.md, exercise 7). For exercise 7's seven controllers (the bests of seeds
1-4, then of seeds 6, 9 and 10, which finished later), on the 100 test bars
it records, per trial, the first contact between any part of the robot and the bar: the
step, the robot's link, the point on the bar along its long side (-1 and +1: its two ends,
0: the middle) and in the world (x, z), and the angle between the hand's motion and the
bar; then the bar's yaw at the first finger touch, when the plane goes and at the end.
Writes results/studies/bar_contacts.csv and prints, by band of starting yaw, the bars held,
of them those each finger met first, the median turn and the hand's median angle (2-4
minutes on one core):

    python studies/bar_contacts.py
"""
import math
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402
from studies.assignments import BAR_CONTROLLERS, LATER_BAR_CONTROLLERS  # noqa: E402
from world import (C_DISTANCE, C_LINK_A, C_POS_B, CONTACT_TOLERANCE, CYLINDER1,  # noqa: E402
                   CYLINDER2, FINGER1, FINGER2, FINGER_LINKS, PALM, PHALANX, World, half_turn)

OUT = ROOT / "results" / "studies" / "bar_contacts.csv"
LINK_NAMES = {-1: "base", CYLINDER1: "cylinder1", CYLINDER2: "cylinder2", PALM: "palm",
              FINGER1: "finger1", PHALANX: "phalanx", FINGER2: "finger2"}
HALF_LENGTH = 0.25                      # m, half a §4.2 bar's long side (its local Z)
CONTROLLERS = BAR_CONTROLLERS + LATER_BAR_CONTROLLERS


def along_the_bar(world, point) -> float:
    """Where a world `point` lies along the bar's long side: -1 and +1 at its ends."""
    c = world.client
    position, orientation = c.getBasePositionAndOrientation(world.object)
    inverse = c.invertTransform(position, orientation)
    local, _ = c.multiplyTransforms(*inverse, point, (0.0, 0.0, 0.0, 1.0))
    return local[2] / HALF_LENGTH


def motion_to_bar(world) -> float:
    """The angle, deg in [0, 90], seen from above, between the palm's velocity and the bar's
    long side: 0, the hand moves along the bar; 90, across it."""
    velocity = world.client.getLinkState(world.robot, PALM, computeLinkVelocity=1)[6]
    yaw = math.radians(world.object_yaw())
    axis = (math.sin(yaw), math.cos(yaw))           # the bar's local Z in (x, z), as object_yaw
    speed = math.hypot(velocity[0], velocity[2])
    if speed == 0.0:
        return float("nan")
    cos = abs(velocity[0] * axis[0] + velocity[2] * axis[1]) / speed
    return math.degrees(math.acos(min(1.0, cos)))


class Watch:
    """on_step hook: the first contact with the bar, and the bar's yaw at given moments."""

    def __init__(self, remove_at: int):
        self.remove_at = remove_at
        self.first = None               # (step, link, along, x, z, angle) of the first contact
        self.yaw_at_finger = self.yaw_at_removal = float("nan")
        self.finger_touched = False

    def __call__(self, step, world, inputs, outputs):
        if step == self.remove_at - 1:
            self.yaw_at_removal = world.object_yaw()
        if self.first is not None and self.finger_touched:
            return                      # both found
        rows = [r for r in world.client.getContactPoints(bodyA=world.robot, bodyB=world.object)
                if r[C_DISTANCE] <= CONTACT_TOLERANCE]
        if not rows:
            return
        if self.first is None:
            row = rows[0]
            self.first = (step, LINK_NAMES.get(row[C_LINK_A], str(row[C_LINK_A])),
                          along_the_bar(world, row[C_POS_B]), row[C_POS_B][0], row[C_POS_B][2],
                          motion_to_bar(world))
        if any(r[C_LINK_A] in FINGER_LINKS for r in rows):
            self.yaw_at_finger, self.finger_touched = world.object_yaw(), True


def main():
    rows = []
    for name, path in CONTROLLERS:
        genome, saved = runs.load_genome(ROOT / path)
        setup = grasp.setup_from_dict(saved)
        world, net = World(setup.physics), grasp.controller_for(setup, genome)
        for k, trial in enumerate(grasp.test_trials("4.2", 100)):
            net.reset()
            watch = Watch(setup.remove_at)
            out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at,
                                  setup.experiment.sensors, on_step=watch)
            step, link, along, x, z, angle = watch.first or (-1, "none", *[float("nan")] * 4)
            rows.append(dict(controller=name, trial=k, yaw_start=round(half_turn(trial.yaw_deg), 1),
                             held=out.gp(setup.gp), first_contact_step=step,
                             first_contact_link=link, first_contact_along=round(along, 2),
                             first_contact_x=round(x, 3), first_contact_z=round(z, 3),
                             hand_motion_to_bar=round(angle, 0),
                             yaw_first_finger=round(watch.yaw_at_finger, 1),
                             yaw_plane_removed=round(watch.yaw_at_removal, 1),
                             yaw_end=round(out.yaw, 1)))
        summarise(name, [r for r in rows if r["controller"] == name])
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")


def summarise(name, rows):
    """Print, by band of starting yaw: bars held, held of those each finger met first, the
    bar's median turn by the time the plane goes and the hand's motion to the bar."""
    print(f"{name}: held {sum(r['held'] for r in rows)} of {len(rows)}; of the bars first met "
          f"by " + ", ".join(f"{link} {held_of(rows, link)}" for link in links_of(rows)))
    for band in range(6):
        inside = [r for r in rows if band * 30 <= r["yaw_start"] < band * 30 + 30]
        turns = [turn(r["yaw_start"], r["yaw_plane_removed"]) for r in inside]
        angles = [r["hand_motion_to_bar"] for r in inside if r["first_contact_step"] >= 0]
        print(f"  {band * 30:3d}-{band * 30 + 30:<3d} held {held_of(inside)}; first met by "
              + ", ".join(f"{link} {held_of(inside, link)}" for link in links_of(inside))
              + f"; turned {median(turns):+.0f} deg by the plane's removal; hand moving at "
              f"{median(angles):.0f} deg to the bar")


def links_of(rows):
    return sorted({r["first_contact_link"] for r in rows})


def held_of(rows, link=None) -> str:
    """"held/bars" of `rows`, or of those whose first contact was `link`."""
    mine = [r for r in rows if link is None or r["first_contact_link"] == link]
    return f"{sum(r['held'] for r in mine)}/{len(mine)}"


def turn(start: float, end: float) -> float:
    """The bar's turn from yaw `start` to `end`, deg in [-90, 90): the shorter way round."""
    d = (end - start) % 180.0
    return d - 180.0 if d >= 90.0 else d


def median(values) -> float:
    values = [v for v in values if v == v]                  # NaN: not measured
    return statistics.median(values) if values else float("nan")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
