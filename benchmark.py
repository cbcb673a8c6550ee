"""Speed of the simulation, printed as figures (not a test: these machines are shared).

Everything is measured in one run, so compare the ratios, not the figures of two runs:

1. engine costs: a fixed set of §4.1 trials (four random genomes and the shipped controller,
   four test trials each) under each engine setting alone and combined, each in a fresh
   process (some Bullet settings are process-wide): whole-trial steps/s, the speed-up over
   the settings used before 2026-12-17, and how many trial outcomes are bit-identical;
2. the trial loop against physics alone (the same motor commands replayed) for §4.1 and
   §4.3, and one network step in NumPy against plain Python lists;
3. whole evaluations with 1 and 2 worker processes, before and now, on 16 genomes from the
   §4.1 runs reported until 2026-12-18 (early and evolved alike, as a population is), and the
   seconds a paper-scale §4.1 generation (100 x 20 trials + 100 test trials of 800 steps)
   would take.

    python benchmark.py            # about 6 minutes on 2 cores
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import multiprocessing
import statistics
import time
from functools import partial
from operator import mul
from pathlib import Path

import numpy as np

import ga
import grasp
import network
import runs
import world
from cli import whole

ROOT = Path(__file__).resolve().parent
BEFORE = dict(solver_iterations=50, near_pairs_only=False)   # the settings of every run until 2026-12-17
NOW = dict(solver_iterations=world.Physics.solver_iterations,
           near_pairs_only=world.Physics.near_pairs_only)

# name: (Physics fields, extra setPhysicsEngineParameter arguments). The extras are measured
# only; they are not settings of the project (RESULTS.md says why).
ENGINE_CASES = {
    "before: 50 iterations, every pair": (BEFORE, {}),
    "50 iterations, near pairs only": (dict(BEFORE, near_pairs_only=True), {}),
    "30 iterations, near pairs only": (dict(BEFORE, solver_iterations=30, near_pairs_only=True), {}),
    "30 iterations, every pair": (dict(BEFORE, solver_iterations=30), {}),
    "20 iterations, every pair": (dict(BEFORE, solver_iterations=20), {}),
    "10 iterations, every pair": (dict(BEFORE, solver_iterations=10), {}),
    "no self-collision at all (not §4.3)": (dict(BEFORE), {"self_collision": False}),
    "enableConeFriction=0": (BEFORE, {"enableConeFriction": 0}),
    "contactBreakingThreshold=0.01": (BEFORE, {"contactBreakingThreshold": 0.01}),
    "now: 30 iterations, every pair": (NOW, {}),
}


def shipped(exp):
    return runs.load_genome(ROOT / "results" / f"best-{exp}.npz")[0]


def random_genome(setup, seed):
    return np.random.default_rng(seed).integers(0, 2, setup.genome_bits, dtype=np.uint8)


def setup_for(exp, fields):
    e = grasp.EXPERIMENTS[exp]
    return grasp.Setup(exp=exp, seed=1, generations=1, population=e.population, parents=20,
                       trials=20, test_trials=100, steps=e.steps, remove_at=e.remove_at,
                       physics=dataclasses.replace(e.physics(), **fields))


def engine_case(case, repeats):
    """(best seconds of `repeats`, outcomes) of the fixed trial set under one engine case;
    run in a process of its own."""
    fields, extra = ENGINE_CASES[case]
    if "self_collision" in extra:
        fields, extra = dict(fields, self_collision=extra["self_collision"]), {}
    setup = setup_for("4.1", fields)
    w = world.World(setup.physics)
    if extra:                   # applied after every rebuild, as the world's own settings are
        build = w.build
        w.build = lambda trial: (build(trial), w.client.setPhysicsEngineParameter(**extra))
    genomes = [random_genome(setup, k) for k in range(4)] + [shipped("4.1")]
    trials = grasp.test_trials("4.1", 100)[::25]
    best, outcomes = math.inf, None
    for _ in range(repeats):
        t, outcomes = time.process_time(), []
        for genome in genomes:
            net = grasp.controller_for(setup, genome)
            for trial in trials:
                net.reset()
                out = grasp.run_trial(w, net, trial, setup.steps, setup.remove_at)
                outcomes.append((out.grasped, out.held, out.height, out.onsets))
        best = min(best, time.process_time() - t)
    return best, outcomes, len(outcomes) * setup.steps


def engine_figures(repeats):
    print("1. Engine costs: §4.1, 20 trials x 800 steps (4 random genomes and the shipped "
          "controller), one core, best of", repeats)
    ctx = multiprocessing.get_context("spawn")
    results = {}
    for case in ENGINE_CASES:
        with ctx.Pool(1) as pool:
            results[case] = pool.apply(engine_case, (case, repeats))
    base_seconds, base_outcomes, steps = results["before: 50 iterations, every pair"]
    for case, (seconds, outcomes, _) in results.items():
        same = sum(a == b for a, b in zip(outcomes, base_outcomes))
        grasps = sum(o[0] and o[1] for o in outcomes)
        print(f"  {case:40s} {steps / seconds:7.0f} steps/s  x{base_seconds / seconds:4.2f}  "
              f"identical outcomes {same:2d}/{len(outcomes)}  held grasps {grasps}")


def full_loop(w, controller, trial, setup, record=None):
    """One trial through grasp.run_trial; `record` collects the speeds sent each step."""
    drive = w.drive
    if record is not None:
        w.drive = lambda speeds: (record.append(speeds), drive(speeds))
    t = time.perf_counter()
    grasp.run_trial(w, controller, trial, setup.steps, setup.remove_at, setup.experiment.sensors)
    seconds = time.perf_counter() - t
    w.drive = drive
    return setup.steps / seconds


def physics_only(w, commands, trial, setup):
    """The recorded commands replayed: the cost of PyBullet alone on the same trajectory
    (the world's rebuild included, as in run_trial)."""
    t = time.perf_counter()
    w.build(trial)
    for step, speeds in enumerate(commands):
        if step == setup.remove_at:
            w.remove_plane()
        w.drive(speeds)
        w.step()
    return len(commands) / (time.perf_counter() - t)


def spread(values):
    return f"{statistics.median(values):7.0f} ({min(values):.0f}-{max(values):.0f})"


def loop_figures(repeats):
    print("2. The trial loop against physics alone (the same commands replayed), one core, "
          f"steps/s, medians of {repeats} (min-max)")
    for exp in ("4.1", "4.3"):
        setup = setup_for(exp, NOW)
        trial = world.Trial("cube", (0.2,), 300.0, 0.0)
        cases = [(f"{exp} random genome (contact-light)",
                  lambda: grasp.controller_for(setup, random_genome(setup, 1))),
                 (f"{exp} shipped controller (contact-heavy)",
                  lambda: grasp.controller_for(setup, shipped(exp)))]
        for name, make_controller in cases:
            w = world.World(setup.physics)
            full, bare = [], []
            for _ in range(repeats):
                commands = []
                full.append(full_loop(w, make_controller(), trial, setup, commands))
                bare.append(physics_only(w, commands, trial, setup))
            ratio = statistics.median(f / b for f, b in zip(full, bare))
            print(f"  {name:40s} physics-only {spread(bare)}  full loop {spread(full)}  "
                  f"ratio {ratio:.2f}")
    network_figures()


def network_figures(repeats=5, steps=20000):
    """network.py (NumPy) against the same computation on plain Python lists."""
    rng = np.random.default_rng(0)
    for arch, n in ((network.PERCEPTRON, 15), (network.RECURRENT, 20)):
        params = ga.decode(rng.integers(0, 2, arch.n_params * ga.BITS), arch.ranges())
        sensors = list(rng.random(n))
        timings = {}
        for name, net in (("NumPy", network.Network(arch, params)),
                          ("lists", list_network(arch, params))):
            times = []
            for _ in range(repeats):
                t = time.perf_counter()
                for _ in range(steps):
                    net(sensors)
                times.append((time.perf_counter() - t) / steps * 1e6)
            timings[name] = statistics.median(times)
        print(f"  {arch.n_inputs}->{arch.n_hidden}->9 network step: NumPy {timings['NumPy']:.1f} us, "
              f"plain lists {timings['lists']:.1f} us")


def list_network(arch, params):
    """The same computation on plain Python lists, for comparison only."""
    p = [float(x) for x in params]
    i, h, o = arch.n_inputs, arch.n_hidden, arch.n_outputs
    rows = lambda flat, width: [flat[k:k + width] for k in range(0, len(flat), width)]
    logistic = lambda a: 1.0 / (1.0 + math.exp(-a))
    if h == 0:
        w, b = rows(p[:i * o], i), p[i * o:]
        return lambda s: [logistic(bj + sum(map(mul, row, s))) for row, bj in zip(w, b)]
    w_in, w_rec = rows(p[:i * h], i), rows(p[i * h:i * h + h * h], h)
    k = i * h + h * h
    b_h, tau = p[k:k + h], p[k + h:k + 2 * h]
    w_out, b_out = rows(p[k + 2 * h:k + 2 * h + h * o], h), p[k + 2 * h + h * o:]
    state = [[0.0] * h]

    def step(s):
        prev = state[0]
        state[0] = [t * x + (1 - t) * logistic(b + sum(map(mul, wi, s)) + sum(map(mul, wr, prev)))
                    for wi, wr, b, t, x in zip(w_in, w_rec, b_h, tau, prev)]
        return [logistic(b + sum(map(mul, row, state[0]))) for row, b in zip(w_out, b_out)]
    return step


def population_like(n):
    """`n` genomes from the §4.1 runs reported until 2026-12-18 (50 solver iterations):
    generations 0-30 of four replications."""
    folder = ROOT / "results/variants/solver-iterations-50/4.1"
    paths = sorted(folder.glob("seed-[1269]/genomes/gen-00[0-3]0.npz"))
    return [runs.load_genome(p)[0] for p in paths][:n]


def throughput(setup, workers, genomes):
    evaluate = partial(grasp.evaluate, generation=0, setup=setup)
    if workers == 1:
        t = time.perf_counter()
        list(map(evaluate, genomes))
    else:
        with multiprocessing.get_context("spawn").Pool(workers) as pool:
            pool.map(evaluate, genomes[:workers])          # start-up outside the timing
            t = time.perf_counter()
            pool.map(evaluate, genomes, chunksize=1)
    return len(genomes) * setup.trials * setup.steps / (time.perf_counter() - t)


def evaluation_figures(n_genomes, trials, repeats):
    print(f"3. Whole evaluations ({n_genomes} genomes from the earlier §4.1 runs, {trials} "
          f"trials each), steps/s, medians of {repeats} (min-max)")
    genomes = population_like(n_genomes)
    two = {}
    for name, fields in (("before", BEFORE), ("now", NOW)):
        setup = dataclasses.replace(setup_for("4.1", fields), trials=trials)
        one = [throughput(setup, 1, genomes) for _ in range(repeats)]
        two[name] = [throughput(setup, 2, genomes) for _ in range(repeats)]
        steps = (setup.population * 20 + 100) * setup.steps      # a paper-scale generation
        print(f"  {name:6s} 1 worker {spread(one)}  2 workers {spread(two[name])}  "
              f"2/1 {statistics.median(two[name]) / statistics.median(one):.2f}  "
              f"a paper-scale §4.1 generation on 2 cores ~{steps / statistics.median(two[name]):.0f} s")
    print(f"  now / before, 2 workers: x{statistics.median(two['now']) / statistics.median(two['before']):.2f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    count = whole(1)                     # grasp.py's check: a whole number, at least 1
    p.add_argument("--repeats", type=count, default=3, help="repetitions per figure (default 3)")
    p.add_argument("--genomes", type=count, default=16,
                   help="genomes per throughput run (default 16)")
    p.add_argument("--trials", type=count, default=4, help="trials per genome in part 3 (default 4)")
    args = p.parse_args()
    print(f"PyBullet DIRECT, {world.TIME_STEP * 1000:.0f} ms steps; settings before: {BEFORE}; "
          f"now: {NOW}")
    engine_figures(args.repeats)
    loop_figures(args.repeats)
    evaluation_figures(args.genomes, args.trials, args.repeats)


if __name__ == "__main__":
    main()
