"""Does the second finger jam against the wrist's box? (README, "The hand's geometry")

Our reading of Figure 1 puts E_Joint3 on the top face of the wrist's box (box3, link
WRIST), so a wrist bent far enough drives the second finger into that box. This
script writes wrist_jam.csv in results/studies/: for the best individual of some generations of each
§4.1 replication under the defaults (results/variants/base-twist-195/4.1/seed-*), the share of steps, over 6
test trials, in which a finger segment touches the wrist's box; and then how many of the 100
§4.1 test trials the scripted grasp and the shipped controller of the defaults hold with
and without that collision (--no-wrist-collision). Run from the repository root:
python studies/wrist_jam.py (a few minutes on one core).
"""
import dataclasses
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "results" / "studies"             # where the figures it measured are kept
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from world import CONTACT_TOLERANCE, C_DISTANCE, C_LINK_B, FINGER_LINKS, Keyframes, Physics, SCRIPTED_GRASP, SCRIPTED_PHYSICS, WRIST, world_for  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402

ENGINE_THEN = dict(solver_iterations=50, near_pairs_only=False)   # the engine settings these
                                                                 # figures were measured with


TRIALS = (0, 10, 20, 50, 60, 70)                # 3 cubes, 3 spheres of the test trials


def jammed_share(path) -> float:
    genome, saved = runs.load_genome(path)
    setup = grasp.setup_from_dict(saved)
    world, net = world_for(setup.physics), grasp.controller_for(setup, genome)
    jammed = []

    def look_at_the_wrist(step, world, inputs, outputs):
        rows = world.client.getContactPoints(world.robot, world.robot, WRIST)
        jammed.append(any(r[C_LINK_B] in FINGER_LINKS and r[C_DISTANCE] <= CONTACT_TOLERANCE
                          for r in rows))

    for index in TRIALS:
        net.reset()
        grasp.run_trial(world, net, grasp.test_trials("4.1", 100)[index], setup.steps,
                        setup.remove_at, 6, on_step=look_at_the_wrist)
    return 100.0 * sum(jammed) / len(jammed)


def held_of_100(make_controller, physics) -> int:
    world = world_for(physics)
    held = 0
    for trial in grasp.test_trials("4.1", 100):
        held += grasp.run_trial(world, make_controller(), trial, 800, 700, 6).gp("held")
    return held


def main():
    rows = []
    for seed in (1, 2, 3):
        for generation in (0, 2, 5, 10, 20, 30, 40, 49):
            path = ROOT / f"results/variants/base-twist-195/4.1/seed-{seed}/genomes/gen-{generation:04d}.npz"
            rows.append(dict(what=f"seed {seed} generation {generation}'s best",
                             measure="% of steps with a finger on the wrist's box",
                             value=round(jammed_share(path), 1)))
            print(rows[-1], flush=True)
    genome, saved = runs.load_genome(ROOT / "results/variants/base-twist-195/4.1/seed-1/best.npz")
    setup = grasp.setup_from_dict(saved)
    for name, physics, make in (
            ("scripted grasp, gravity 0.5", dataclasses.replace(SCRIPTED_PHYSICS, **ENGINE_THEN),
             lambda: Keyframes(SCRIPTED_GRASP)),
            ("scripted grasp, gravity 0.25", Physics(**ENGINE_THEN),
             lambda: Keyframes(SCRIPTED_GRASP)),
            ("seed 1 generation 46 (defaults' best)", setup.physics,
             lambda: grasp.controller_for(setup, genome))):
        for wrist in (True, False):
            rows.append(dict(what=f"{name}, wrist collision {'on' if wrist else 'off'}",
                             measure="test trials held of 100",
                             value=held_of_100(make, dataclasses.replace(physics,
                                                                         wrist_collision=wrist))))
            print(rows[-1], flush=True)
    write_csv(OUT / "wrist_jam.csv", rows)


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
