"""What does NC's onset count pay for? (RESULTS.md, A5; the screening's candidate (d))

Under `--nc onsets` (A5's default) every time a finger segment begins to touch the object
pays 1. This script replays the best genomes of the §4.1 runs reported until 2026-12-18
(results/variants/solver-iterations-50/4.1/, 50 solver iterations), the four replications
that never grasp at their last generation and some that do, on 10 of the test trials, in the
world each was evolved in, and sorts every onset by how long the segment had been apart from
the object before it: its first touch of the trial, or a re-touch after 1-5, 6-19 or at
least 20 steps (0.1 s, grasp.APART_STEPS). It writes
results/studies/chatter.csv and prints the rows. Run from the repository root:
python studies/chatter.py (about a minute on one core).
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "results" / "studies"
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from world import world_for  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402

GENOMES = [(3, 49), (5, 49), (7, 49), (8, 49),      # (seed, generation): no grasp in 50
           (1, 3), (1, 49), (2, 49)]                # before seed 1's first grasp; graspers
TRIALS = grasp.test_trials("4.1", 100)[::10]        # 5 cubes, 5 spheres


def onsets_by_gap(seed: int, generation: int) -> dict:
    path = (ROOT / "results/variants/solver-iterations-50/4.1" / f"seed-{seed}" / "genomes"
            / f"gen-{generation:04d}.npz")
    genome, saved = runs.load_genome(path)
    setup = grasp.setup_from_dict(saved)
    world, net = world_for(setup.physics), grasp.controller_for(setup, genome)
    counts = dict.fromkeys(("first", "after 1-5", "after 6-19", "after 20+"), 0)
    collisions = grasps = 0
    for trial in TRIALS:
        let_go, before = {}, set()

        def sort_onsets(step, world, inputs, outputs):
            nonlocal before
            on_object = world.touches()[1]
            for seg in on_object - before:
                gap = step - let_go[seg] if seg in let_go else None
                key = ("first" if gap is None else "after 1-5" if gap <= 5 else
                       "after 6-19" if gap < grasp.APART_STEPS else "after 20+")
                counts[key] += 1
            let_go.update((seg, step) for seg in before - on_object)
            before = on_object
        net.reset()
        out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at, on_step=sort_onsets)
        collisions += out.collisions
        grasps += out.gp(setup.gp)
    return dict(seed=seed, generation=generation, trials=len(TRIALS), grasps=grasps,
                onsets=sum(counts.values()), **{f"onsets {k}": v for k, v in counts.items()},
                nc_collisions=collisions)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rows = [onsets_by_gap(seed, generation) for seed, generation in GENOMES]
    write_csv(OUT / "chatter.csv", rows)
    for row in rows:
        print(row)
    print(f"wrote {OUT / 'chatter.csv'}")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
