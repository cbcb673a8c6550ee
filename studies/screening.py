"""The screening for the tapping trap (the science issue, item 2): run it, resume it, report it.

Each candidate is §4.1, seeds 1-10, 20 generations, population 100, 20 trials, under the
same engine defaults; it differs from the others only by the flags below. Run from the
repository root:

    python studies/screening.py            # the table so far (from each run's stats.csv)
    python studies/screening.py --run      # run what is left, two runs at a time, one core
                                           # each; Ctrl-C or `kill` stops, --run resumes

--run takes the runs seed by seed, every candidate in turn (seed 1 of each, then seed 2 of
each, ...), so that wherever a session stops the candidates have about as many seeds done
and their table rows can be compared. Each run is an ordinary `grasp.py` run in
results/screening/<folder>/4.1/seed-<S>/, resumed from its checkpoint; its output goes to
results/screening/<folder>/4.1/seed-<S>.log (not kept in git). The baseline's ten runs were
continued to the paper's 50 generations and became the reported §4.1 runs, so (a) is read
from results/4.1/ (at generation 20, as the others).

A candidate is dropped as soon as the rule cannot adopt it whatever its other seeds do: once
3 of its seeds have finished below 10% at generation 20, 8 of 10 can no longer grasp. Its
other seeds are not run (a run of it still going is stopped), and once every candidate but
the baseline is dropped the screening is decided and the baseline stops too.
"""
import argparse
import itertools
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import runs  # noqa: E402

OUT = ROOT / "results"
SEEDS = range(1, 11)
GENERATIONS = 20
COMMON = ["--exp", "4.1", "--generations", str(GENERATIONS), "--population", "100",
          "--trials", "20", "--replications", "1", "--workers", "1"]
# name: (its --out folder under results/, the flags that make the candidate, what it is);
# (a)'s is results/ itself: its runs, continued, are results/4.1/ (studies/reruns.sh)
CANDIDATES = {
    "a": (".", ["--draw", "shared"], "one shared draw a generation (the baseline)"),
    "b": ("screening/draw-individual", ["--draw", "individual"], "each individual's own trials"),
    "c": ("screening/draw-individual-nc-steps", ["--draw", "individual", "--nc", "steps"],
          "(b) with NC counted per step"),
    "d": ("screening/draw-individual-nc-collisions", ["--draw", "individual", "--nc", "collisions"],
          "(b) with NC counting touches 0.1 s apart"),
    # added 2026-12-25, after a pilot on the four seeds (a) held at 0% at generation 20
    "e": ("screening/nc-collisions", ["--draw", "shared", "--nc", "collisions"],
          "(a) with NC counting touches 0.1 s apart"),
}
GRASPING = 10.0         # % of the test trials at generation 20 that counts as grasping
WINS_AT_LEAST = 8       # replications of 10 that must grasp for a candidate to be adopted
BASELINE = "a"          # the rerun baseline a winner must beat on the mean


def folder(name: str, seed: int) -> Path:
    return OUT / CANDIDATES[name][0] / "4.1" / f"seed-{seed}"


def done(name: str, seed: int) -> int:
    """Generations finished (0 if the run has not begun)."""
    return len(runs.read_stats(folder(name, seed) / "stats.csv"))


def dropped(name: str) -> bool:
    """True once the rule can no longer adopt the candidate: more of its seeds have finished
    below GRASPING than the rule allows. The baseline is never dropped: it is what a
    candidate is measured against."""
    failed = len(finals(name)) - grasping(finals(name))
    return name != BASELINE and failed > len(SEEDS) - WINS_AT_LEAST


def queue() -> list:
    """The (candidate, seed) runs still to finish, seed by seed, every candidate in turn,
    leaving out the dropped candidates; empty once only the baseline is left."""
    alive = [name for name in CANDIDATES if not dropped(name)]
    if alive == [BASELINE]:
        return []
    return [(name, seed) for seed in SEEDS for name in alive if done(name, seed) < GENERATIONS]


def command(name: str, seed: int) -> list:
    return ([sys.executable, str(ROOT / "grasp.py")] + COMMON + CANDIDATES[name][1]
            + ["--seed", str(seed), "--out", str(OUT / CANDIDATES[name][0])])


def run(parallel: int):
    """Keep `parallel` runs going until the queue is empty. However it ends (done, Ctrl-C,
    `kill`, a run that failed), the runs still going are stopped cleanly first."""
    going = {}

    def stopped(signum, frame):
        raise KeyboardInterrupt                     # `kill` stops it as Ctrl-C does
    previous = signal.signal(signal.SIGTERM, stopped)
    try:
        while True:
            to_run = queue()
            for job, process in list(going.items()):
                if process.poll() is None and job not in to_run and done(*job) < GENERATIONS:
                    print(f"stopping ({job[0]}) seed {job[1]}: "
                          + (f"the rule can no longer adopt ({job[0]})" if dropped(job[0])
                             else "the screening is decided"), flush=True)
                    process.send_signal(signal.SIGINT)
                    process.wait()
                    del going[job]
                elif process.poll() is not None:
                    del going[job]
                    if process.returncode != 0:
                        raise SystemExit(f"({job[0]}) seed {job[1]} stopped with exit code "
                                         f"{process.returncode}: see its log, "
                                         f"{folder(*job).with_suffix('.log')}")
            waiting = [job for job in to_run if job not in going]
            if not waiting and not going:
                print("the screening is complete")
                return
            while waiting and len(going) < parallel:
                job = waiting.pop(0)
                log = folder(*job).with_suffix(".log")
                log.parent.mkdir(parents=True, exist_ok=True)
                print(f"starting ({job[0]}) seed {job[1]}: {' '.join(command(*job)[1:])}",
                      flush=True)
                with open(log, "a") as f:       # its own session: a stop reaches it from here
                    going[job] = subprocess.Popen(command(*job), stdout=f, stderr=subprocess.STDOUT,
                                                  cwd=ROOT, start_new_session=True)
            time.sleep(5)
    except KeyboardInterrupt:
        raise SystemExit(f"stopped; {len(queue())} runs left: `python studies/screening.py "
                         f"--run` resumes them") from None
    finally:
        for process in going.values():
            if process.poll() is None:
                process.send_signal(signal.SIGINT)  # grasp.py saves nothing half-done
        for process in going.values():
            process.wait()
        signal.signal(signal.SIGTERM, previous)


def row(name: str, seed: int) -> tuple:
    """(first generation whose best held a grasp in training, or None; test success at the
    last generation run; generations run), over the first GENERATIONS only: a run continued
    past them (the §4.1 rerun resumes these folders to 50) is still judged at generation 20."""
    rows = runs.read_stats(folder(name, seed) / "stats.csv")[:GENERATIONS]
    first = next((int(r[0]) for r in rows if int(r[3]) > 0), None)
    return first, (float(rows[-1][4]) if rows else None), len(rows)


def table() -> str:
    """Markdown: per seed and candidate, the first grasp and the test success at the 20th
    generation (gen 19: generations count from 0, as the logs and stats.csv do), then the
    two totals over the seeds that have finished."""
    names = list(CANDIDATES)
    lines = ["| seed | " + " | ".join(f"({n}) {CANDIDATES[n][2]}" for n in names) + " |",
             "|---|" + "---|" * len(names)]
    for seed in SEEDS:
        cells = []
        for n in names:
            first, test, ran = row(n, seed)
            if ran == 0:
                cells.append("")
                continue
            grasp = f"first grasp gen {first}" if first is not None else "no grasp"
            if ran >= GENERATIONS:
                cells.append(f"{grasp}; **{test:.0f}%** at gen {GENERATIONS - 1}")
            else:
                cells.append(f"{grasp}; {test:.0f}% at gen {ran - 1} ({ran} of {GENERATIONS} run)")
        lines.append(f"| {seed} | " + " | ".join(cells) + " |")
    totals = []
    for n in names:
        f = finals(n)
        total = (f"{grasping(f)} of {len(f)} at >= {GRASPING:g}%; mean "
                 f"{sum(f) / len(f):.1f}%" if f else "no seed finished")
        totals.append(total + ("; dropped: the rule can no longer adopt it" if dropped(n) else ""))
    lines.append(f"| totals at gen {GENERATIONS - 1} (finished seeds) | " + " | ".join(totals) + " |")
    return "\n".join(lines)


def grasping(tests: list) -> int:
    """How many of these test successes (%, at generation 20) count as grasping."""
    return sum(x >= GRASPING for x in tests)


def finals(name: str) -> list:
    """Test success at the 20th generation of each seed that has run it."""
    rows = [row(name, seed) for seed in SEEDS]
    return [test for first, test, ran in rows if ran >= GENERATIONS]


def decision() -> str:
    """The issue's rule (item 3): adopt a candidate only if at least 8 of its 10 replications
    reach 10% at generation 20 and its mean there beats the baseline's; else none wins."""
    alive = [n for n in CANDIDATES if not dropped(n)]
    if alive == [BASELINE]:
        return (f"no candidate wins: each had {len(SEEDS) - WINS_AT_LEAST + 1} or more seeds "
                f"below {GRASPING:g}% at gen {GENERATIONS - 1} (the {GENERATIONS}th); {best()}")
    if any(len(finals(n)) < len(SEEDS) for n in alive):
        unfinished = [f"({n}) {len(SEEDS) - len(finals(n))}" for n in alive]
        return f"no decision yet: seeds still to finish {', '.join(unfinished)}"
    mean = {n: sum(finals(n)) / len(SEEDS) for n in alive}
    winners = [n for n in alive if n != BASELINE and mean[n] > mean[BASELINE]
               and grasping(finals(n)) >= WINS_AT_LEAST]
    if not winners:
        return f"no candidate wins: {best()}"
    winner = max(winners, key=mean.get)
    return f"adopt ({winner}) {CANDIDATES[winner][2]}: mean {mean[winner]:.1f}% against {mean[BASELINE]:.1f}%"


def best() -> str:
    """The candidate to keep when none wins (item 3). Every two candidates are compared on the
    seeds both finished, so that those run further are judged on their further seeds too:
    more replications at >= GRASPING wins, then the higher mean. The one that wins against
    the most others is kept; a tie keeps the earlier candidate, the baseline first. (Until
    2026-12-25 the comparisons were made in rounds, on the seeds every candidate in the round
    had finished, and one left alone after the first round was kept without meeting the others
    on their further seeds: RESULTS.md, the screening.)"""
    def finished(names):
        return [seed for seed in SEEDS if all(done(n, seed) >= GENERATIONS for n in names)]

    def scores(pair):
        seeds = finished(pair)
        tests = {n: [row(n, seed)[1] for seed in seeds] for n in pair}
        return seeds, {n: (grasping(t), sum(t) / len(t)) for n, t in tests.items()}

    def said(pair):
        seeds, score = scores(pair)
        return (f"({pair[0]}) against ({pair[1]}) on seeds {', '.join(map(str, seeds))}: "
                + ", ".join(f"({n}) {k} of {len(seeds)} at >= {GRASPING:g}%, mean {m:.1f}%"
                            for n, (k, m) in score.items()))
    names = list(CANDIDATES)
    if not finished(names):                 # then every two share a seed
        return "no seed that every candidate finished, so no best yet"
    wins = dict.fromkeys(names, 0)
    for pair in itertools.combinations(names, 2):
        score = scores(pair)[1]
        if score[pair[0]] != score[pair[1]]:
            wins[max(pair, key=score.get)] += 1
    keep = max(names, key=wins.get)                   # max keeps the first of equals
    return (f"keep the best, ({keep}) {CANDIDATES[keep][2]}, which wins against "
            f"{wins[keep]} of the {len(names) - 1} others (" + ", ".join(
                f"({n}) {wins[n]}" for n in names if n != keep) + "), each two compared on "
            "the seeds both finished: " + "; ".join(
                said(tuple(sorted((keep, n), key=names.index))) for n in names if n != keep))


def left(parallel: int = 2) -> str:
    """What is left to run, and how long that is at the pace of the generations run so far
    (stats.csv's seconds column, each measured on one core with the other one busy too): the
    pace of the candidates still to run where they have run any, as candidates differ."""
    jobs = queue()
    generations = sum(GENERATIONS - done(*job) for job in jobs)

    def pace(names):
        return [float(r[5]) for n in names for seed in SEEDS
                for r in runs.read_stats(folder(n, seed) / "stats.csv")[:GENERATIONS]]
    seconds = pace({n for n, seed in jobs}) or pace(CANDIDATES)
    if not jobs or not seconds:
        return f"left: {len(jobs)} runs"
    hours = generations * sum(seconds) / len(seconds) / parallel / 3600
    return (f"left: {len(jobs)} runs, {generations} generations; at {sum(seconds) / len(seconds):.0f} s "
            f"a generation (the mean so far), about {hours:.0f} h with {parallel} at a time")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--run", action="store_true", help="run what is left (resumes)")
    p.add_argument("--parallel", type=int, default=2, help="runs at a time (default 2)")
    args = p.parse_args()
    if args.parallel < 1:
        p.error(f"--parallel: expected at least 1 run at a time, got {args.parallel}")
    try:
        if args.run:
            run(args.parallel)
        print(table())
        print(decision())
        print(left(args.parallel))
    except runs.UsageError as e:          # a damaged stats.csv: say which, never a traceback
        sys.exit(f"screening.py: {e}")


if __name__ == "__main__":
    main()
