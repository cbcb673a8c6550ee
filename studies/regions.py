"""Where does a §4.3 controller hold the cube? (RESULTS.md, §4.3)

§4.3 puts the cube anywhere in x 0.75-1.25 m, z -0.5-0.5 m. This script replays one §4.3
genome on its 100 fixed test trials and on 100 fresh ones (--test-seed 12345), and counts
the cubes it held by band: the area's near edge, middle and far edge in x, and its two
sides and middle in z (each edge band a quarter of the area's width), and in the centre
(the middle band of both). It prints the table and writes one row a trial to
results/studies/regions.csv, where the rows of other genomes measured before are kept (a
genome measured again replaces its own). Run from the repository root (a few minutes on
one core):

    python studies/regions.py results/4.3/seed-2/genomes/gen-0053.npz
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from figures import X_BANDS, Z_BANDS, band_counts  # noqa: E402  (the bands --replay counts)
from studies import read_table, write_csv  # noqa: E402

CSV = ROOT / "results" / "studies" / "regions.csv"
COLUMNS = ["genome", "test_seed", "trial", "x", "z", "held"]
SEEDS = (grasp.TEST_SEED, 12345)     # the fixed test trials, then 100 fresh ones
X_MIDDLE, Z_MIDDLE = X_BANDS["x middle (0.875-1.125 m)"], Z_BANDS["z middle (-0.25-0.25 m)"]


def centre_counts(rows) -> tuple:
    """(held, trials) of `rows` in the middle band of both x and z: the area's central quarter."""
    (xlo, xhi), (zlo, zhi) = X_MIDDLE, Z_MIDDLE
    inside = [r for r in rows if xlo <= r["x"] < xhi and zlo <= r["z"] < zhi]
    return sum(r["held"] for r in inside), len(inside)


def kept_rows(name: str) -> list:
    """The rows of genomes other than `name` already measured; a table edited out of shape
    is refused before any work."""
    rows = read_table(CSV, COLUMNS, str(CSV.relative_to(ROOT)),
                      "move it aside to start the table again")
    return [row for row in rows if row["genome"] != name]


def measure(name: str, genome, setup) -> list:
    rows = []
    for seed in SEEDS:
        trials = grasp.test_trials(setup.exp, setup.test_trials, seed)
        for index, trial in enumerate(trials):
            rows.append({"genome": name, "test_seed": seed, "trial": index,
                         "x": round(trial.x, 4), "z": round(trial.z, 4),
                         "held": grasp.test_one(index, genome, setup, seed)})
    return rows


def main(args):
    if not args or args[0] in ("-h", "--help"):
        print(__doc__)
        return
    if len(args) != 1:
        raise SystemExit(f"expected one genome file, got {len(args)} arguments; for example "
                         f"python studies/regions.py results/4.3/seed-2/genomes/gen-0053.npz")
    try:
        genome, recorded = runs.load_genome(args[0])
    except runs.UsageError as e:
        raise SystemExit(str(e)) from None
    setup = grasp.setup_from_dict(recorded)
    if setup.exp != "4.3":
        raise SystemExit(f"{args[0]} is a §{setup.exp} genome; the bands are §4.3's area, so "
                         f"give a §4.3 one (results/4.3/, or a variant's 4.3/)")
    path = Path(args[0]).resolve()
    name = str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)
    kept = kept_rows(name)
    rows = measure(name, genome, setup)
    write_csv(CSV, kept + rows)
    print(name)
    for seed in SEEDS:
        held = sum(r["held"] for r in rows if r["test_seed"] == seed)
        print(f"test seed {seed}: {held} of {setup.test_trials} held")
    for key, bands in (("x", X_BANDS), ("z", Z_BANDS)):
        for band, (held, n) in band_counts(rows, key, bands).items():
            print(f"{band:26s} {held:3d} of {n:3d}  ({100 * held / max(n, 1):.0f}%)")
    held, n = centre_counts(rows)
    print(f"{'centre (both middle)':26s} {held:3d} of {n:3d}  ({100 * held / max(n, 1):.0f}%)")
    print(f"wrote {CSV.relative_to(ROOT)}")


if __name__ == "__main__":
    main(sys.argv[1:])
