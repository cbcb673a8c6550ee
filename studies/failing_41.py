"""What do the §4.1 replications that never grasp do at the end? (RESULTS.md, §4.1)

For the last generation's best of each replication of results/4.1/ that ends without a
grasp (seeds 3, 5 and 8), replayed on every fifth test trial (10 cubes, 10 spheres) in the
world it was evolved in: how many touch onsets it makes (what NC pays it, A5), how many of
the three finger segments ever touch the object, how high the object gets while a finger
touches it before the plane goes (its centre rests at y = 0.075-0.15 m: half a cube's side
of 15-20 cm or a sphere's radius of 10-15 cm, §4.1), and how many trials §3.2's end test would count as a grasp. Writes
results/studies/failing_41.csv and prints it. Run from the repository root (about a minute
on one core):

    python studies/failing_41.py
"""
import csv
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from world import world_for  # noqa: E402

SEEDS = (3, 5, 8)                               # no grasp at generation 49 (RESULTS.md)
TRIALS = grasp.test_trials("4.1", 100)[::5]     # 10 cubes, 10 spheres


def replay(seed: int) -> list:
    """One row per trial of `seed`'s generation-49 best."""
    genome, saved = runs.load_genome(ROOT / "results" / "4.1" / f"seed-{seed}" / "genomes" /
                                     "gen-0049.npz")
    setup = grasp.setup_from_dict(saved)
    world, net = world_for(setup.physics), grasp.controller_for(setup, genome)
    rows = []
    for k, trial in enumerate(TRIALS):
        highest = 0.0                           # m, the object's centre while touched

        def watch(step, world, inputs, outputs):
            nonlocal highest
            if world.object_touched and step < setup.remove_at:
                y = world.client.getBasePositionAndOrientation(world.object)[0][1]
                highest = max(highest, y)
        net.reset()
        out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at, on_step=watch)
        rows.append(dict(seed=seed, test_trial=5 * k, shape=trial.shape, onsets=out.onsets,
                         segments=out.segments, first_touch_step=out.first_touch,
                         highest_touched_y=round(highest, 3), end_height=round(out.height, 3),
                         end_test=out.grasped))
    return rows


def main():
    rows = [row for seed in SEEDS for row in replay(seed)]
    with open(ROOT / "results" / "studies" / "failing_41.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    for seed in SEEDS:
        mine = [r for r in rows if r["seed"] == seed]
        onsets = sorted(r["onsets"] for r in mine)
        print(f"seed {seed}: onsets {onsets[0]}-{onsets[-1]} a trial (median "
              f"{statistics.median(onsets):g}), one segment in "
              f"{sum(r['segments'] == 1 for r in mine)} of {len(mine)}, object touched at most "
              f"{max(r['highest_touched_y'] for r in mine):.2f} m high, end test "
              f"{sum(r['end_test'] for r in mine)} of {len(mine)}")


if __name__ == "__main__":
    main()
