"""How far from its sweep does a §4.3 controller hold the cube? (RESULTS.md, §4.3)

A §4.3 controller cannot sense where the cube is: its hand follows one path until a finger
touches something (Figure 11's thick line, the trial without a cube). For each genome that
studies/regions.py has measured (results/studies/regions.csv: the place of each of its 200
cubes and whether it was held), this script runs that trial without a cube, takes the
palm's x-z path until the plane goes (§3.2: what holds the cube then is what the trial
tests), and counts the cubes held by the distance from the cube's centre to the nearest
point of the path. Writes results/studies/sweep.csv, a row a genome and band of distance,
and prints them (a few seconds a genome on one core):

    python studies/sweep.py
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import no_arguments, read_counts, write_csv  # noqa: E402
from studies.regions import COLUMNS, CSV as REGIONS  # noqa: E402
from world import World  # noqa: E402

OUT = ROOT / "results" / "studies" / "sweep.csv"
EDGES = (0.1, 0.2, 0.3)         # m, bands of distance to the path: 0-0.1, ..., 0.3 and beyond
                                # (the cube's half side is 0.1 m, §4.3)


def sweep(setup, genome) -> np.ndarray:
    """The palm's (x, z) at each step of the trial without a cube, until the plane goes."""
    net = grasp.controller_for(setup, genome)
    out = grasp.run_trial(World(setup.physics), net, None, setup.steps, setup.remove_at,
                          setup.experiment.sensors, record_path=True)
    return np.array(out.path)[:setup.remove_at][:, [0, 2]]


def distance(path: np.ndarray, x: float, z: float) -> float:
    """From (x, z) to the nearest point of `path`, an array of (x, z) rows, m."""
    return float(np.min(np.hypot(path[:, 0] - x, path[:, 1] - z)))


def band_names() -> list:
    lows = (0.0, *EDGES)
    return [f"{lo:.1f}-{hi:.1f} m" for lo, hi in zip(lows, EDGES)] + [f">= {EDGES[-1]:.1f} m"]


def counts(distances, held) -> list:
    """[held, cubes] in each band of distance (each band holds its lower edge)."""
    bands = [[0, 0] for _ in band_names()]
    for d, h in zip(distances, held):
        band = bands[int(np.searchsorted(EDGES, d, side="right"))]
        band[0] += int(h)
        band[1] += 1
    return bands


def main():
    no_arguments(__doc__)
    measured = read_counts(REGIONS, COLUMNS, ["test_seed", "trial", "held"],
                           "python studies/regions.py FILE")
    rows = []
    for name in dict.fromkeys(r["genome"] for r in measured):
        genome, saved = runs.load_genome(ROOT / name)
        path = sweep(grasp.setup_from_dict(saved), genome)
        mine = [r for r in measured if r["genome"] == name]
        got = counts([distance(path, float(r["x"]), float(r["z"])) for r in mine],
                     [int(r["held"]) for r in mine])
        for band, (held, cubes) in zip(band_names(), got):
            rows.append(dict(genome=name, distance_to_sweep=band, held=held, cubes=cubes))
        print(name + ": " + ", ".join(f"{band} {held}/{cubes}"
                                      for band, (held, cubes) in zip(band_names(), got)))
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
