"""Why does the defaults' best §4.1 controller (results/variants/base-twist-195/4.1/seed-1/best.npz, seed 1
generation 46) hold spheres and no cubes?
Runs it on objects outside §4.1's ranges and writes probe_shapes.csv in results/studies/:
larger cubes, smaller spheres, and the first 20 test trials (cubes) made 4 and 16 times
denser; and, to compare, test spheres 50-69 as they are. median_segment_steps: the
finger segments on the object summed over the 800 steps (Outcome.touches), the median
over the trials. Run from the repository root: python studies/probe_shapes.py"""
import dataclasses
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import grasp  # noqa: E402
import runs  # noqa: E402
from world import world_for  # noqa: E402
from studies import write_csv  # noqa: E402

genome, saved = runs.load_genome(Path(__file__).resolve().parents[1] / "results/variants/base-twist-195/4.1/seed-1/best.npz")
setup = grasp.setup_from_dict(saved)
world, net = world_for(setup.physics), grasp.controller_for(setup, genome)


def outcomes(trials):
    outs = []
    for trial in trials:
        net.reset()
        outs.append(grasp.run_trial(world, net, trial, setup.steps, setup.remove_at,
                                        setup.experiment.sensors))
    return outs


rng = np.random.default_rng(0)
cases = []
for shape, size in (("cube", 0.20), ("cube", 0.24), ("cube", 0.28), ("sphere", 0.075),
                    ("sphere", 0.09)):             # §4.1: cubes 0.15-0.20 side, spheres 0.10-0.15 radius
    trials = [grasp.Trial(shape, (size,), rng.uniform(100, 500), rng.uniform(0, 90))   # §4.1's
              for _ in range(12)]                                                        # densities, yaws
    cases.append((f"{shape} {size}", "1", trials))
tests = grasp.test_trials("4.1", setup.test_trials)     # 50 cubes, then 50 spheres
for factor in (1, 4, 16):
    cases.append(("test cubes 0-19", str(factor),
                  [dataclasses.replace(t, density=t.density * factor) for t in tests[:20]]))
cases.append(("test spheres 50-69", "1", list(tests[50:70])))
rows = []
for name, factor, trials in cases:
    outs = outcomes(trials)
    row = dict(objects=name, density_factor=factor, trials=len(outs),
               held=sum(o.gp("held") for o in outs), end_test=sum(o.gp("end") for o in outs),
               median_segment_steps=int(np.median([o.touches for o in outs])),
               end_height_min=round(min(o.height for o in outs), 2),
               end_height_max=round(max(o.height for o in outs), 2))
    print(row, flush=True)
    rows.append(row)
write_csv(Path(__file__).resolve().parents[1] / "results/studies/probe_shapes.csv", rows)
