"""A §4.1 controller (seed 2's generation 14 at base twist 210, of the runs reported until
2026-12-18 with 50 solver iterations, 93% of §4.1's test trials, shipped until generation 15
beat it) on §4.2's 100 test bars, 1000 steps with the plane removed after 900 as §4.2 runs
them. Not a §4.2 result: a probe of how far a cube-and-sphere grasp carries over to bars, and
how it turns them.

    python studies/bars_by_41.py      # writes bars_by_41.csv and .png in results/studies/
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "results" / "studies"       # where the figures it measured are kept
sys.path.insert(0, str(HERE.parent))
import grasp  # noqa: E402
import runs  # noqa: E402
import figures  # noqa: E402
import pictures  # noqa: E402
from world import World, half_turn  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402


def main():
    genome, saved = runs.load_genome(HERE.parent / "results/variants/solver-iterations-50/4.1" /
                                      "seed-2" / "genomes" / "gen-0014.npz")
    setup = grasp.setup_from_dict(saved)
    bars = grasp.EXPERIMENTS["4.2"]
    world, net = World(setup.physics), grasp.controller_for(setup, genome)
    rows = []
    for k, trial in enumerate(grasp.test_trials("4.2", 100)):
        net.reset()
        out = grasp.run_trial(world, net, trial, bars.steps, bars.remove_at, bars.sensors)
        rows.append(dict(trial=k, yaw_start=round(half_turn(trial.yaw_deg), 1),
                         yaw_end=round(out.yaw, 1), held=out.gp("held"), end_test=out.grasped,
                         onsets=out.onsets, first_touch=out.first_touch,
                         height=round(out.height, 3)))
    write_csv(OUT / "bars_by_41.csv", rows)
    held = [r for r in rows if r["held"]]
    print(f"held {len(held)} of 100 bars (end test {sum(r['end_test'] for r in rows)}); "
          f"touched {sum(r['onsets'] > 0 for r in rows)}")
    for name in ("yaw_start", "yaw_end"):
        mean, r = figures.axial_mean([row[name] for row in held])
        print(f"  held bars' {name}: axial mean {mean:.0f} deg, concentration {r:.2f}")
    first = held[0]["trial"]            # Figure 8's kind of picture, of the first bar held
    pictures.film(setup.physics, net, grasp.test_trials("4.2", 100)[first], bars.steps,
                  bars.remove_at, bars.sensors, OUT / "bars_by_41.png")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
