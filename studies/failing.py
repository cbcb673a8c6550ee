"""What do the replications that never grasp do at the end? (RESULTS.md, §4.1-§4.3)

For the last generation's best of each finished replication under results/<EXP>/ that holds
none of its test trials at the end, replayed on every fifth of the experiment's test trials
in the world it was evolved in: how many touch onsets it makes (what NC pays it, A5), how
many of the three finger segments ever touch the object, how high the object's centre gets
while a finger touches it before the plane goes, and how many trials §3.2's end test would
count as a grasp. Resting on the plane, the centre is at y = 0.075-0.15 m for §4.1 (half a
cube's side of 15-20 cm, or a sphere's radius of 10-15 cm), 0.075-0.25 m for §4.2's 15 x
15 x 50 cm bar (lying flat or standing on end) and 0.10 m for §4.3's 20 cm cube. Writes
results/studies/failing_41.csv (or _42, _43) and prints a line a seed. Run from the
repository root (under a minute on one core):

    python studies/failing.py 4.1
    python studies/failing.py 4.2
    python studies/failing.py 4.3
"""
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import figures  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
from world import world_for  # noqa: E402
from studies import write_csv  # noqa: E402


def failing(exp: str) -> list:
    """(seed, last generation) of each finished replication whose last best holds no test trial."""
    return [(int(r.name.removeprefix("seed-")), r.planned - 1)
            for r in figures.replications(ROOT / "results", exp)
            if len(r.success) == r.planned and r.success[-1] == 0]


def replay(exp: str, seed: int, last: int) -> list:
    """One row per trial of `seed`'s last-generation best."""
    genome, saved = runs.load_genome(ROOT / "results" / exp / f"seed-{seed}" / "genomes" /
                                     f"gen-{last:04d}.npz")
    setup = grasp.setup_from_dict(saved)
    world, net = world_for(setup.physics), grasp.controller_for(setup, genome)
    rows = []
    for k, trial in enumerate(grasp.test_trials(exp, 100)[::5]):
        highest = 0.0                           # m, the object's centre while touched

        def watch(step, world, inputs, outputs):
            nonlocal highest
            if world.object_touched and step < setup.remove_at:
                y = world.client.getBasePositionAndOrientation(world.object)[0][1]
                highest = max(highest, y)
        net.reset()
        out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at,
                              setup.experiment.sensors, on_step=watch)
        rows.append(dict(seed=seed, test_trial=5 * k, shape=trial.shape, onsets=out.onsets,
                         segments=out.segments, first_touch_step=out.first_touch,
                         highest_touched_y=round(highest, 3), end_height=round(out.height, 3),
                         end_test=out.grasped))
    return rows


def main(argv):
    if len(argv) != 1 or argv[0] not in grasp.EXPERIMENTS:
        sys.exit(f"usage: python studies/failing.py EXP, where EXP is one of "
                 f"{', '.join(grasp.EXPERIMENTS)} (got {' '.join(argv) or 'nothing'})")
    exp = argv[0]
    try:
        found = failing(exp)
        if not found:
            sys.exit(f"no finished replication under results/{exp}/ ends holding none of its "
                     f"test trials: nothing to replay")
        rows = [row for seed, last in found for row in replay(exp, seed, last)]
    except runs.UsageError as e:
        sys.exit(str(e))
    name = f"failing_{exp.replace('.', '')}.csv"
    write_csv(ROOT / "results" / "studies" / name, rows)
    for seed, _ in found:
        mine = [r for r in rows if r["seed"] == seed]
        onsets = sorted(r["onsets"] for r in mine)
        print(f"seed {seed}: onsets {onsets[0]}-{onsets[-1]} a trial (median "
              f"{statistics.median(onsets):g}), one segment in "
              f"{sum(r['segments'] == 1 for r in mine)} of {len(mine)}, object touched at most "
              f"{max(r['highest_touched_y'] for r in mine):.2f} m high, end test "
              f"{sum(r['end_test'] for r in mine)} of {len(mine)}")


if __name__ == "__main__":
    main(sys.argv[1:])
