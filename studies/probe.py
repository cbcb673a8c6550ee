"""What makes a first held grasp so rare in §4.1? (issue 6, README "What makes a first held
grasp so rare?")

Under the defaults one §4.1 replication in three found a held grasp (seed 1, at generation
3); seeds 2 and 3 never did. This probe asks which of the world's open settings (A2 base
twist, A3 motor gain, the friction §3.1 gives) makes that first grasp easier to find. For
each setting it runs the first GENERATIONS generations of §4.1's GA (population 100, §3.2's
selection and mutation, the default fitness: held GP x 10000 + touch onsets) from the same
initial genomes and random streams (seeds 1-3), on TRIALS trials an individual instead of
20 to save time, and counts the grasps made by *every* individual, not only the best: a
held grasp (the default GP, A7) and the paper's end test alone. It also runs the best
controller of the defaults (results/variants/base-twist-195/4.1/seed-1/best.npz) on the 100 test trials under
each setting. Writes probe.csv (one row per setting, seed and generation) and shipped.csv
in results/studies/. Run from the repository root: python studies/probe.py
(an hour here, sharing the 2 cores with other runs).
"""
import csv
import functools
import multiprocessing
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "results" / "studies"       # where the figures it measured are kept
sys.path.insert(0, str(HERE.parent))
import ga  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
from world import Physics, world_for  # noqa: E402
from studies import no_arguments, write_csv  # noqa: E402

ENGINE_THEN = dict(solver_iterations=50, near_pairs_only=False)   # the engine settings these
                                                                 # figures were measured with

GENERATIONS, TRIALS, SEEDS = 6, 8, (1, 2, 3)
CHANGES = {                                    # one factor changed at a time
    "defaults": {},
    "motor gain 5": dict(motor_gain=5.0),      # A3: gentler
    "friction 1.0": dict(friction=1.0),        # §3.1 gives 0.7
    "motor gain 20": dict(motor_gain=20.0),    # A3: sharper
    "base twist 210": dict(base_twist=210.0),  # A2: hand starts 20 cm from §4.1's objects, not 41
}
SETTINGS = {name: Physics(**ENGINE_THEN, **change) for name, change in CHANGES.items()}  # each in
                                                                 # the engine of its time


def setup_for(physics, seed):
    e = grasp.EXPERIMENTS["4.1"]
    return grasp.Setup(exp="4.1", seed=seed, generations=GENERATIONS, population=100,
                       parents=20, trials=TRIALS, test_trials=100, steps=e.steps,
                       remove_at=e.remove_at, physics=physics)


def evaluate(genome, generation, setup):
    """(fitness, held grasps, grasps by the end test alone) of one genome, as grasp.evaluate."""
    world, net = world_for(setup.physics), grasp.controller_for(setup, genome)
    held = end = onsets = 0
    for trial in grasp.training_trials(setup, generation):
        net.reset()
        out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at, 6)
        held, end, onsets = held + out.gp("held"), end + out.gp("end"), onsets + out.onsets
    return grasp.fitness(held, onsets), held, end


def test_shipped(index, physics):
    genome, saved = runs.load_genome(HERE.parent / "results/variants/base-twist-195/4.1/seed-1/best.npz")
    setup = grasp.setup_from_dict(saved)
    net = grasp.controller_for(setup, genome)
    out = grasp.run_trial(world_for(physics), net, grasp.test_trials("4.1", 100)[index],
                          setup.steps, setup.remove_at, 6)
    return out.gp("held"), out.gp("end")


def main():
    pool = multiprocessing.get_context("spawn").Pool(2)
    shipped = []
    for name, physics in SETTINGS.items():
        res = pool.map(functools.partial(test_shipped, physics=physics), range(100))
        shipped.append(dict(setting=name, held=sum(r[0] for r in res),
                            end_test=sum(r[1] for r in res)))
        print(shipped[-1], flush=True)
    write_csv(OUT / "shipped.csv", shipped)

    with open(OUT / "probe.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("setting", "seed", "generation", "best_fitness", "mean_fitness",
                    "individuals_holding", "held_grasps", "end_test_grasps"))
        for seed in SEEDS:                      # seed by seed, so a stopped probe still
            for name, physics in SETTINGS.items():          # compares every setting
                setup = setup_for(physics, seed)

                def log(generation, population, results, next_population):
                    fit = [r[0] for r in results]
                    row = (name, seed, generation, max(fit), round(sum(fit) / len(fit), 1),
                           sum(r[1] > 0 for r in results), sum(r[1] for r in results),
                           sum(r[2] for r in results))
                    w.writerow(row)
                    f.flush()
                    print(*row, flush=True)

                ga.evolve(functools.partial(evaluate, setup=setup), setup.genome_bits,
                          GENERATIONS, seed, map=functools.partial(pool.map, chunksize=1),
                          on_generation=log)
    pool.terminate()


if __name__ == "__main__":
    no_arguments(__doc__)
    main()
