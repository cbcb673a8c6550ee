"""Does the second finger jam against the wrist's box? (README, "The hand's geometry")

Our reading of Figure 1 puts E_Joint3 on the top face of the wrist's box (box3, link
grasp.WRIST), so a wrist bent far enough drives the second finger into that box. This
script writes wrist_jam.csv beside it: for the best individual of some generations of each
§4.1 replication under the defaults (results/gp-held/4.1/seed-*), the share of steps, over 6
test trials, in which a finger segment touches the wrist's box; and then how many of the 100
§4.1 test trials the scripted grasp and the shipped controller of the defaults hold with
and without that collision (--no-wrist-collision). Run from the repository root:
python results/probe-settings/wrist_jam.py (a few minutes on one core).
"""
import csv
import dataclasses
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402

TRIALS = (0, 10, 20, 50, 60, 70)                # 3 cubes, 3 spheres of the test trials


def jammed_share(path) -> float:
    genome, saved = grasp.load_genome(path)
    setup = grasp.setup_from_dict(saved)
    world, net = grasp.world_for(setup.physics), grasp.controller_for(setup, genome)
    jammed = steps = 0
    for index in TRIALS:
        net.reset()
        world.build(grasp.test_trials("4.1", 100)[index])
        for step in range(setup.steps):        # run_trial's loop, with a look at the wrist
            if step == setup.remove_at:
                world.remove_plane()
            angles = world.joint_angles()
            touching, _, _ = world.touches()
            contact = [1.0 if link in touching else 0.0 for link in grasp.CONTACT_LINKS_6]
            world.act(net(world.proprioception(angles) + contact), angles)
            world.step()
            rows = world.client.getContactPoints(world.robot, world.robot, grasp.WRIST)
            jammed += any(r[grasp.C_LINK_B] in grasp.FINGER_LINKS and
                          r[grasp.C_DISTANCE] <= grasp.CONTACT_TOLERANCE for r in rows)
            steps += 1
    return 100.0 * jammed / steps


def held_of_100(make_controller, physics) -> int:
    world = grasp.world_for(physics)
    held = 0
    for trial in grasp.test_trials("4.1", 100):
        held += grasp.run_trial(world, make_controller(), trial, 800, 700, 6).gp("held")
    return held


def main():
    rows = []
    for seed in (1, 2, 3):
        for generation in (0, 2, 5, 10, 20, 30, 40, 49):
            path = ROOT / f"results/gp-held/4.1/seed-{seed}/genomes/gen-{generation:04d}.npz"
            rows.append(dict(what=f"seed {seed} generation {generation}'s best",
                             measure="% of steps with a finger on the wrist's box",
                             value=round(jammed_share(path), 1)))
            print(rows[-1], flush=True)
    genome, saved = grasp.load_genome(ROOT / "results/gp-held/best-4.1.npz")
    setup = grasp.setup_from_dict(saved)
    for name, physics, make in (
            ("scripted grasp, gravity 0.5", grasp.SCRIPTED_PHYSICS,
             lambda: grasp.Keyframes(grasp.SCRIPTED_GRASP)),
            ("scripted grasp, gravity 0.25", grasp.Physics(),
             lambda: grasp.Keyframes(grasp.SCRIPTED_GRASP)),
            ("seed 1 generation 46 (defaults' best)", setup.physics,
             lambda: grasp.controller_for(setup, genome))):
        for wrist in (True, False):
            rows.append(dict(what=f"{name}, wrist collision {'on' if wrist else 'off'}",
                             measure="test trials held of 100",
                             value=held_of_100(make, dataclasses.replace(physics,
                                                                         wrist_collision=wrist))))
            print(rows[-1], flush=True)
    with open(HERE / "wrist_jam.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
