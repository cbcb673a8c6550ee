"""Speed of the trial loop, printed as figures (not a test: these machines are shared).

For each experiment's network, in a contact-light case (random genomes) and a
contact-heavy one (the scripted grasp, which holds the object), it prints:
  physics-only steps/s  the same trajectory with the recorded motor commands replayed
                        (setJointMotorControlArray + stepSimulation and nothing else),
  full-loop steps/s     run_trial: sensing, the network, the motors, the physics,
  their ratio           (target >= 0.90),
and the throughput of whole evaluations with 1 and 2 worker processes (target >= 1.85x).
Figures are medians of --repeats runs, with the min-max spread.

    python benchmark.py            # about two minutes on 2 cores
"""
from __future__ import annotations

import argparse
import math
import multiprocessing
import statistics
import time
from functools import partial
from operator import mul

import numpy as np

import ga
import grasp
import network


def random_genome(setup, seed):
    return np.random.default_rng(seed).integers(0, 2, setup.genome_bits, dtype=np.uint8)


def full_loop(world, controller, trial, setup, record=None):
    """One trial through grasp.run_trial; `record` collects the speeds sent each step."""
    drive = world.drive
    if record is not None:
        world.drive = lambda speeds: (record.append(speeds), drive(speeds))
    t = time.perf_counter()
    grasp.run_trial(world, controller, trial, setup.steps, setup.remove_at, setup.experiment.sensors)
    seconds = time.perf_counter() - t
    world.drive = drive
    return setup.steps / seconds


def physics_only(world, commands, trial, setup):
    """The recorded commands replayed: the cost of PyBullet alone on the same trajectory
    (the world's rebuild included, as in run_trial)."""
    t = time.perf_counter()
    world.build(trial)
    for step, speeds in enumerate(commands):
        if step == setup.remove_at:
            world.remove_plane()
        world.drive(speeds)
        world.step()
    return len(commands) / (time.perf_counter() - t)


def spread(values):
    return f"{statistics.median(values):8.0f} ({min(values):.0f}-{max(values):.0f})"


def loop_figures(setup, cases, repeats):
    for name, make_controller, trial, physics in cases:
        world = grasp.World(physics)
        full, bare = [], []
        for _ in range(repeats):
            commands = []
            full.append(full_loop(world, make_controller(), trial, setup, commands))
            bare.append(physics_only(world, commands, trial, setup))
        ratio = statistics.median(f / b for f, b in zip(full, bare))
        print(f"  {name:34s} physics-only {spread(bare)}  full loop {spread(full)}  "
              f"ratio {ratio:.2f}")


def throughput(setup, workers, genomes):
    evaluate = partial(grasp.evaluate, generation=0, setup=setup)
    t = time.perf_counter()
    if workers == 1:
        list(map(evaluate, genomes))
    else:
        with multiprocessing.get_context("spawn").Pool(workers) as pool:
            pool.map(evaluate, genomes[:workers])          # start-up outside the timing
            t = time.perf_counter()
            pool.map(evaluate, genomes, chunksize=1)
    return len(genomes) * setup.trials * setup.steps / (time.perf_counter() - t)


def network_figures(repeats=5, steps=20000):
    """network.py (NumPy) against the same computation on plain Python lists."""
    rng = np.random.default_rng(0)
    for arch, n in ((network.PERCEPTRON, 15), (network.RECURRENT, 20)):
        params = ga.decode(rng.integers(0, 2, arch.n_params * ga.BITS), arch.ranges())
        sensors = list(rng.random(n))
        timings = {}
        for name, net in (("NumPy", network.Network(arch, params)),
                          ("lists", list_network(arch, params))):
            runs = []
            for _ in range(repeats):
                t = time.perf_counter()
                for _ in range(steps):
                    net(sensors)
                runs.append((time.perf_counter() - t) / steps * 1e6)
            timings[name] = statistics.median(runs)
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


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5, help="repetitions per figure (default 5)")
    p.add_argument("--genomes", type=int, default=16, help="genomes per throughput run (default 16)")
    args = p.parse_args()
    print(f"PyBullet DIRECT, {grasp.TIME_STEP * 1000:.0f} ms steps; medians of {args.repeats} "
          f"(min-max)")
    network_figures()
    for exp in ("4.1", "4.3"):
        e = grasp.EXPERIMENTS[exp]
        setup = grasp.Setup(exp=exp, seed=1, generations=1, population=e.population, parents=20,
                            trials=2, test_trials=1, steps=e.steps, remove_at=e.remove_at,
                            physics=e.physics())
        trial = grasp.Trial("cube", (0.2,), 300.0, 0.0)
        cases = [(f"{exp} random genome (contact-light)",
                  lambda s=setup: grasp.controller_for(s, random_genome(s, 1)), trial,
                  setup.physics),
                 (f"{exp} scripted grasp (contact-heavy)",       # in the world it holds in
                  lambda: grasp.Keyframes(grasp.SCRIPTED_GRASP), trial, grasp.SCRIPTED_PHYSICS)]
        print(f"§{exp}: steps per second of one trial, one core")
        loop_figures(setup, cases, args.repeats)
        genomes = [random_genome(setup, k) for k in range(args.genomes)]
        one = [throughput(setup, 1, genomes) for _ in range(max(1, args.repeats // 2))]
        two = [throughput(setup, 2, genomes) for _ in range(max(1, args.repeats // 2))]
        print(f"  evaluations, steps/s: 1 worker {spread(one)}  2 workers {spread(two)}  "
              f"ratio {statistics.median(two) / statistics.median(one):.2f}")


if __name__ == "__main__":
    main()
