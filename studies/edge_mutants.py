"""Can one generation's children reach the cubes their parent misses at the x edges of §4.3's
area? (RESULTS.md, §4.3: the two best replications hold 66-69% of the cubes in the x middle
and 7-36% at the near and far edges, `studies/regions.py`.)

§4.2's band_mutants.py asks the same of the bars: there, children that gained the missed
band of yaw lost another. Here, for a §4.3 controller, it makes MUTANTS children as §3.2
makes them (each bit replaced by a random one with probability 0.02) and runs each on three
sets of test cubes: the first CUBES test cubes at the near x edge that the parent misses,
the first CUBES at the far x edge that it misses, and the first CUBES in the x middle that
it holds (the x bands of figures.py, which --replay and regions.py count). A child that
holds a cube of an edge set has a way of grasping there within one generation's reach; how
many of the middle set it keeps says what that costs. Writes
results/studies/edge_mutants.csv (a row a child, the parent's own row first) and prints the
counts (5-10 minutes a controller on one core).

Then, since those cubes are among the test cubes, the parent and each child that held two
or more edge cubes are run on 100 cubes they were never picked on (--test-seed 12345),
counted by x band: results/studies/edge_mutants_fresh.csv (about 10 minutes more). Last, as
those children are the best of many on those 100 cubes, each parent and its BEST children
there are run on 1,000 cubes of a third seed (2026, as fresh_trials.py's large draw):
results/studies/edge_mutants_confirm.csv (about 15 minutes). And for those parents and
all 100 children, where the hand's path without a cube (studies/sweep.py) crosses five
lines across the area: its x at z -0.4, -0.2, 0, 0.2 and 0.4 m, in
results/studies/edge_mutants_paths.csv (a minute).

    python studies/edge_mutants.py           # all four
    python studies/edge_mutants.py fresh     # the second, third and fourth parts again
    python studies/edge_mutants.py confirm   # the third and fourth, from edge_mutants_fresh.csv
    python studies/edge_mutants.py paths     # the fourth, from edge_mutants_confirm.csv
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
from figures import X_BANDS, band_counts, band_of  # noqa: E402
from studies import read_counts, write_csv  # noqa: E402
from studies.assignments import FRESH_SEED  # noqa: E402
from studies.sweep import crossing, sweep  # noqa: E402
from studies.fresh_trials import LARGE  # noqa: E402
from studies.band_mutants import MUTANTS, family, held  # noqa: E402
from world import World  # noqa: E402

CONTROLLERS = (("seed 2, gen 53", "results/4.3/seed-2/genomes/gen-0053.npz"),  # shipped
               ("seed 4, gen 140", "results/4.3/seed-4/genomes/gen-0140.npz"))
EDGE = dict(zip(X_BANDS, ("near", "middle", "far")))   # the short names of the x bands
CUBES = 10                      # test cubes in each set
CHOSEN = 2                      # edge cubes a child must hold to be run on fresh cubes
BEST = 3                        # children of each parent confirmed on LARGE's 1,000 cubes
OUT = ROOT / "results" / "studies" / "edge_mutants.csv"
FRESH = ROOT / "results" / "studies" / "edge_mutants_fresh.csv"
CONFIRM = ROOT / "results" / "studies" / "edge_mutants_confirm.csv"
COLUMNS = ["controller", "child", "bits_changed", "near_missed_held", "far_missed_held",
           "middle_kept"]                                               # OUT's
FRESH_COLUMNS = ["controller", "child", "held_of_100", "x_near", "x_middle", "x_far"]
CONFIRM_COLUMNS = ["controller", "child", "test_seed", "held_of_1000", "x_near", "x_middle",
                   "x_far"]
PATHS = ROOT / "results" / "studies" / "edge_mutants_paths.csv"
ACROSS = (-0.4, -0.2, 0.0, 0.2, 0.4)    # z, m: where the path's x is read


def cube_sets(setup, genome, w) -> dict:
    """{'near': the first CUBES test cubes at the near edge the parent misses, 'far': those at
    the far edge, 'middle': the first CUBES in the x middle it holds}."""
    sets = {"near": [], "middle": [], "far": []}
    for trial in grasp.test_trials("4.3", setup.test_trials):
        band = EDGE[band_of(trial.x, X_BANDS)]
        if len(sets[band]) < CUBES and held(setup, genome, [trial], w)[0] == (band == "middle"):
            sets[band].append(trial)
        if all(len(cubes) == CUBES for cubes in sets.values()):
            return sets
    raise SystemExit(f"fewer than {CUBES} test cubes in a set: "
                     + ", ".join(f"{band} {len(cubes)}" for band, cubes in sets.items()))


def children_part():
    rows = []
    for name, path in CONTROLLERS:
        setup, genome, children = family(path)
        w = World(setup.physics)
        sets = cube_sets(setup, genome, w)
        for k, child in enumerate([genome, *children]):
            got = {band: sum(held(setup, child, cubes, w)) for band, cubes in sets.items()}
            rows.append(dict(controller=name, child=k - 1, bits_changed=int((child != genome).sum()),
                             near_missed_held=got["near"], far_missed_held=got["far"],
                             middle_kept=got["middle"]))
            print(rows[-1], flush=True)
        mine = [r for r in rows if r["controller"] == name and r["child"] >= 0]
        for edge in ("near", "far"):
            reach = [r for r in mine if r[f"{edge}_missed_held"]]
            print(f"{name}: {len(reach)} of {MUTANTS} children hold a cube of the {CUBES} at the "
                  f"{edge} edge it misses (keeping "
                  f"{', '.join(str(r['middle_kept']) for r in reach) or '-'} of the {CUBES} it "
                  f"holds in the middle)", flush=True)
        print(f"{name}: {sum(r['middle_kept'] == CUBES for r in mine)} children keep all "
              f"{CUBES} middle cubes, {sum(r['middle_kept'] == 0 for r in mine)} none", flush=True)
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")


def chosen(measured, name) -> list:
    """The parent (-1) and the children of `name` that held CHOSEN or more edge cubes."""
    return [int(r["child"]) for r in measured if r["controller"] == name and (
        r["child"] == "-1" or int(r["near_missed_held"]) + int(r["far_missed_held"]) >= CHOSEN)]


def by_band(setup, genome, trials, w) -> dict:
    """{f'held_of_{len(trials)}': how many of `trials` `genome` holds, 'x_near', 'x_middle',
    'x_far': 'held/cubes' in each x band}."""
    got = held(setup, genome, trials, w)
    bands = band_counts([dict(x=t.x, held=g) for t, g in zip(trials, got)], "x", X_BANDS)
    return {f"held_of_{len(trials)}": sum(got),
            **{band.split(" (")[0].replace(" ", "_"): f"{n}/{total}"
               for band, (n, total) in bands.items()}}


def fresh_part():
    """The parent and every chosen child, on 100 cubes of FRESH_SEED, by x band."""
    measured = read_counts(OUT, COLUMNS, ["child", "near_missed_held", "far_missed_held"],
                           "python studies/edge_mutants.py")
    trials = grasp.test_trials("4.3", 100, FRESH_SEED)
    rows = []
    for name, path in CONTROLLERS:
        setup, genome, children = family(path)
        w = World(setup.physics)
        for k in chosen(measured, name):
            rows.append(dict(controller=name, child=k,
                             **by_band(setup, genome if k < 0 else children[k], trials, w)))
            print(rows[-1], flush=True)
    write_csv(FRESH, rows)
    print(f"wrote {FRESH.relative_to(ROOT)}")


def best_children(fresh, name) -> list:
    """The BEST children of `name` that held most of the 100 fresh cubes (the first of a tie)."""
    mine = [r for r in fresh if r["controller"] == name and r["child"] != "-1"]
    return [int(r["child"]) for r in sorted(mine, key=lambda r: -int(r["held_of_100"]))[:BEST]]


def confirm_part():
    """The parent and its BEST children on LARGE's 1,000 cubes, by x band."""
    fresh = read_counts(FRESH, FRESH_COLUMNS, ["child", "held_of_100"],
                        "python studies/edge_mutants.py fresh")
    seed, n = LARGE
    trials = grasp.test_trials("4.3", n, seed)
    rows = []
    for name, path in CONTROLLERS:
        setup, genome, children = family(path)
        w = World(setup.physics)
        for k in [-1, *best_children(fresh, name)]:
            rows.append(dict(controller=name, child=k, test_seed=seed,
                             **by_band(setup, genome if k < 0 else children[k], trials, w)))
            print(rows[-1], flush=True)
    write_csv(CONFIRM, rows)
    print(f"wrote {CONFIRM.relative_to(ROOT)}")


def crossings(path) -> list:
    """The path's x (m) at each z of ACROSS: that of its point nearest that z."""
    return [crossing(path, z) for z in ACROSS]


def paths_part():
    """Where the path without a cube of each parent and of each of its MUTANTS children
    crosses ACROSS, with the held_of_1000 of those in CONFIRM (blank for the others)."""
    confirmed = read_counts(CONFIRM, CONFIRM_COLUMNS, ["child", "held_of_1000"],
                            "python studies/edge_mutants.py confirm")
    measured = read_counts(OUT, COLUMNS, ["child", "middle_kept"], "python studies/edge_mutants.py")
    rows = []
    for name, path in CONTROLLERS:
        setup, genome, children = family(path)
        held_of = {int(r["child"]): r["held_of_1000"] for r in confirmed
                   if r["controller"] == name}
        kept = {int(r["child"]): int(r["middle_kept"]) for r in measured if r["controller"] == name}
        for k, g in enumerate([genome, *children], start=-1):
            xs = crossings(sweep(setup, g))
            rows.append(dict(controller=name, child=k, held_of_1000=held_of.get(k, ""),
                             **{f"x_at_z_{z:+.1f}": round(x, 3) for z, x in zip(ACROSS, xs)}))
        parent, mine = rows[-MUTANTS - 1], rows[-MUTANTS:]
        moved = [100 * (r["x_at_z_+0.0"] - parent["x_at_z_+0.0"]) for r in mine]
        tenth, median, ninetieth = np.percentile(moved, [10, 50, 90])
        print(f"{name}: its {MUTANTS} children's paths cross z = 0 {tenth:+.1f}, {median:+.1f}, "
              f"{ninetieth:+.1f} cm (10th, 50th, 90th percentile) from where the parent's does",
              flush=True)
        for what, near in (("within 5 cm of it", True), ("5 cm or more from it", False)):
            these = [k for k, m in enumerate(moved) if (abs(m) < 5) == near]
            print(f"  {len(these)} cross {what}: {sum(kept[k] >= 8 for k in these)} keep 8 or "
                  f"more of the {CUBES} middle cubes, {sum(kept[k] == 0 for k in these)} none",
                  flush=True)
    write_csv(PATHS, rows)
    print(f"wrote {PATHS.relative_to(ROOT)}")


def main(argv):
    if argv and argv[0] in ("-h", "--help"):
        print(__doc__)
    elif argv == ["fresh"]:
        fresh_part()
        confirm_part()
        paths_part()
    elif argv == ["confirm"]:
        confirm_part()
        paths_part()
    elif argv == ["paths"]:
        paths_part()
    elif argv:
        raise SystemExit(f"studies/edge_mutants.py: expected nothing, 'fresh', 'confirm' or "
                         f"'paths', got {' '.join(argv)}")
    else:
        children_part()
        fresh_part()
        confirm_part()
        paths_part()


if __name__ == "__main__":
    main(sys.argv[1:])
