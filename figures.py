"""Looking at results: replay a genome, Figures 4/7/10 (plot) and 11 (trajectory), and
shipping the best controller; the rendered pictures (Figures 3, 5 and 8) are pictures.py.

Everything here reads what runs wrote (runs.py) and replays trials through grasp.run_trial;
nothing here changes a run's numbers.
"""
from __future__ import annotations

import bisect
import dataclasses
import json
import math
import os
import shutil
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pybullet

import grasp
import runs
from runs import UsageError, load_genome
from pictures import check_trial_index, picture, snapshots
from world import Trial, World, half_turn


def replay(path, exp: str | None, n_trials: int | None, gui: bool, log=runs.say,
           test_seed: int | None = None, only: int | None = None, physics: dict | None = None,
           shift=None, silence: str | None = None, plot_to: Path | None = None) -> float:
    """Run a saved genome on its experiment's test trials and log each outcome; returns the
    success rate in %. `test_seed`: trials drawn from that seed instead; `only`: that one
    trial; `physics`: Physics fields that replace the genome's own; `shift`: (dx, dz) m added
    to every object's position; `silence`: inputs held at 0; `plot_to`: with `only`, a PNG of
    that trial step by step (trial_plot)."""
    genome, saved = load_genome(path)
    setup = grasp.setup_from_dict(saved)
    changed = {**(physics or {}), **({"silence": silence} if silence else {})}
    if changed:
        recorded = {k: getattr(setup.physics, k, None) if k != "silence" else setup.silence
                    for k in changed}
        setup = dataclasses.replace(setup, physics=dataclasses.replace(setup.physics,
                                                                       **(physics or {})),
                                    silence=silence or setup.silence)
        log("replaying with " + ", ".join(f"{k} {v} (the genome's: {recorded[k]})"
                                          for k, v in changed.items()))
    if exp is not None and exp != setup.exp:
        raise UsageError(f"{path} is a genome of experiment {setup.exp}, not {exp}; "
                         f"drop --exp or pass --exp {setup.exp}")
    if genome.size != setup.genome_bits:
        raise UsageError(f"{path}: genome of {genome.size} bits, experiment {setup.exp} needs "
                         f"{setup.genome_bits}")
    n = n_trials or setup.test_trials
    world = World(setup.physics, gui=gui)
    if gui:
        world.client.configureDebugVisualizer(pybullet.COV_ENABLE_Y_AXIS_UP, 1)
        world.client.resetDebugVisualizerCamera(2.6, 200.0, -25.0, (0.6, 0.4, 0.0))
    net = grasp.controller_for(setup, genome)
    grasps = held = 0
    turned = []                         # (yaw at the start, at the end) of each grasped bar
    bars = []                           # (yaw at the start, grasped) of every bar
    places = []                         # §4.3: x, z and held of every cube
    seed = grasp.TEST_SEED if test_seed is None else test_seed
    trials = list(enumerate(grasp.test_trials(setup.exp, max(n, setup.test_trials), seed)[:n]))
    if only is not None:
        check_trial_index(only, n)
        trials, n = trials[only:only + 1], 1
    if shift:
        trials = [(k, dataclasses.replace(t, x=t.x + shift[0], z=t.z + shift[1])) for k, t in trials]
        log(f"every object moved by dx {shift[0]:+g} m, dz {shift[1]:+g} m")
    for k, trial in trials:
        net.reset()
        steps = []
        record = (lambda step, w, inputs, outputs: steps.append(
            (list(inputs), list(outputs), w.joint_angles(), w.object_height()))) if plot_to else None
        out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at,
                              setup.experiment.sensors, on_step=record)
        if plot_to:
            log(f"wrote {trial_plot(steps, setup, trial, k, out, plot_to)}")
        grasps += out.gp(setup.gp)
        held += out.gp("held")
        end_yaw = f" -> {out.yaw:5.1f}" if trial.shape == "bar" else ""
        log(f"trial {k:3d}  {trial.shape:6s} size {', '.join(f'{s:.3f}' for s in trial.size)}  "
            f"density {trial.density:5.0f}  yaw {trial.yaw_deg:5.1f}{end_yaw}  at ({trial.x:.2f}, "
            f"{trial.z:.2f})  -> {'GRASPED' if out.gp(setup.gp) else 'missed '}  height "
            f"{out.height:.3f}  NC {out.nc(setup.nc)}  {'held' if out.held else 'not held'} "
            f"after the plane went")
        if setup.exp == "4.3":
            places.append(dict(x=trial.x, z=trial.z, held=out.gp(setup.gp)))
        if trial.shape == "bar":
            bars.append((trial.yaw_deg, out.gp(setup.gp)))
            if out.gp(setup.gp):
                turned.append((trial.yaw_deg, out.yaw))
    rate = 100.0 * grasps / n
    which = (f"the {n} test trials" if seed == grasp.TEST_SEED else
             f"{n} trials drawn from --test-seed {seed}, not the test set it was chosen on")
    if only is not None:
        which = f"test trial {only}" + ("" if seed == grasp.TEST_SEED else f" of --test-seed {seed}")
    if setup.gp == "held":
        log(f"success {grasps}/{n} = {rate:.1f}% of {which} (--gp held: grasped at the end and "
            f"held at every step after the plane went)")
    else:
        log(f"success {grasps}/{n} = {rate:.1f}% of {which} (--gp {setup.gp}); of these held at "
            f"every step after the plane went (--gp held): {held}/{n}")
    if turned:                          # §4.2: are bars turned to a preferred orientation?
        (mean0, r0), (mean1, r1) = (axial_mean(list(yaws)) for yaws in zip(*turned))
        log(f"the {len(turned)} grasped bars' yaw (deg): at the start mean {mean0:.0f}, "
            f"concentration {r0:.2f}; at the end mean {mean1:.0f}, concentration {r1:.2f} "
            f"(0: any orientation, 1: all alike)")
    if bars:                            # which starting orientations does it miss?
        log("grasped by the bar's yaw at the start (deg): " + ", ".join(
            f"{30 * k}-{30 * k + 30} {got}/{total}"
            for k, (got, total) in enumerate(yaw_bands(bars))))
    if places:                          # §4.3: where in the area does it hold the cube?
        axes = (band_counts(places, "x", X_BANDS), band_counts(places, "z", Z_BANDS))
        log("grasped by the cube's place: " + "; ".join(
            ", ".join(f"{name} {got}/{total}" for name, (got, total) in axis.items())
            for axis in axes) + ("; a cube --shift moved out of the area counts in the edge "
                                 "band it went past" if shift else ""))
    return rate


# The contact sensors' names, in the order the controller reads them: §3.1's six, or §4.3's
# eleven (world.World.contact_sensors_11: "in" faces the other finger)
CONTACT_NAMES = {6: ("cyl 1", "cyl 2", "palm", "finger 1", "phalanx", "finger 2"),
                 11: ("cyl 1", "cyl 2", "palm", *(f"{segment} {side}" for segment in
                                                  ("finger 1", "phalanx", "finger 2")
                                                  for side in ("in", "out")),
                      "tip phalanx", "tip finger 2")}

AREA_X, AREA_Z = (0.75, 1.25), (-0.5, 0.5)  # m: §4.3's area, where grasp.draw_trials puts the cube
# The area in bands, a quarter of its width at each edge: where a §4.3 controller holds the
# cube (--replay; studies/regions.py; ASSIGNMENTS.md, exercise 8)
X_BANDS = {"x near (0.75-0.875 m)": (0.75, 0.875), "x middle (0.875-1.125 m)": (0.875, 1.125),
           "x far (1.125-1.25 m)": (1.125, 1.25)}
Z_BANDS = {"z side (-0.5 to -0.25 m)": (-0.5, -0.25), "z middle (-0.25-0.25 m)": (-0.25, 0.25),
           "z side (0.25-0.5 m)": (0.25, 0.5)}


def band_of(value: float, bands: dict) -> str:
    """The name of the band of `bands` that holds `value`: each band holds its lower edge; the
    first also what lies below it and the last what lies above (a cube moved out of the
    area by --shift counts in the edge band it went past)."""
    inner = [lo for lo, _ in bands.values()][1:]
    return list(bands)[bisect.bisect_right(inner, value)]


def band_counts(rows, key: str, bands: dict) -> dict:
    """{band: (held, trials)} of `rows` (dicts with x, z, held), by `key` ("x" or "z"), each
    row in the band band_of gives it."""
    counts = {name: [0, 0] for name in bands}
    for row in rows:
        band = counts[band_of(row[key], bands)]
        band[0] += int(row["held"])
        band[1] += 1
    return {name: tuple(c) for name, c in counts.items()}


def outline_area(ax):
    """§4.3's area, dashed, on an x-z plot (Figure 11, studies/sweep.py)."""
    import matplotlib.pyplot as plt
    ax.add_patch(plt.Rectangle((AREA_X[0], AREA_Z[0]), AREA_X[1] - AREA_X[0],
                               AREA_Z[1] - AREA_Z[0], fill=False, ls="--", color="0.5"))


def yaw_bands(bars) -> list:
    """[grasped, bars] in each 30 deg band of yaw, 0-30 to 150-180, of (yaw, grasped) pairs."""
    bands = [[0, 0] for _ in range(6)]
    for yaw, grasped in bars:
        band = bands[int(half_turn(yaw) // 30)]
        band[0] += int(grasped)
        band[1] += 1
    return bands


def axial_mean(yaws_deg) -> tuple:
    """(mean, concentration) of orientations that repeat every 180 deg, such as a bar's yaw:
    the mean of the doubled angles as unit vectors, halved back; the concentration is that
    mean vector's length, 0 for orientations spread evenly, 1 for all the same."""
    doubled = np.radians(2.0 * np.asarray(yaws_deg, dtype=float))
    c, s = np.cos(doubled).mean(), np.sin(doubled).mean()
    return half_turn(float(np.degrees(np.arctan2(s, c)) / 2.0)), float(np.hypot(c, s))


class Replication(NamedTuple):
    name: str                   # its folder, seed-<S>
    generations: list
    success: list               # % of the test trials, each generation's best (Figures 4, 7, 10)
    seconds: float              # the time all its generations took
    planned: int                # the generations it was started for (config.json)
    grasps: list                # each generation's best's grasps in its training trials


def planned_generations(folder: Path, done: int) -> int:
    """The generations a replication was started for, from its config.json (`done`, the ones
    it has, where there is none), so that an unfinished run is shown as unfinished."""
    path = folder / "config.json"
    if not path.exists():
        return done
    try:
        return int(json.loads(path.read_text())["generations"])
    except (ValueError, KeyError, TypeError) as e:
        raise UsageError(f"{path}: not a replication's config.json ({e!r}); it should be the "
                         f"JSON a run writes, with \"generations\": N") from None


def replications(out_dir: Path, exp: str, only: str | None = None) -> list:
    """Every replication of `exp` under `out_dir` that has finished a generation (`only`: the
    one seed-* folder of that name, so that a damaged neighbour does not stop it)."""
    curves = []
    for folder in [f for f in runs.seed_folders(out_dir / exp) if only in (None, f.name)]:
        rows = runs.read_stats(folder / "stats.csv")
        if rows:
            curves.append(Replication(folder.name, [int(r[0]) for r in rows],
                                      [float(r[4]) for r in rows], sum(float(r[5]) for r in rows),
                                      planned_generations(folder, len(rows)),
                                      [int(r[3]) for r in rows]))
    if not curves:
        raise UsageError(f"no stats.csv under {out_dir / exp}/seed-*/: run "
                         f"`python grasp.py --exp {exp} --out {out_dir}` first")
    return curves


def means(curves) -> list:
    """The mean success curves to report, as (replications, curve) pairs: the mean of all the
    replications over the generations they all have, then, where two or more ran further,
    the mean of those that got furthest. The first is the paper's thick line cut short; the
    second goes further but over fewer runs, and those may be the ones that were kept going.
    One replication that ran further gets no mean of its own: it is its own line already."""
    shortest = min(len(c.success) for c in curves)
    found = [(len(curves), np.mean([c.success[:shortest] for c in curves], axis=0))]
    longest = max(len(c.success) for c in curves)
    done = [c.success for c in curves if len(c.success) == longest]
    if longest > shortest and len(done) > 1:
        found.append((len(done), np.mean(done, axis=0)))
    return found


def how_many(n: int, every: bool) -> str:
    """How a mean names its replications, in the summary and the figure alike: 'all 3
    replications' (or 'both replications') when it takes every one, 'the 2 replications'
    (or 'the 1') otherwise."""
    if every and n == 2:
        return "both replications"
    return f"{'all' if every and n > 1 else 'the'} {n} replication{'s' * (n != 1)}"


REACHED = (10, 50)   # % of the test trials: a replication that grasps, and one that grasps well
                     # (the science issue's goal: 9 of 10 §4.1 replications at 50% or more)


def held_in(grasps) -> str:
    """' (in n of N generations, up to k trials)': how often a replication's best grasped in
    training, from stats.csv's best_grasps; nothing if it never did."""
    n = sum(k > 0 for k in grasps)
    return (f" (in {n} of {len(grasps)} generations, up to {max(grasps)} "
            f"trial{'s' * (max(grasps) != 1)})" if n else "")


def kept(curves) -> str:
    """How often a generation's grasp in training is kept by the next generation's best, and
    how many trials the bests that lost it had grasped (stats.csv's best_grasps): the
    tapping trap's signature (RESULTS.md, Summary)."""
    pairs = [(a, b) for c in curves for a, b in zip(c.grasps, c.grasps[1:]) if a > 0]
    if not pairs:
        return "no generation's best grasped in training before the last"
    lost = [a for a, b in pairs if b == 0]
    k = len(pairs) - len(lost)
    text = (f"after a generation whose best grasped in training, the next one's did too "
            f"{k} time{'s' * (k != 1)} in {len(pairs)}")
    if not lost:
        return text + "; none was lost"
    span = f"{min(lost)}" if min(lost) == max(lost) else f"{min(lost)}-{max(lost)}"
    who = ("the 1 loss followed a best" if len(lost) == 1
           else f"the {len(lost)} losses followed bests")
    return text + f"; {who} that grasped {span} trial{'s' * (max(lost) != 1)}"


def summary(out_dir: Path, exp: str) -> str:
    """The figures the paper reports (§4: the best replication's best, and the best of the
    mean over replications), for the README's table, one line per replication."""
    curves = replications(out_dir, exp)
    lines = []
    def first(gens, flags, what, never):
        return next((f"{what} at generation {g}" for g, flag in zip(gens, flags) if flag), never)
    for name, gens, success, seconds, planned, grasps in curves:
        last = success[-10:]
        of, not_yet, yet = ((f" of {planned}", "not", " yet") if planned > len(gens)
                            else ("", "never", ""))
        lines.append(f"{name}: {len(gens)}{of} generations in {seconds / 60:.0f} min, best "
                     f"{max(success):.0f}% (generation {gens[int(np.argmax(success))]}), last "
                     f"{len(last)} {min(last):.0f}-{max(last):.0f}% (mean {np.mean(last):.1f}%), "
                     f"mean over all {np.mean(success):.1f}%; "
                     + first(gens, [k > 0 for k in grasps], "first grasp in training",
                             f"no grasp in training{yet}") + held_in(grasps) + ", "
                     + first(gens, [x >= REACHED[0] for x in success],
                             f"first >= {REACHED[0]}% of the test trials",
                             f"{not_yet} {REACHED[0]}% of the test trials{yet}"))
    reached = [sum(max(c.success) >= level for c in curves) for level in REACHED]
    lines.append("replications whose best reached " + ", ".join(
        f"{level:g}%: {k} of {len(curves)}" for level, k in zip(REACHED, reached)))
    lines.append(kept(curves))
    for k, (n, mean) in enumerate(means(curves)):
        lines.append(f"mean of {how_many(n, every=k == 0)} over "
                     f"{'their' if n != 1 else 'its'} first {len(mean)} generations: up to "
                     f"{mean.max():.1f}% (generation {int(np.argmax(mean))}), "
                     f"{mean[-1]:.1f}% at the last")
    return "\n".join(lines)


def unfinished(curves) -> str:
    """Which replications have not yet run their planned generations, and how far each got
    ('unfinished: seed-1 17 of 100 generations'), or '' when all have: for the figure's
    title, so that one finished replication does not make the figure look finished."""
    short = [f"{c.name} {len(c.success)} of {c.planned}" for c in curves
             if len(c.success) < c.planned]
    return f"unfinished: {', '.join(short)} generations" if short else ""


def plot(out_dir: Path, exp: str) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator
    curves = replications(out_dir, exp)
    e = grasp.EXPERIMENTS[exp]
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, c in enumerate(curves):      # each replication, faintly, so the spread shows
        ax.plot(c.generations, c.success, lw=0.6, color="0.75",
                label="each replication" if k == 0 else None)
    best = max(curves, key=lambda c: max(c.success))
    ax.plot(best.generations, best.success, lw=0.8, color="k",
            label=f"best replication ({best.name})")
    found = means(curves)
    n, mean = found[0]
    ax.plot(range(len(mean)), mean, lw=2.5, color="k",
            label=f"mean of {how_many(n, every=True)}")
    if len(found) > 1:
        n, mean = found[1]
        ax.plot(range(len(mean)), mean, lw=2.5, color="0.45", ls="--",
                label=f"mean of {how_many(n, every=False)} with {len(mean)} generations")
    # The paper's own figures (§4's text), as the peaks they are: ours reach them or not.
    ax.axhline(e.paper_best, lw=1, ls=":", color="tab:red",
               label=f"paper: best replication up to {e.paper_best:g}%")
    if e.paper_mean is not None:
        ax.axhline(e.paper_mean, lw=1.5, ls="--", color="tab:red",
                   label=f"paper: mean of 10 up to {e.paper_mean:g}%")
    length = max(len(c.success) for c in curves)
    planned = max(c.planned for c in curves)
    title = f"Figure {e.figure} (§{exp}): each generation's best on the test trials"
    note = unfinished(curves)
    if note:                            # the axis runs to the end, so a partial run looks it
        title += f"\n({note})"
    # The y axis starts a little below 0 so that a replication stuck at 0% shows as a line
    # of its own rather than hiding in the x axis.
    ax.set(xlabel="generations", ylabel="% success", ylim=(-3, 104),
           xlim=(0, max(planned, length) - 1), title=title)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8)
    path = out_dir / exp / f"figure-{e.figure}.png"
    fig.savefig(path, dpi=120, bbox_inches="tight")    # the legend sits below the axes
    plt.close(fig)
    return path


SHIP_MARGIN = 10.0      # points of test success a shipped controller may lose (tests/test_shipped.py)


def ship(out_dir: Path, exp: str) -> Path:
    """Copy the genome with the best test success of all replications (ties: the later
    generation) to <out>/best-<exp>.npz, the controller the project ships."""
    best = None
    for path in sorted((out_dir / exp).glob("seed-*/genomes/gen-*.npz")):
        try:
            with runs.open_npz(path) as f:
                key = (float(f["test_success"]), int(f["generation"]))
        except Exception as e:
            raise UsageError(f"{path}: not a readable genome file ({e}). Nothing was shipped; "
                             f"restore it (git checkout) or move it away") from None
        if best is None or key > best[0]:
            best = (key, path)
    if best is None:
        raise UsageError(f"no genomes under {out_dir / exp}/seed-*/genomes/: run "
                         f"`python grasp.py --exp {exp} --out {out_dir}` first")
    if best[0][0] <= SHIP_MARGIN:        # its test (recorded - 10 points) could not fail
        raise UsageError(f"the best genome ({best[1]}) grasps only {best[0][0]:.0f}% of the test "
                         f"trials; a shipped controller must beat {SHIP_MARGIN:.0f}% so that "
                         f"tests/test_shipped.py can catch a change that breaks grasping")
    target = out_dir / f"best-{exp}.npz"
    shutil.copyfile(best[1], target)
    print(f"{best[1]}: {best[0][0]:.0f}% of the test trials -> {target}")
    return target


def footprint(trial: Trial) -> np.ndarray:
    """The x, z corners (closed) of a cube's or bar's outline seen from above at the start."""
    half = np.array(trial.size if trial.shape == "bar" else trial.size * 3) / 2   # cube: side x3
    turn = np.reshape(pybullet.getMatrixFromQuaternion(
        pybullet.getQuaternionFromEuler((0.0, math.radians(trial.yaw_deg), 0.0))), (3, 3))
    corners = [(sx * half[0], 0.0, sz * half[2])
               for sx, sz in ((1, 1), (1, -1), (-1, -1), (-1, 1), (1, 1))]
    return np.array([turn @ c for c in corners])[:, [0, 2]] + (trial.x, trial.z)


def trajectory(path, out_png: Path, n_trials: int = 10) -> Path:
    """Figure 11: the hand's x-z path, thin lines with the cube at random positions (its
    outline at the start in the same colour, a dot where a finger first touches it),
    thick line without any object."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    genome, saved = load_genome(path)
    setup = grasp.setup_from_dict(saved)
    world = World(setup.physics)
    net = grasp.controller_for(setup, genome)
    fig, ax = plt.subplots(figsize=(5.5, 6))
    trials = grasp.draw_trials("4.3", np.random.default_rng([grasp.TEST_SEED, 11]), n_trials)
    for k, trial in enumerate(trials + [None]):
        net.reset()
        out = grasp.run_trial(world, net, trial, setup.steps, setup.remove_at,
                        setup.experiment.sensors, record_path=True)
        xyz = np.array(out.path)
        colour = "k" if trial is None else plt.cm.tab10(k % 10)
        ax.plot(xyz[:, 0], xyz[:, 2], color=colour, lw=2.5 if trial is None else 0.8)
        if trial is not None:
            ax.plot(*footprint(trial).T, color=colour, lw=0.8, alpha=0.6)
            if out.first_touch >= 0:
                ax.plot(*xyz[out.first_touch, [0, 2]], "o", color=colour, ms=4)
    outline_area(ax)
    ax.set(xlabel="x (m)", ylabel="z (m)", aspect="equal",    # dashed: §4.3's area
           title="Figure 11: hand (palm) path; thick: no object\n"
                 "outline: the cube at the start; dot: a finger first touches it")
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    plt.close(fig)
    return out_png


def trial_plot(steps, setup, trial, index: int, out, png: Path) -> Path:
    """What a controller did in one trial, step by step: its touch sensors, each joint's
    angle beside the angle its motor neuron asked for, and the object's height."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from world import GRASP_HEIGHT, JOINTS, JOINT_RANGES_DEG
    inputs = np.array([s[0] for s in steps])
    desired = np.array([s[1] for s in steps])
    angles = np.degrees(np.array([s[2] for s in steps]))
    height = np.array([s[3] for s in steps])
    t = np.arange(len(steps))
    touch = inputs[:, 9:]
    names = CONTACT_NAMES[touch.shape[1]]
    fig, axes = plt.subplots(3, 1, figsize=(9, 10), sharex=True,
                             gridspec_kw=dict(height_ratios=[1.2, 3, 1]))
    for j in range(touch.shape[1]):              # one row of marks per sensor while it fires
        on = t[touch[:, j] > 0.5]
        axes[0].plot(on, np.full(on.size, j), "|", ms=6, color=f"C{j % 10}")
    axes[0].set(yticks=range(len(names)), yticklabels=names, title=(
        f"§{setup.exp} test trial {index}: {trial.shape} {', '.join(f'{s:.3f}' for s in trial.size)} m, "
        f"{trial.density:.0f} kg/m^3, yaw {trial.yaw_deg:.0f} -> "
        f"{'GRASPED' if out.gp(setup.gp) else 'missed'} (touch sensors)"))
    for j, (name, (lo, hi)) in enumerate(zip(JOINTS, JOINT_RANGES_DEG)):
        colour = f"C{j}"
        axes[1].plot(t, angles[:, j], color=colour, lw=1.2, label=name)
        axes[1].plot(t, lo + desired[:, j] * (hi - lo), color=colour, lw=0.7, ls="--")
    axes[1].set(ylabel="deg (solid: angle, dashed: desired)")
    axes[1].legend(ncol=5, fontsize=7, loc="upper center")
    axes[2].plot(t, height, color="k")
    axes[2].axhline(GRASP_HEIGHT, color="0.5", ls=":", lw=0.8)
    axes[2].axvline(setup.remove_at, color="0.5", ls="--", lw=0.8)
    axes[2].set(xlabel="step (5 ms)", ylabel="object y (m)",
                title="object height (dotted: 0.25 m, §3.2's test; dashed: the plane goes)")
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return png


def runs_in(folder: Path, exp: str | None) -> tuple:
    """(the folder holding seed-*, experiment) for a folder given to --plot: an --out folder
    (holding <exp>/seed-*), an experiment's folder (holding seed-*), or one seed-* folder."""
    folder = Path(folder)
    if not folder.is_dir():
        what = "a file, not a folder" if folder.exists() else "no such folder"
        raise UsageError(f"{folder}: {what} (give a run's folder, e.g. runs/4.1)")
    if folder.name.startswith("seed-") and (folder / "stats.csv").exists():
        return folder.parent, folder.name, recorded_exp(folder)
    if any(folder.glob("seed-*/stats.csv")):
        return folder, None, recorded_exp(next(folder.glob("seed-*/stats.csv")).parent)
    found = [e for e in grasp.EXPERIMENTS if any((folder / e).glob("seed-*/stats.csv"))]
    if exp in found or len(found) == 1:
        return folder / (exp if exp in found else found[0]), None, exp if exp in found else found[0]
    raise UsageError(f"{folder}: no seed-*/stats.csv in it, nor under "
                     f"{'/'.join(grasp.EXPERIMENTS)}/ (or several: add --exp)")


def recorded_exp(folder: Path) -> str:
    """The experiment a replication's config.json names; refused if it is missing or damaged."""
    d = runs.read_config(folder)
    if d is None or d.get("exp") not in grasp.EXPERIMENTS:
        what = "missing" if d is None else "names no experiment"
        raise UsageError(f"{folder / 'config.json'}: {what} (a run writes it with its stats.csv, "
                         f"\"exp\" one of {', '.join(grasp.EXPERIMENTS)}); restore it from a copy "
                         f"or git checkout")
    return d["exp"]


def overlay(folders, exp: str | None, out_png: Path) -> Path:
    """The curves of several runs in one figure: per folder, its replications faintly and
    their mean thick, labelled by the folder, so that a variant meets its baseline. Where
    some replications ran further, the mean of those that got furthest goes on dashed (as
    in Figure 4), so that one replication just begun does not cut a folder's curve short."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    exps = set()
    for k, folder in enumerate(folders):
        where, seed, e = runs_in(folder, exp)
        exps.add(e)
        curves = replications(where.parent, where.name, only=seed)
        colour = f"C{k % 10}"
        for c in curves:
            ax.plot(c.generations, c.success, lw=0.5, color=colour, alpha=0.35)
        found = means(curves)
        n, mean = found[0]
        ax.plot(range(len(mean)), mean, lw=2.5, color=colour,
                label=f"{folder} (mean of {n}, up to {mean.max():.1f}%)")
        if len(found) > 1:
            n, mean = found[1]
            ax.plot(range(len(mean)), mean, lw=2.5, color=colour, ls="--",
                    label=f"  the {n} with {len(mean)} generations, up to {mean.max():.1f}%")
    if len(exps) > 1:
        raise UsageError(f"--plot: these folders hold different experiments ({', '.join(sorted(exps))})")
    ax.set(xlabel="generations", ylabel="% success", ylim=(-3, 101),
           title=f"§{exps.pop()}: each generation's best on the test trials (thin: replications)")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png, dpi=120)
    plt.close(fig)
    return out_png


def display_check(gui: bool):
    """--gui opens PyBullet's window: refuse it clearly where there is no display."""
    if gui and sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or
                                                         os.environ.get("WAYLAND_DISPLAY")):
        raise UsageError("--gui needs a display, and none was found ($DISPLAY is not set). "
                         "Without one, --snapshots FILE draws eight frames of a trial into a PNG "
                         "(Figures 5 and 8), or run under a virtual display: xvfb-run python "
                         "grasp.py --replay FILE --gui")


def main(args, physics: dict):
    """The command line's modes for looking at results (cli.py parses the flags; `physics`:
    the world flags given, which a replay runs under instead of the genome's own)."""
    if args.replay:
        display_check(args.gui)
        if args.plot_trial and args.trial_index is None:
            raise UsageError("--plot-trial draws one trial: add --trial-index K")
        png = args.out / f"{args.replay.stem}.trial-{args.trial_index}.png" if args.plot_trial else None
        if png:
            runs.prepare_folder(args.out)
        replay(args.replay, args.exp, args.test_trials, args.gui, test_seed=args.test_seed,
               only=args.trial_index, physics=physics, shift=args.shift,
               silence=None if args.silence == "none" else args.silence, plot_to=png)
    elif args.snapshots or args.trajectory:
        genome = args.snapshots or args.trajectory
        runs.prepare_folder(args.out)
        if args.snapshots:
            k = args.trial_index or 0
            print(f"wrote {snapshots(genome, args.out / f'{genome.stem}.trial-{k}.snapshots.png', k)}")
        else:
            print(f"wrote {trajectory(genome, args.out / f'{genome.stem}.trajectory.png')}")
    elif args.picture:
        runs.prepare_folder(args.picture.parent, flag="--picture")
        print(f"wrote {picture(args.picture)}")
    elif args.plot:                     # folders given: overlay them
        runs.prepare_folder(args.out)
        print(f"wrote {overlay(args.plot, args.exp, args.out / 'overlay.png')}")
    elif args.exp is None:
        raise UsageError(f"--{'plot' if args.plot is not None else 'ship'} needs an experiment: "
                         f"add --exp 4.1, 4.2 or 4.3 (or, for --plot, folders to overlay)")
    elif args.plot is not None:
        print(f"wrote {plot(args.out, args.exp)}")
        print(summary(args.out, args.exp))
    elif args.ship:
        ship(args.out, args.exp)
