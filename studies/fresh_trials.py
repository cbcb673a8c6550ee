"""Each shipped controller on 100 trials it was never chosen on: the test trials drawn from
other seeds (--test-seed), beside its figure on the fixed test set that chose it (the
science issue: a best-of-many figure on one test set is biased upward); then on 1,000 of a
third seed, whose count (a %, to 0.1) has a standard error of at most 1.6 points, against up
to 5 on 100. Writes results/studies/fresh_trials.csv, which tests/test_shipped.py checks.
Run from the repository root (about 2 minutes a controller on one core):

    python studies/fresh_trials.py          # all three
    python studies/fresh_trials.py 4.1      # one controller's row again, the others kept
"""
import dataclasses
import sys
from functools import partial
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import read_table, write_csv  # noqa: E402

SEEDS = (12345, 777)        # the fresh draws: 100 trials each, never seen in evolution
LARGE = (2026, 1000)        # a third fresh draw, and how many trials of it
CSV = ROOT / "results" / "studies" / "fresh_trials.csv"
COLUMNS = (["exp", "fixed_test_set"] + [f"seed_{seed}" for seed in SEEDS]
           + [f"seed_{LARGE[0]}_of_{LARGE[1]}"])


def kept_rows():
    """The rows already measured, by experiment; a file edited out of shape is refused."""
    rows = read_table(CSV, COLUMNS, str(CSV.relative_to(ROOT)),
                      "move it aside to measure every controller again")
    return {row["exp"]: row for row in rows}


def main(exps):
    if {"-h", "--help"} & set(exps):
        print(__doc__)
        return
    unknown = sorted(set(exps) - set(grasp.EXPERIMENTS))
    if unknown:
        raise SystemExit(f"unknown experiment {', '.join(unknown)}: expected any of "
                         f"{', '.join(grasp.EXPERIMENTS)}")
    kept = kept_rows()
    rows = []
    for exp in grasp.EXPERIMENTS:
        if exp not in exps and exp in kept:
            rows.append(kept[exp])
            continue
        genome, saved = runs.load_genome(ROOT / "results" / f"best-{exp}.npz")
        setup = grasp.setup_from_dict(saved)
        fixed = sum(map(partial(grasp.test_one, genome=genome, setup=setup), range(100)))
        row = {"exp": exp, "fixed_test_set": fixed}
        for seed in SEEDS:
            row[f"seed_{seed}"] = sum(map(partial(grasp.test_one, genome=genome, setup=setup,
                                                  seed=seed), range(100)))
        seed, n = LARGE
        many = dataclasses.replace(setup, test_trials=n)     # the n trials --replay draws
        held = sum(map(partial(grasp.test_one, genome=genome, setup=many, seed=seed), range(n)))
        row[f"seed_{seed}_of_{n}"] = round(100.0 * held / n, 1)
        rows.append(row)
        print(row, flush=True)
    write_csv(CSV, rows)


if __name__ == "__main__":
    main(sys.argv[1:] or list(grasp.EXPERIMENTS))
