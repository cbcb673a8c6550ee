"""How far from its sweep does a §4.3 controller hold the cube? (RESULTS.md, §4.3)

A §4.3 controller cannot sense where the cube is: its hand follows one path until a finger
touches something (Figure 11's thick line, the trial without a cube). For each genome that
studies/regions.py has measured (results/studies/regions.csv: the place of each of its 200
cubes and whether it was held), this script runs that trial without a cube, takes the
palm's x-z path until the plane goes (§3.2: what holds the cube then is what the trial
tests), and counts the cubes held by the distance from the cube's centre to the nearest
point of the path. Writes results/studies/sweep.csv, a row a genome and band of distance,
prints them, and draws each genome's path over its cubes, held and missed, in
results/studies/sweep.png (a few seconds a genome on one core). Then, for every finished
§4.3 replication in results/4.3/, the best genome of every EVERY-th generation: where its
path crosses z = 0 (the area's middle line across x) beside its test success, in
results/studies/sweep_history.csv (about a minute). Last, where the paths of RANDOM random
genomes (generation 0's kind) go, at §4.3's base twist and either side of it (A2; 198 deg is
the most that clears every test cube): results/studies/sweep_random.csv (about a minute):

    python studies/sweep.py
"""
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import figures  # noqa: E402
import ga  # noqa: E402
import grasp  # noqa: E402
import runs  # noqa: E402
from studies import no_arguments, read_counts, write_csv  # noqa: E402
from studies.regions import COLUMNS, CSV as REGIONS  # noqa: E402
from world import World  # noqa: E402

OUT = ROOT / "results" / "studies" / "sweep.csv"
PICTURE = OUT.with_suffix(".png")
HISTORY = ROOT / "results" / "studies" / "sweep_history.csv"
EVERY = 10                      # generations between the genomes the history reads
RANDOMS = ROOT / "results" / "studies" / "sweep_random.csv"
RANDOM = 60                     # random genomes, each bit 0 or 1 with probability 1/2 (§3.2)
TWISTS = (180.0, 195.0, 198.0)  # deg, A2's base twist: §4.3's 195 and either side
EDGES = (0.1, 0.2, 0.3)         # m, bands of distance to the path: 0-0.1, ..., 0.3 and beyond
                                # (the cube's half side is 0.1 m, §4.3)


def sweep(setup, genome) -> np.ndarray:
    """The palm's (x, z) at each step of the trial without a cube, until the plane goes."""
    net = grasp.controller_for(setup, genome)
    out = grasp.run_trial(World(setup.physics), net, None, setup.steps, setup.remove_at,
                          setup.experiment.sensors, record_path=True)
    return np.array(out.path)[:setup.remove_at][:, [0, 2]]


def nearest(path: np.ndarray, x: float, z: float) -> np.ndarray:
    """The point of `path`, an array of (x, z) rows, nearest (x, z)."""
    return path[int(np.argmin(np.hypot(path[:, 0] - x, path[:, 1] - z)))]


def distance(path: np.ndarray, x: float, z: float) -> float:
    """From (x, z) to the nearest point of `path`, m."""
    return float(np.hypot(*(nearest(path, x, z) - (x, z))))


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


def label(name: str) -> str:
    """'seed 2, gen 53' for results/4.3/seed-2/genomes/gen-0053.npz; a variant's folder first."""
    folder, _, rest = name.removeprefix("results/").partition("4.3/seed-")
    seed, _, gen = rest.removesuffix(".npz").partition("/genomes/gen-")
    variant = folder.removeprefix("variants/").rstrip("/") + ", " if folder else ""
    return f"{variant}seed {seed}, gen {int(gen)}"


def draw(panels, png: Path) -> Path:
    """One panel a genome: its path (black) over its cubes' centres, held (filled) or missed
    (open), in §4.3's area (dashed), as Figure 11 draws x and z."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels), figsize=(2.6 * len(panels), 4.2), squeeze=False)
    for ax, (name, path, cubes) in zip(axes[0], panels):
        xz = np.array([(x, z) for x, z, _ in cubes])
        held = np.array([h for _, _, h in cubes], dtype=bool)
        ax.plot(xz[~held, 0], xz[~held, 1], "o", mfc="none", mec="0.6", ms=3.5)
        ax.plot(xz[held, 0], xz[held, 1], "o", color="tab:green", ms=3.5)
        ax.plot(path[:, 0], path[:, 1], "k", lw=2)
        figures.outline_area(ax)
        ax.set(xlabel="x (m)", aspect="equal", xlim=(0.5, 1.35), ylim=(-0.7, 0.7),
               title=f"{label(name)}\n{held.sum()} of {len(held)} held")
        ax.title.set_fontsize(8)
    axes[0][0].set_ylabel("z (m)")
    fig.suptitle("The hand's path without a cube (black), the cubes held (green) and missed",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def crossing(path: np.ndarray, z: float = 0.0) -> float:
    """The path's x (m) at its point nearest `z`."""
    return float(path[int(np.abs(path[:, 1] - z).argmin()), 0])


def history() -> list:
    """A row for every EVERY-th generation (and the last) of each finished §4.3 replication
    in results/4.3/: its best's test success and where its path crosses z = 0."""
    rows = []
    for folder in sorted((ROOT / "results" / "4.3").glob("seed-*"),
                         key=lambda f: int(f.name.removeprefix("seed-"))):
        stats = runs.read_stats(folder / "stats.csv")
        if len(stats) < figures.planned_generations(folder, len(stats)):
            continue                            # still running: its history comes when done
        for g in sorted({*range(0, len(stats), EVERY), len(stats) - 1}):
            genome, saved = runs.load_genome(folder / "genomes" / f"gen-{g:04d}.npz")
            rows.append(dict(seed=folder.name.removeprefix("seed-"), generation=g,
                             test_success=float(stats[g][4]),
                             x_at_z_0=round(crossing(sweep(grasp.setup_from_dict(saved),
                                                          genome)), 3)))
    return rows


def in_area(path: np.ndarray) -> bool:
    """Whether the path passes over §4.3's area (figures.AREA_X, AREA_Z) at any step."""
    (x_lo, x_hi), (z_lo, z_hi) = figures.AREA_X, figures.AREA_Z
    x, z = path[:, 0], path[:, 1]
    return bool(((x >= x_lo) & (x <= x_hi) & (z >= z_lo) & (z <= z_hi)).any())


def random_paths() -> list:
    """A row for each of RANDOM random genomes at each of TWISTS: where its path crosses z = 0
    and whether it ever passes over the area."""
    name = "results/4.3/seed-1/genomes/gen-0000.npz"      # for §4.3's setup and genome size
    genome, saved = runs.load_genome(ROOT / name)
    setup = grasp.setup_from_dict(saved)
    genomes = ga.random_population(np.random.default_rng(7), RANDOM, genome.size)
    rows = []
    for twist in TWISTS:
        turned = dataclasses.replace(setup, physics=dataclasses.replace(setup.physics,
                                                                        base_twist=twist))
        for k, g in enumerate(genomes):
            path = sweep(turned, g)
            rows.append(dict(base_twist=twist, genome=k, x_at_z_0=round(crossing(path), 3),
                             over_the_area=int(in_area(path))))
    return rows


def distances_part():
    """Held cubes by distance to the path, for each genome of regions.csv, and the picture."""
    measured = read_counts(REGIONS, COLUMNS, ["test_seed", "trial", "held"],
                           "python studies/regions.py FILE")
    rows, panels = [], []
    def by_seed(name):              # the reported runs by seed, then the variants
        seed = name.split("/seed-")[1].split("/")[0]
        return name.startswith("results/variants/"), int(seed) if seed.isdigit() else 0, name
    for name in sorted(dict.fromkeys(r["genome"] for r in measured), key=by_seed):
        genome, saved = runs.load_genome(ROOT / name)
        path = sweep(grasp.setup_from_dict(saved), genome)
        cubes = [(float(r["x"]), float(r["z"]), int(r["held"])) for r in measured
                 if r["genome"] == name]
        got = counts([distance(path, x, z) for x, z, _ in cubes], [h for _, _, h in cubes])
        for band, (held, n) in zip(band_names(), got):
            rows.append(dict(genome=name, distance_to_sweep=band, held=held, cubes=n))
        print(name + ": " + ", ".join(f"{band} {held}/{n}"
                                      for band, (held, n) in zip(band_names(), got)))
        panels.append((name, path, cubes))
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}, {draw(panels, PICTURE).relative_to(ROOT)}")


def history_part():
    past = history()
    write_csv(HISTORY, past)
    for name, (lo, hi) in {"outside the area (x < 0.75 m)": (-np.inf, 0.75),
                           "in its near band (0.75-0.875 m)": (0.75, 0.875),
                           "in its x middle (>= 0.875 m)": (0.875, np.inf)}.items():
        inside = [r["test_success"] for r in past if lo <= r["x_at_z_0"] < hi]
        mean = f"mean test success {np.mean(inside):.1f}%" if inside else "none"
        print(f"bests whose path crosses z = 0 {name}: {len(inside)}, {mean}")
    print(f"wrote {HISTORY.relative_to(ROOT)}")


def random_part():
    randoms = random_paths()
    write_csv(RANDOMS, randoms)
    for twist in TWISTS:
        mine = [r for r in randoms if r["base_twist"] == twist]
        xs = np.percentile([r["x_at_z_0"] for r in mine], [25, 50, 75])
        print(f"{RANDOM} random genomes at base twist {twist:g}: their paths cross z = 0 at x "
              f"{xs[0]:.2f}, {xs[1]:.2f}, {xs[2]:.2f} m (quartiles); "
              f"{sum(r['over_the_area'] for r in mine)} pass over the area")
    print(f"wrote {RANDOMS.relative_to(ROOT)}")


def main():
    no_arguments(__doc__)
    try:
        distances_part()
        history_part()
        random_part()
    except runs.UsageError as e:        # a damaged or missing genome file: named, not traced
        raise SystemExit(str(e)) from None


if __name__ == "__main__":
    main()
