"""What becomes of a first grasp? (RESULTS.md, Summary: the tapping trap is the step from a
first, mostly lucky grasp to about five.)

A first grasp is a generation whose best holds (A7) a training trial after a generation
whose best held none, or at generation 0 (as the Summary counts them, from stats.csv). For
each in the reported runs (results/4.1, 4.2, 4.3), this study runs that best again:

- on its own training trials: which of them it holds (a check that today's code gives the
  recorded count);
- on the next generation's training trials, unchanged: would a copy of it, which §3.2 never
  keeps (no elitism), have grasped again on the trials the next generation met?
- as MUTANTS children made as §3.2 makes them (each bit replaced by a random one with
  probability 0.02), each on the trials the parent held: does a child keep the grasp on the
  very trial?

and writes results/studies/first_grasps.csv (a row a first grasp) and prints the totals
against what the next generation's best did. The children are not run on new trials (about
ten times the cost), so the two measures bound what the draw and the mutation each take away. Run from the repository root
(about 15 minutes on 2 cores; --workers 1 for one):

    python studies/first_grasps.py
"""
import argparse
import multiprocessing
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import ga  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import write_csv  # noqa: E402
from studies.assignments import outcomes  # noqa: E402
from world import World  # noqa: E402

EXPERIMENTS = ("4.1", "4.2", "4.3")
MUTANTS = 100       # children of each first grasper, each run on the trials it held
MUTANT_STREAM = 5   # their random stream is (seed, generation, this): not one evolution used
COPIES = 5          # the children each parent has in the next generation (§3.2: 5 copies each)
CSV = ROOT / "results" / "studies" / "first_grasps.csv"


def first_grasps(exp: str) -> list:
    """(folder, generation, the stats.csv rows) of every first grasp in results/<exp>."""
    events = []
    for folder in runs.seed_folders(ROOT / "results" / exp):
        stats = runs.read_stats(folder / "stats.csv")
        grasps = [int(r[3]) for r in stats]
        events += [(folder, g, stats) for g, k in enumerate(grasps)
                   if k > 0 and (g == 0 or grasps[g - 1] == 0)]
    return events


def held(setup, genome, trials, world) -> list:
    """Which of `trials` (their indices) `genome` holds (A7) in `world`."""
    make = lambda: grasp.controller_for(setup, genome)
    return [k for k, out in enumerate(outcomes(setup, make, trials, world)) if out.gp(setup.gp)]


def measure(event) -> dict:
    folder, generation, stats = event
    genome, saved = runs.load_genome(folder / "genomes" / f"gen-{generation:04d}.npz")
    setup = grasp.setup_from_dict(saved)
    world = World(setup.physics)
    own = grasp.training_trials(setup, generation, 0)   # shared draw (A6): every individual's
    grasped = held(setup, genome, own, world)
    last = generation + 1 >= len(stats)
    next_trials = None if last else grasp.training_trials(setup, generation + 1, 0)
    rng = np.random.default_rng([setup.seed, generation, MUTANT_STREAM])
    children = ga.mutate(np.repeat(genome[None], MUTANTS, axis=0), rng, setup.mutation)
    trials = [own[k] for k in grasped]
    kept = [len(held(setup, child, trials, world)) for child in children]
    return dict(exp=setup.exp, seed=setup.seed, generation=generation,
                recorded_grasps=int(stats[generation][3]), grasps_today=len(grasped),
                test_success=float(stats[generation][4]),
                next_best_grasps="" if last else int(stats[generation + 1][3]),
                parent_on_next_trials="" if last else len(held(setup, genome, next_trials, world)),
                children_keeping_one=sum(k > 0 for k in kept),
                children_keeping_all=sum(k == len(trials) for k in kept) if trials else 0,
                mutants=MUTANTS)


def share(part: int, whole: int) -> str:
    return f"{part} of {whole} ({100 * part / whole:.0f}%)" if whole else "none"


def summary(name: str, rows: list) -> str:
    """One line of totals over `rows` (dicts as measure() gives them)."""
    if not rows:
        return f"{name}: no first grasps"
    later = [r for r in rows if r["next_best_grasps"] != ""]
    regrasped = sum(r["next_best_grasps"] > 0 for r in later)
    parent = sum(r["parent_on_next_trials"] > 0 for r in later)
    keep = [r["children_keeping_one"] / r["mutants"] for r in rows]
    five = np.mean([1 - (1 - p) ** COPIES for p in keep])
    same = sum(r["grasps_today"] == r["recorded_grasps"] for r in rows)
    return (f"{name}: {len(rows)} first grasps ({same} hold today as many training trials as "
            f"recorded); the next generation's best grasped again after "
            f"{share(regrasped, len(later))}; the parent itself, unchanged, held one of the "
            f"next generation's trials in {share(parent, len(later))}; a mean "
            f"{100 * np.mean(keep):.0f}% (median {100 * np.median(keep):.0f}%) of its "
            f"{rows[0]['mutants']} children keep one of the trials it held, so that at least "
            f"one of {COPIES} would in {100 * five:.0f}% on average")


def report(rows: list) -> str:
    """The totals of each experiment, of all, and of the first grasps of 1-2 trials (the
    lucky ones) by what the next generation's best did."""
    lone = [r for r in rows if r["grasps_today"] <= 2 and r["next_best_grasps"] != ""]
    lines = [summary(exp, [r for r in rows if r["exp"] == exp]) for exp in EXPERIMENTS]
    lines += [summary("all", rows),
              summary("1-2 trials, grasped again next", [r for r in lone if r["next_best_grasps"]]),
              summary("1-2 trials, lost next", [r for r in lone if not r["next_best_grasps"]])]
    return "\n".join(lines)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    args = p.parse_args(argv)
    if args.workers < 1:
        p.error(f"--workers: expected at least 1, got {args.workers}")
    events = [e for exp in EXPERIMENTS for e in first_grasps(exp)]
    print(f"{len(events)} first grasps in results/4.1-4.3", flush=True)
    with multiprocessing.Pool(args.workers) as pool:
        rows = []
        for row in pool.imap(measure, events):
            rows.append(row)
            print(row, flush=True)
    write_csv(CSV, rows)
    print(report(rows))
    print(f"wrote {CSV.relative_to(ROOT)}")


if __name__ == "__main__":
    main(sys.argv[1:])
