"""The command line: flags -> one Setup per replication -> a run (grasp.py), or a way of
looking at results (figures.py). Every flag either acts in the mode it is given with or is
refused, naming the mode it belongs to; bad input gets a message, never a traceback.

    python grasp.py --exp 4.1 --quick       # grasp.py hands its command line to main() here
    python grasp.py --help
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import os
import signal
import sys
from pathlib import Path

import figures
import runs
from grasp import (DRAWS, EXPERIMENTS, GP_READINGS, NC_READINGS, SILENCE, TEST_SEED, Setup,
                   run_experiment, test_trials)
from runs import UsageError
from world import Physics, starts_inside

QUICK = dict(population=20, trials=4, test_trials=10, generations=15)
# --quick: NOT the paper's scale. A small population on few trials, to watch evolution
# work (fitness rising, first grasps) in a few minutes on 2 cores.


def whole(low: int):
    """An argparse type: a whole number >= low, refused clearly otherwise."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"expected a number of at least {low}, got {value}")
        return value
    return parse


positive = whole(1)
non_negative = whole(0)         # seeds (NumPy's generators take 0 and up), trial indices


def finite(text: str) -> float:
    """An argparse type: any finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text}")
    return value


def probability(text: str) -> float:
    """An argparse type: a number in [0, 1]."""
    value = at_least(0.0)(text)
    if value > 1.0:
        raise argparse.ArgumentTypeError(f"expected a probability between 0 and 1, got {text}")
    return value


def at_least(low: float, inclusive: bool = True):
    """An argparse type: a number >= low (> low if not inclusive), refused clearly otherwise."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or value < low or (value == low and not inclusive):
            raise argparse.ArgumentTypeError(
                f"expected a number {'at least' if inclusive else 'above'} {low:g}, got {text}")
        return value
    return parse


def parser() -> argparse.ArgumentParser:
    table = "\n".join(f"  {k}: {e.title}; {e.trials} trials x {e.steps} steps (plane removed "
                      f"after {e.remove_at}), {e.generations} generations, {e.sensors} contact "
                      f"sensors, {e.hidden} internal neurons, Figure {e.figure}; paper: "
                      f"{e.paper_result}" for k, e in EXPERIMENTS.items())
    p = argparse.ArgumentParser(
        prog="grasp.py", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Bianco & Nolfi (2004): evolve a neural controller that grasps objects "
                    "with a simulated arm, using touch and joint-angle sensors only.",
        epilog=f"experiments (paper's scale unless overridden):\n{table}\n\n"
               f"examples:\n  python grasp.py --exp 4.1 --quick\n  python grasp.py --exp 4.2\n"
               f"  python grasp.py --exp 4.2 --plot\n"
               f"  python grasp.py --replay runs/4.2/seed-1/genomes/gen-0099.npz --gui")
    p.add_argument("--exp", choices=list(EXPERIMENTS), help="the paper's experiment (section)")
    g = p.add_argument_group("scale (defaults: the paper's, from the table below)")
    g.add_argument("--replications", type=positive, help="replications to run (paper: 10)")
    g.add_argument("--seed", type=non_negative, default=1, help="seed of the first replication; "
                   "replication k uses seed+k (default 1)")
    g.add_argument("--generations", type=positive, help="generations per replication")
    g.add_argument("--population", type=positive, help="individuals per generation (paper: 100); "
                   "the best fifth reproduce, 5 copies each")
    g.add_argument("--trials", type=positive, help="trials per individual")
    g.add_argument("--test-trials", type=positive, help="test trials for each generation's best "
                   "(paper: 100)")
    g.add_argument("--quick", action="store_true", help="NOT the paper's scale: population 20, "
                   "4 trials, 10 test trials, 15 generations, to see evolution work in minutes")
    g.add_argument("--mutation", type=probability, default=Setup.mutation, help=f"probability "
                   f"that each bit of a copy is replaced by a random bit (§3.2: {Setup.mutation})")
    g.add_argument("--parents", type=positive, help="individuals that reproduce, each with "
                   "population / parents copies (§3.2: the best 20 of 100, i.e. a fifth)")
    g.add_argument("--elitism", action="store_true", help="keep each parent unmutated among "
                   "its children (not in the paper)")
    g.add_argument("--nc", choices=NC_READINGS, default=Setup.nc, help="A5, how NC counts "
                   "touches: each new touch once (default), per step, each finger segment "
                   "once a trial, or each touch after 0.1 s apart (a vibrating finger's "
                   "re-touches are one collision)")
    g.add_argument("--draw", choices=DRAWS, default=Setup.draw, help="A6, training trials: "
                   "one random draw a generation shared by all (default), each "
                   "individual its own (screened: grasped in fewer seeds, RESULTS.md), or one "
                   "draw for the whole run (piloted)")
    g.add_argument("--gp", choices=GP_READINGS, default=Setup.gp, help="A7, when a trial counts "
                   "as grasped: the paper's test at the last step and held by the robot at every "
                   "step after the plane went (default), or the paper's test alone")
    g.add_argument("--direct-links", action="store_true", help="§4.3 only: add sensor -> motor "
                   "links beside the internal neurons (not in the paper)")
    g.add_argument("--silence", choices=SILENCE, default=Setup.silence, help="an ablation, not "
                   "in the paper: hold the contact or the proprioceptive inputs at 0 (in a run, "
                   "or with --replay)")
    g = p.add_argument_group("world (assumptions A1-A3 and §3.1's friction; see README)")
    g.add_argument("--gravity", type=at_least(0.0), help=f"m/s^2 (default {Physics.gravity}; "
                   f"with --replay: instead of the genome's own, as the world flags below)")
    g.add_argument("--motor-gain", type=at_least(0.0, inclusive=False),
                   help=f"1/s, speed = gain x angle error (default {Physics.motor_gain})")
    g.add_argument("--friction", type=at_least(0.0), help=f"friction coefficient of every pair "
                   f"of bodies (default {Physics.friction}, §3.1)")
    twists = ", ".join(f"{e.base_twist:g} for §{x}" for x, e in EXPERIMENTS.items())
    g.add_argument("--base-twist", type=at_least(0.0),
                   help=f"deg, the arm's base turned about its axis, which decides where the "
                        f"hand starts (A2; default {twists}); values that put the hand "
                        f"inside an object at the start are refused")
    g.add_argument("--no-wrist-collision", dest="wrist_collision", action="store_false",
                   help="let the fingers pass through the wrist's box, which a bent wrist "
                        "drives the second finger into (hand geometry; see README)")
    g.add_argument("--near-self-pairs", dest="near_pairs_only", action="store_true",
                   help="test self-collision only between the pairs of robot parts that can "
                        "meet (world.SELF_CONTACT_PAIRS): the same physics, and measured no faster")
    g.add_argument("--solver-iterations", type=positive,
                   help=f"PyBullet's constraint solver iterations (default "
                        f"{Physics.solver_iterations}); fewer are faster but change the physics")
    g = p.add_argument_group("running")
    g.add_argument("--workers", type=positive, default=2, help="processes (default 2)")
    g.add_argument("--out", type=Path, default=Path("runs"), help="output folder (default runs/)")
    g.add_argument("--dask", metavar="ADDRESS", help="evaluate on an existing Dask cluster: the "
                   "scheduler's address, e.g. tcp://10.0.0.5:8786 (pip install -r "
                   "requirements-dask.txt; each worker needs this project, see README)")
    g.add_argument("--fresh", action="store_true", help="delete an existing run of the same "
                   "seed and start it over (otherwise a run resumes from its checkpoint)")
    g = p.add_argument_group("looking at results")
    g.add_argument("--replay", type=Path, metavar="FILE", help="run a saved genome on its "
                   "experiment's test trials and print each outcome")
    g.add_argument("--test-seed", type=non_negative, metavar="N", help="with --replay: draw "
                   "the test trials from seed N instead of the fixed set every generation was "
                   f"tested on (seed {TEST_SEED}), to try a controller on trials it was never "
                   "chosen on")
    g.add_argument("--gui", action="store_true", help="with --replay: open PyBullet's window")
    g.add_argument("--plot", nargs="*", type=Path, metavar="DIR", help="draw Figure 4, 7 or 10 "
                   "of --exp from the runs in --out; given folders (run folders, or --out "
                   "folders), overlay their curves, labelled, in one figure")
    g.add_argument("--plot-trial", action="store_true", help="with --replay and --trial-index: "
                   "one PNG of that trial, step by step: touch sensors, joint angles and the "
                   "desired ones, the object's height")
    g.add_argument("--shift", nargs=2, type=finite, metavar=("DX", "DZ"), help="with --replay: "
                   "move every test object by DX, DZ metres")
    g.add_argument("--ship", action="store_true", help="copy the best genome of --exp's runs "
                   "in --out (by test success) to <out>/best-<exp>.npz")
    g.add_argument("--snapshots", type=Path, metavar="FILE", help="eight frames of one trial "
                   "of a genome (Figures 5, 8), saved as a PNG in --out")
    g.add_argument("--trajectory", type=Path, metavar="FILE", help="Figure 11: the hand's x-z "
                   "path of a §4.3 genome, saved as a PNG in --out")
    g.add_argument("--trial-index", type=non_negative, metavar="K", help="one test trial only: the "
                   "one --snapshots films (default 0), or the one --replay runs")
    g.add_argument("--picture", type=Path, metavar="PNG", help="draw the arm in its initial "
                   "posture beside a cube (the counterpart of Figure 3)")
    return p


def setups_from(args) -> list:
    e = EXPERIMENTS[args.exp]
    scale = dict(QUICK) if args.quick else {}
    for name in ("generations", "population", "trials", "test_trials"):
        if getattr(args, name) is not None:
            scale[name] = getattr(args, name)
    population = scale.get("population", e.population)
    parents = args.parents or population // 5
    if args.parents is None and population % 5:
        raise UsageError(f"--population {population}: use a multiple of 5 (the best fifth "
                         f"reproduce with 5 copies each, §3.2)")
    if population % parents or parents > population:
        raise UsageError(f"--parents {parents} with --population {population}: each parent "
                         f"needs the same number of copies, so use a divisor of {population}")
    n = args.replications or (1 if args.quick else e.replications)
    twist = e.base_twist if args.base_twist is None else args.base_twist
    physics = dataclasses.replace(Physics(base_twist=twist, wrist_collision=args.wrist_collision,
                                          near_pairs_only=args.near_pairs_only),
                                  **world_overrides(args))
    if twist != e.base_twist:           # the defaults are tested (test_scripted.py)
        inside = starts_inside(physics, test_trials(args.exp, 100))
        if inside:
            raise UsageError(f"--base-twist {twist:g} puts the hand inside the object "
                             f"at the start in {len(inside)} of §{args.exp}'s 100 test trials "
                             f"(the first: trial {inside[0]}); §{args.exp}'s default "
                             f"{e.base_twist:g} leaves every object clear")
    return [Setup(exp=args.exp, seed=args.seed + k,
                  generations=scale.get("generations", e.generations), population=population,
                  parents=parents, trials=scale.get("trials", e.trials),
                  test_trials=scale.get("test_trials", e.test_trials), steps=e.steps,
                  remove_at=e.remove_at, physics=physics, elitism=args.elitism,
                  mutation=args.mutation,
                  direct=args.direct_links, nc=args.nc, draw=args.draw, gp=args.gp,
                  silence=args.silence) for k in range(n)]


def world_overrides(args) -> dict:
    """The world flags given on the command line, as Physics fields."""
    return {k: getattr(args, k) for k in ("gravity", "motor_gain", "friction",
                                          "solver_iterations") if getattr(args, k) is not None}


def stop(signum, frame):
    raise KeyboardInterrupt     # `kill PID` stops a run as cleanly as Ctrl-C does


FIGURE_MODES = ("replay", "snapshots", "trajectory", "picture", "plot", "ship")  # figures.main
RUN_FLAGS = ("replications", "seed", "generations", "population", "trials", "quick", "elitism",
             "mutation", "parents",
             "nc", "draw", "gp", "direct_links", "silence", "gravity", "motor_gain", "friction",
             "base_twist", "wrist_collision", "near_pairs_only", "solver_iterations", "workers",
             "dask", "fresh")
# What each mode takes besides its own flag; every other flag given with it is refused.
MODE_FLAGS = {"run": RUN_FLAGS + ("exp", "out", "test_trials"),
              "replay": ("exp", "test_trials", "test_seed", "gui", "trial_index", "gravity",
                         "motor_gain", "friction", "solver_iterations", "shift", "silence",
                         "plot_trial", "out"),
              "snapshots": ("trial_index", "out"), "trajectory": ("out",), "picture": (),
              "plot": ("exp", "out"), "ship": ("exp", "out")}


def check_flags(args):
    """Every flag given either acts in the mode asked for or is refused, naming its mode."""
    defaults = parser()
    given = {k for k, v in vars(args).items() if v != defaults.get_default(k)}
    modes = [m for m in FIGURE_MODES if m in given]
    if len(modes) > 1:
        raise UsageError(f"{' and '.join('--' + m for m in modes)}: one thing at a time, please")
    mode = modes[0] if modes else "run"
    flags = {a.dest: a.option_strings[0] for a in defaults._actions if a.option_strings}
    for k in sorted(given - set(MODE_FLAGS[mode]) - {mode}):
        flag = flags[k]                             # --no-wrist-collision for wrist_collision
        owners = [f"--{m}" if m != "run" else "a run (--exp without --replay, --plot, ...)"
                  for m, allowed in MODE_FLAGS.items() if k in allowed or k == m]
        doing = f"--{mode}" if mode != "run" else "a run"
        raise UsageError(f"{flag} does not apply to {doing}: it belongs to "
                         f"{' or '.join(owners)}. Nothing was run; drop {flag} or change the mode.")
    return mode


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    signal.signal(signal.SIGTERM, stop)
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:   # started in the background by a
        signal.signal(signal.SIGINT, signal.default_int_handler)   # shell: Ctrl-C ignored
    running = False
    try:
        if check_flags(args) != "run":
            figures.main(args, world_overrides(args))
        elif args.exp is None:
            parser().error("say which experiment: --exp 4.1, 4.2 or 4.3 (or --replay FILE)")
        else:
            running = True
            run_experiment(setups_from(args), args.out, args.workers, args.fresh, args.dask)
            if args.quick:
                runs.say(quick_summary(setups_from(args), args.out))
    except UsageError as e:
        print(f"grasp.py: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:     # the reader of the output stopped (| head): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # signal docs advise
        return 1
    except OSError as e:        # the disk, not the code: a file that could not be read or written
        where = f"{e.filename}: " if e.filename else ""
        kept = (" (the checkpoint of the last finished generation is kept: the same command "
                "resumes it)" if running else "")
        print(f"grasp.py: error: {where}{e.strerror or e}{kept}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("\ninterrupted: the checkpoint of the last finished generation is kept; run the "
              "same command again to resume", file=sys.stderr)
        return 130
    return 0


def quick_summary(setups, out: Path) -> str:
    """What a --quick run showed, said plainly, and where to see what a full run evolves."""
    lines = []
    for s in setups:
        rows = runs.read_stats(out / s.exp / f"seed-{s.seed}" / "stats.csv")
        grasped = [r[0] for r in rows if int(r[3]) > 0]
        best = max(rows, key=lambda r: float(r[4]))
        lines.append(f"seed {s.seed}: the best grasped in training in {len(grasped)} of "
                     f"{len(rows)} generations; best test success {float(best[4]):.0f}% "
                     f"(generation {best[0]})")
    return ("quick run done (NOT the paper's scale: a small population on few trials; its best "
            "held a grasp in training in 1 of 5 seeds measured, README). " + "; ".join(lines) +
            ". To see what a "
            f"full run evolves: python grasp.py --replay results/best-{setups[0].exp}.npz, or "
            f"--snapshots results/best-{setups[0].exp}.npz for eight frames of a grasp.")
