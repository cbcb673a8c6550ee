"""Write results/README.md: one line for every run folder under results/, with the command
that resumes (or, for a finished run, reports) it, how far it got, and its figure; then,
from the genome files, the code versions of each replication resumed under newer code.

The command is worked out from each replication's config.json: every recorded setting that
differs from today's default for its experiment becomes the flag that sets it, so the line
stays true when a default changes. Run from the repository root:

    python studies/results_index.py
"""
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import no_arguments  # noqa: E402
from studies.screening import CANDIDATES  # noqa: E402

ABOUT = {   # what each folder is, in a few words (RESULTS.md has the rest)
    "4.1": "§4.1 as reported, under today's defaults (README, RESULTS.md); its generations "
           "0-19 are the screening's baseline (a)",
    "4.2": "§4.2 as reported: its rerun under today's defaults, 10 replications (RESULTS.md)",
    "4.3": "§4.3 as reported: its rerun under today's defaults, 10 replications (RESULTS.md)",
    "screening/draw-fixed/4.1": "a pilot: one draw of training trials for the whole run "
                                "(A6), on seeds 3, 5, 8 and 9, those the baseline held at 0% "
                                "at generation 19 (RESULTS.md)",
    "screening/gravity-0.5/4.1": "a pilot for one more candidate, A1's gravity at 0.5 m/s^2, "
                                 "on the two seeds the baseline never grasped (RESULTS.md)",
    "screening/nc-steps/4.1": "a pilot: (c)'s NC per step on the baseline's shared draw, on "
                              "seeds 3 and 5 (RESULTS.md)",
    "variants/generations-100/4.1": "§4.1's tappers, seeds 3, 5 and 8 (no grasp after "
                                    "generation 1 of the paper's 50), continued to 100 "
                                    "(RESULTS.md, §4.1)",
    "variants/generations-200/4.2": "§4.2's seed 5, a tapper (one grasp, at generation "
                                    "53, in the paper's 100), continued to 200 "
                                    "(RESULTS.md, §4.2)",
    "variants/generations-300/4.3": "§4.3's seed 8, a tapper (at most 3% of the test "
                                    "cubes in the paper's 150 generations), continued "
                                    "to 300 (RESULTS.md, §4.3)",
    "variants/solver-iterations-50/4.1": "§4.1 as reported until 2026-12-18 "
                                         "(50 solver iterations)",
    "variants/solver-iterations-50/4.2": "§4.2 as reported until 2026-12-19 "
                                         "(50 solver iterations)",
    "variants/solver-iterations-50/4.3": "§4.3 as reported until 2026-12-21 "
                                         "(50 solver iterations)",
}
RERUNS = ("4.1", "4.2", "4.3")          # studies/reruns.sh's folders
SCREENED = {folder for folder, _, _ in CANDIDATES.values()} - {"."}   # screening.py --run's


def flags(config: dict) -> list:
    """The flags that turn today's defaults for `config`'s experiment into `config`."""
    recorded = runs.complete(config)
    exp = grasp.EXPERIMENTS[recorded["exp"]]
    default = runs.setup_dict(grasp.Setup(
        exp=recorded["exp"], seed=recorded["seed"], generations=exp.generations,
        population=exp.population, parents=exp.population // 5, trials=exp.trials,
        test_trials=exp.test_trials, steps=exp.steps, remove_at=exp.remove_at,
        physics=exp.physics()))
    out = []
    for key in [k for k in default if k != "physics"] + [f"physics.{k}" for k in default["physics"]]:
        mine = recorded["physics"].get(key[8:]) if key.startswith("physics.") else recorded.get(key)
        theirs = default["physics"][key[8:]] if key.startswith("physics.") else default[key]
        if key == "parents":                    # the default is a fifth of the population
            theirs = recorded["population"] // 5
        if key in runs.NOT_COMPARED or key == "seed" or mine == theirs:
            continue
        if (key, mine) in runs.SWITCHES:
            out.append(runs.SWITCHES[(key, mine)])
        elif key in runs.VALUED_FLAGS:
            out.append(runs.as_flag(key, mine))
        else:
            out.append(f"({key} {mine!r}: no flag sets it)")
    return out


def line(out_dir: Path, exp_dir: Path) -> str:
    seeds = runs.seed_folders(exp_dir)
    configs = [json.loads((s / "config.json").read_text()) for s in seeds]
    done = [len(runs.read_stats(s / "stats.csv")) for s in seeds]
    planned = [c["generations"] for c in configs]
    numbers = sorted(c["seed"] for c in configs)
    name = exp_dir.relative_to(ROOT / "results")
    run = f"python grasp.py --exp {exp_dir.name} {' '.join(flags(configs[0]))}"
    out = f"--out {out_dir.relative_to(ROOT)}"
    if numbers == list(range(numbers[0], numbers[0] + len(numbers))):
        command = f"{run} --seed {numbers[0]} --replications {len(seeds)} {out}"
    else:                                   # seeds 3 and 5, say: one replication of each
        command = f"{run} --replications 1 {out} --seed S, for S in {', '.join(map(str, numbers))}"
    if str(out_dir.relative_to(ROOT / "results")) in SCREENED:   # seed by seed, in turn
        own = [f for f in flags(configs[0]) if not f.startswith("--generations")]
        command = f"python studies/screening.py --run (this candidate: {' '.join(own) or 'the defaults'})"
    if str(name) in RERUNS:                 # one after another, each resumed
        command = "bash studies/reruns.sh"
    status = ", ".join(f"{s.name} {d}/{p}" for s, d, p in zip(seeds, done, planned))
    figures = ", ".join(f"[{p.name}]({p.relative_to(ROOT / 'results')})"
                        for p in sorted(exp_dir.glob("*.png")))
    about = ABOUT.get(str(name)) or (
        "the science issue's screening (§4.1, seeds 1-10, 20 generations; RESULTS.md)"
        if str(name).startswith("screening/") else
        "lab scale, for ASSIGNMENTS.md's instructors" if str(name).startswith("assignments/")
        else "a variant: the flags say what differs")
    return f"| `{name}` | {about} | `{' '.join(command.split())}` | {status} | {figures} |"


def versions(exp_dir: Path) -> str:
    """A line for each of a folder's replications that ran under more than one version of
    the code, with the generations of each, from its genome files ('' if none did)."""
    out = []
    for seed in runs.seed_folders(exp_dir):
        history = runs.code_history(seed)
        if len(history) > 1:
            spans = ", ".join(f"{v} {a}-{b}" if a < b else f"{v} {a}" for v, a, b in history)
            out.append(f"- `{exp_dir.relative_to(ROOT / 'results')}` {seed.name}: {spans}")
    return "\n".join(out)


def main():
    folders = [ROOT / "results" / e for e in ("4.1", "4.2", "4.3")]
    folders += sorted(p for p in (ROOT / "results").glob("*/4.*") if p.is_dir())   # rerun/
    folders += sorted(p for p in (ROOT / "results").glob("*/*/4.*") if p.is_dir())
    rows, resumed = [], []
    for exp_dir in folders:
        if list(exp_dir.glob("seed-*/config.json")):
            rows.append(line(exp_dir.parent, exp_dir))
            resumed.append(versions(exp_dir))
    text = """# What is in results/

Written by `python studies/results_index.py` from each run's config.json and stats.csv.
The command resumes a run that is not finished and reports one that is; it names every
setting that differs from today's defaults (so the engine settings of runs made before
2026-12-17 show as `--solver-iterations 50`, and the shared trial draw as `--draw shared`). Reported runs keep every
generation's best genome (`genomes/`); a variant keeps its best as `best.npz` (and the
genomes a study reads). The shipped controllers are `best-4.1.npz`, `best-4.2.npz`,
`best-4.3.npz`; `studies/` holds what the scripts in the top-level `studies/` measured.

| folder | what | command | generations done | figures |
|---|---|---|---|---|
""" + "\n".join(rows) + """

## Runs resumed under newer code

Each genome file records the version of the code (a hash of the sources, as in config.json)
that evaluated its generation; a run resumed after the code changed shows the versions it
ran under, with their generations. `python studies/rescore.py` scores the first and the last
generation of each version again under today's code (results/studies/rescore.csv).

""" + "\n".join(filter(None, resumed)) + "\n"
    (ROOT / "results" / "README.md").write_text(text)
    print(text)


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
