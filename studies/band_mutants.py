"""Can one generation's children reach the band of bars their parent misses? (RESULTS.md,
§4.2: each replication holds bars outside one band of about 60 deg of starting yaw.)

For a §4.2 controller that misses the bars starting in one band of yaw (0-60 deg for seeds
3 and 1; 0-30 for seed 9's generation 97, shipped since 2026-12-24, which holds nearly
every bar at 30-150), it makes MUTANTS children as §3.2 makes them (each bit replaced by a
random one with probability 0.02) and runs each on two sets of test bars: the first BARS
test bars in the band the parent misses, and the first BARS outside it that it holds. A
child that holds a bar of the first set has a second way of grasping within one
generation's reach; how many of the second set it keeps says what that costs. Writes
results/studies/band_mutants.csv (a row a child, the parent's own row first) and prints the
counts (2-10 minutes a controller on one core).

Then, since those bars are among the test bars, the parent and each child that held one of
them are run on 100 bars they were never picked on (--test-seed 12345), counted in each 30
deg band of starting yaw: results/studies/band_mutants_fresh.csv (a few minutes more).

    python studies/band_mutants.py          # both
    python studies/band_mutants.py fresh    # the second part again, from band_mutants.csv
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import figures  # noqa: E402
import ga  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import read_counts, write_csv  # noqa: E402
from studies.assignments import (BAR_CONTROLLERS, FRESH_SEED,  # noqa: E402
                                 LATER_BAR_CONTROLLERS, outcomes)
from world import World  # noqa: E402

MISSED_BAND = (0.0, 60.0)       # starting yaw, deg: the band seeds 1 and 3 miss (exercise 7)
CONTROLLERS = (                 # (name, genome, the band of starting yaw it misses)
    (*BAR_CONTROLLERS[2], MISSED_BAND),     # seeds 3 and 1, the best of exercise 7's first four
    (*BAR_CONTROLLERS[0], MISSED_BAND),
    (*LATER_BAR_CONTROLLERS[1], (0.0, 30.0)))   # seed 9's generation 97, the shipped one
MUTANTS = 100                   # children of each controller
BARS = 10                       # test bars in each set
OUT = ROOT / "results" / "studies" / "band_mutants.csv"
FRESH = ROOT / "results" / "studies" / "band_mutants_fresh.csv"
COLUMNS = ["controller", "child", "bits_changed", "missed_band_held", "held_band_kept"]  # OUT's


def held(setup, genome, trials, w) -> list:
    """Whether `genome` holds (A7) each of `trials`, in `setup`'s world."""
    make = lambda: grasp.controller_for(setup, genome)
    return [out.gp(setup.gp) for out in outcomes(setup, make, trials, w)]


def bar_sets(setup, genome, w, band=MISSED_BAND) -> tuple:
    """The first BARS test bars in `band` (starting yaw, deg) the parent misses, and the
    first BARS outside it that the parent holds."""
    inside, outside = [], []
    for trial in grasp.test_trials("4.2", setup.test_trials):
        in_band = band[0] <= trial.yaw_deg < band[1]
        wanted, parent_holds = (inside, False) if in_band else (outside, True)
        if len(wanted) < BARS and held(setup, genome, [trial], w)[0] == parent_holds:
            wanted.append(trial)
        if len(inside) == len(outside) == BARS:
            return inside, outside
    raise SystemExit(f"fewer than {BARS} test bars in each set: {len(inside)}, {len(outside)}")


def family(path) -> tuple:
    """(setup, parent genome, its MUTANTS children) of the controller saved at `path`."""
    genome, saved = runs.load_genome(ROOT / path)
    children = ga.mutate(np.repeat(genome[None], MUTANTS, axis=0), np.random.default_rng(42),
                         ga.GA.mutation)
    return grasp.setup_from_dict(saved), genome, children


def children_part():
    rows = []
    for name, path, band in CONTROLLERS:
        setup, genome, children = family(path)
        w = World(setup.physics)
        inside, outside = bar_sets(setup, genome, w, band)
        for k, child in enumerate([genome, *children]):
            rows.append(dict(controller=name, child=k - 1, bits_changed=int((child != genome).sum()),
                             missed_band_held=sum(held(setup, child, inside, w)),
                             held_band_kept=sum(held(setup, child, outside, w))))
            print(rows[-1], flush=True)
        mine = [r for r in rows if r["controller"] == name and r["child"] >= 0]
        reach = [r for r in mine if r["missed_band_held"]]
        print(f"{name}: {len(reach)} of {MUTANTS} children hold a bar of the {BARS} at yaw "
              f"{band[0]:.0f}-{band[1]:.0f} it misses (keeping "
              f"{', '.join(str(r['held_band_kept']) for r in reach) or '-'} of the {BARS} it "
              f"holds); {sum(r['held_band_kept'] == BARS for r in mine)} keep all {BARS}, "
              f"{sum(r['held_band_kept'] == 0 for r in mine)} none", flush=True)
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")


def fresh_part():
    """The parent and every child that held a missed bar, on 100 bars of FRESH_SEED."""
    measured = read_counts(OUT, COLUMNS, ["child", "missed_band_held"],
                           "python studies/band_mutants.py")
    trials = grasp.test_trials("4.2", 100, FRESH_SEED)
    rows = []
    for name, path, _ in CONTROLLERS:
        setup, genome, children = family(path)
        w = World(setup.physics)
        chosen = [int(r["child"]) for r in measured if r["controller"] == name
                  and (r["child"] == "-1" or int(r["missed_band_held"]) > 0)]
        for k in chosen:
            got = held(setup, genome if k < 0 else children[k], trials, w)
            bands = figures.yaw_bands(zip((t.yaw_deg for t in trials), got))
            rows.append(dict(controller=name, child=k, held_of_100=sum(got),
                             by_starting_yaw=" ".join(f"{got}/{total}" for got, total in bands)))
            print(rows[-1], flush=True)
    write_csv(FRESH, rows)
    print(f"wrote {FRESH.relative_to(ROOT)}")


def main(argv):
    if argv and argv[0] in ("-h", "--help"):
        print(__doc__)
    elif argv == ["fresh"]:
        fresh_part()
    elif argv:
        raise SystemExit(f"studies/band_mutants.py: expected nothing or 'fresh', got "
                         f"{' '.join(argv)}")
    else:
        children_part()
        fresh_part()


if __name__ == "__main__":
    main(sys.argv[1:])
