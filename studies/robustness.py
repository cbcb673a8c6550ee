"""How narrow is the evolved §4.1 grasp? (issue 6, README "What makes a first held grasp so
rare?")

Runs the defaults' best controller (results/variants/base-twist-195/4.1/seed-1/best.npz,
seed 1 generation 46, 44 of the 100 test trials held under the defaults; 48 on the AVX-512
path that recorded it, RESULTS.md "Same numbers on any machine") and, for comparison, the
scripted open-loop grasp (SCRIPTED_GRASP, tuned at gravity 0.5) on the 100 §4.1 test trials
with one setting of the world changed a little at a time (A3 motor gain, §3.1's friction, A1
gravity), counting held grasps (A7). Then it makes 100 mutants of that genome as §3.2 makes
children (each bit replaced by a random one with probability 0.02) and counts how many of
the 50 test spheres (the objects it holds) each mutant holds. Writes robustness.csv and
mutants.csv in results/studies/. Run from the repository root: python studies/robustness.py
(an hour here, sharing the 2 cores with other runs).
"""
import csv
import dataclasses
import functools
import multiprocessing
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "results" / "studies"       # where the figures it measured are kept
sys.path.insert(0, str(HERE.parent))
import ga  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
from world import Keyframes, Physics, SCRIPTED_GRASP, SCRIPTED_PHYSICS, world_for  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402

ENGINE_THEN = dict(solver_iterations=50, near_pairs_only=False)   # the engine settings these
                                                                 # figures were measured with

SHIPPED = HERE.parent / "results/variants/base-twist-195/4.1/seed-1/best.npz"
CHANGES = [("defaults", {}), ("motor gain 8", dict(motor_gain=8.0)),
           ("motor gain 9", dict(motor_gain=9.0)), ("motor gain 9.5", dict(motor_gain=9.5)),
           ("motor gain 10.5", dict(motor_gain=10.5)), ("motor gain 11", dict(motor_gain=11.0)),
           ("motor gain 12", dict(motor_gain=12.0)), ("friction 0.6", dict(friction=0.6)),
           ("friction 0.8", dict(friction=0.8)), ("friction 1.0", dict(friction=1.0)),
           ("gravity 0.2", dict(gravity=0.2)), ("gravity 0.3", dict(gravity=0.3))]


def held(index, controller, physics, genome=None):
    """1 if `controller` ("shipped", "scripted" or "mutant") holds test trial `index`."""
    trial = grasp.test_trials("4.1", 100)[index]
    if controller == "scripted":
        net = Keyframes(SCRIPTED_GRASP)
    else:
        bits, saved = runs.load_genome(SHIPPED)
        net = grasp.controller_for(grasp.setup_from_dict(saved),
                                   bits if genome is None else genome)
    out = grasp.run_trial(world_for(physics), net, trial, 800, 700, 6)
    return out.gp("held")


def main():
    pool = multiprocessing.get_context("spawn").Pool(2)
    rows = []
    for name, change in CHANGES:
        row = dict(change=name)
        for controller, base in (("shipped", Physics(**ENGINE_THEN)),
                                 ("scripted", dataclasses.replace(SCRIPTED_PHYSICS, **ENGINE_THEN))):
            physics = dataclasses.replace(base, **change)
            row[f"{controller}_held"] = sum(pool.map(
                functools.partial(held, controller=controller, physics=physics), range(100)))
        rows.append(row)
        print(row, flush=True)
    write_csv(OUT / "robustness.csv", rows)

    bits, _ = runs.load_genome(SHIPPED)
    mutants = ga.mutate(np.repeat(bits[None], 100, axis=0), np.random.default_rng(6), 0.02)
    with open(OUT / "mutants.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("mutant", "bits_changed", "spheres_held_of_50"))
        for k, genome in enumerate(mutants):
            n = sum(pool.map(functools.partial(held, controller="mutant",
                                               physics=Physics(**ENGINE_THEN), genome=genome),
                             range(50, 100)))
            w.writerow((k, int((genome != bits).sum()), n))
            f.flush()
            print(k, int((genome != bits).sum()), n, flush=True)
    pool.terminate()


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
