"""Do today's code and the code that made a record give the same numbers? Each reported
replication (results/4.1, 4.2, 4.3) and each continuation past the paper's generations
(results/variants/generations-*) ran under several versions of the code as the project grew:
a resume runs the code of its day, and each genome file records the version that evaluated
its generation (runs.code_history). This study takes the first and the last generation that
each version ran, scores that generation's best again on its generation's training trials
under today's code, and compares the fitness and grasps with the genome file's and
stats.csv's. A match says that the version made the numbers today's code makes (on this kind
of machine: RESULTS.md, "Same numbers on any machine"). Writes results/studies/rescore.csv.
Run from the repository root (about 5 minutes on one core):

    python studies/rescore.py
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402

CSV = ROOT / "results" / "studies" / "rescore.csv"


def picks(history: list, after: int = 0) -> list:
    """The generations to score again: the first and the last that each code version ran
    (`history` as runs.code_history gives it), leaving out those before `after` (a
    continuation's first generations are its reported run's, scored there)."""
    chosen = {g for _, first, last in history for g in (first, last)}
    return sorted(g for g in chosen if g >= after)


def rescore(folder: Path, generation: int, stats: list) -> dict:
    """One generation's best, scored again: what its records say (`stats`, the folder's
    stats.csv rows, which runs.read_stats checked against the genome files) and what today's
    code gives."""
    genome, saved = runs.load_genome(folder / "genomes" / f"gen-{generation:04d}.npz")
    row = stats[generation]
    recorded, grasps_recorded = float(row[1]), int(row[3])
    setup = grasp.setup_from_dict(saved)
    if setup.draw == "individual":   # its trials depend on the individual's index, not kept
        raise SystemExit(f"{folder}: trials drawn per individual; its bests cannot be re-scored")
    fit, grasps = grasp.evaluate(genome, generation, setup)
    shown = folder.relative_to(ROOT) if folder.is_relative_to(ROOT) else folder
    return {"folder": str(shown), "generation": generation,
            "code_version": saved.get("code_version"), "recorded_fitness": recorded,
            "recorded_grasps": grasps_recorded, "rescored_fitness": fit, "rescored_grasps": grasps,
            "same": fit == recorded and grasps == grasps_recorded}


def folders() -> list:
    """(replication folder, first generation to score) for every run this study checks."""
    out = [(f, 0) for exp in grasp.EXPERIMENTS for f in runs.seed_folders(ROOT / "results" / exp)]
    for exp_dir in sorted((ROOT / "results" / "variants").glob("generations-*/4.*")):
        paper = grasp.EXPERIMENTS[exp_dir.name].generations
        out += [(f, paper) for f in runs.seed_folders(exp_dir)]
    return out


def main():
    rows = []
    try:
        for folder, after in folders():
            stats = runs.read_stats(folder / "stats.csv")
            for generation in picks(runs.code_history(folder), after):
                rows.append(rescore(folder, generation, stats))
                print(rows[-1], flush=True)
    except runs.UsageError as e:        # a damaged stats.csv or genome file: named, not traced
        raise SystemExit(str(e)) from None
    write_csv(CSV, rows)
    same = sum(r["same"] for r in rows)
    versions = sorted({r["code_version"] for r in rows})
    print(f"{same} of {len(rows)} bests give their recorded fitness and grasps under today's "
          f"code ({runs.code_version()}); they were made by {len(versions)} code versions: "
          f"{', '.join(versions)}")


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
