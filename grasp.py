"""Bianco & Nolfi (2004): evolving a tactile grasping controller for a 6+3 DOF arm.

Read top to bottom: one trial (§3.2's four steps: sense, think, act, step) -> fitness
(§3.2) -> the experiments of §4.1-§4.3 and their trials -> one replication's settings
(Setup) and an individual's evaluation -> the replication loop -> running an experiment
(its plan, the pool of workers). `world.py` is the simulated world (§3.1), `network.py` the
controller, `ga.py` the genetic algorithm, `runs.py` a run's files, `figures.py` the
paper's figures (`pictures.py` those rendered from the simulation), `cli.py` the command
line. Section numbers (§) are the paper's; A1..A7 are the readings listed in the README
where the paper is silent or garbled.

    python grasp.py --exp 4.1 --quick       # see evolution work in minutes
    python grasp.py --exp 4.2               # the paper's §4.2 at its scale
"""
from __future__ import annotations

import contextlib
import functools
import json
import multiprocessing
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import ga
import network
import runs
from runs import UsageError
from world import CONTACT_LINKS_6, GRASP_HEIGHT, PALM, Physics, Trial, World, world_for

# ----------------------------------------------------------------------------------------
# One trial (§3.2): sense, think, act, step; plane removed after `remove_at` steps
# ----------------------------------------------------------------------------------------
@dataclass
class Outcome:
    grasped: int                # GP of this trial as §3.2 judges it at the end: 1 or 0
    touches: int                # finger segments on the object, summed over steps (--nc steps)
    height: float               # object centre's y at the end, m
    onsets: int = 0             # times a finger segment began to touch the object (A5 default)
    path: list = field(default_factory=list)   # palm positions per step, if asked for
    segments: int = 0           # finger segments that touched it at all, 0-3 (--nc segments)
    held: bool = False          # the robot touched the object at every step after the plane went
    yaw: float = float("nan")   # object's yaw at the end, deg in [0, 180) (World.object_yaw)
    first_touch: int = -1       # the step a finger segment first touched the object (-1: never)
    collisions: int = 0         # onsets after at least APART_STEPS apart (--nc collisions)

    def gp(self, judging: str) -> int:
        """GP of this trial (§3.2) as `judging` (one of GP_READINGS) reads it (A7): "end" is
        the paper's test at the last step; "held" also needs the robot to have touched the
        object at every step since the plane was removed."""
        return {"end": self.grasped, "held": int(self.grasped and self.held)}[judging]

    def nc(self, counting: str) -> int:
        """NC of this trial (§3.2) as `counting` (one of NC_READINGS) reads it (A5)."""
        return {"onsets": self.onsets, "steps": self.touches, "segments": self.segments,
                "collisions": self.collisions}[counting]


# A5: the ways of reading the paper's NC, "the number of collisions between the objects and
# the fingers during the whole lifetime" (§3.2), that `--nc` offers.
NC_READINGS = ("onsets", "steps", "segments", "collisions")
APART_STEPS = 20    # --nc collisions: a touch is a new collision only after 0.1 s apart (ours;
                    # the re-touches of vibrating fingers come sooner: RESULTS.md, A5)

# A7: how the paper's "checked whether the object fell down" (§3.2) is judged, for --gp.
GP_READINGS = ("end", "held")

# Inputs a controller can be run without, for --silence (an ablation; not in the paper).
SILENCE = ("none", "contact", "proprio")


def run_trial(world: World, controller, trial: Trial | None, steps: int, remove_at: int,
              sensors: int = 6, record_path: bool = False, on_step=None) -> Outcome:
    """Run one trial of `controller` (sensor list -> 9 outputs in [0, 1]) on `trial`
    (None: no object at all). `sensors` is 6 (§3.1) or 11 (§4.3) contact sensors.
    `on_step(step, world, inputs, outputs)`, if given, is called after every physics step:
    filming, plotting and probes watch the trial through it instead of copying this loop."""
    world.build(trial)
    nc, onsets, before, ever, path, eleven = 0, 0, set(), set(), [], sensors == 11
    first_touch, collisions, let_go = -1, 0, {}    # let_go: segment -> step it last let go
    held = world.object is not None
    for step in range(steps):
        if step == remove_at:
            world.remove_plane()                                     # §3.2
        angles = world.joint_angles()                                # (1) sense
        touching, on_object, points = world.touches(with_points=eleven)
        if step > remove_at:                                         # the state after step - 1
            held = held and world.object_touched
        if eleven:
            contact = world.contact_sensors_11(touching, points)
        else:
            contact = [1.0 if link in touching else 0.0 for link in CONTACT_LINKS_6]
        inputs = world.proprioception(angles) + contact
        outputs = controller(inputs)                                 # (2) think
        world.act(outputs, angles)                                   # (3) act
        world.step()                                                 # (4) step
        if on_step is not None:
            on_step(step, world, inputs, outputs)
        if record_path:
            path.append(world.client.getLinkState(world.robot, PALM)[4])
        nc += len(on_object)
        if on_object and first_touch < 0:
            first_touch = step
        if on_object != before:             # a touch began or ended (most steps: neither)
            began = on_object - before
            onsets += len(began)
            collisions += sum(seg not in let_go or step - let_go[seg] >= APART_STEPS
                              for seg in began)
            let_go.update((seg, step) for seg in before - on_object)
            ever |= began                   # a segment enters `ever` only when it begins to touch
            before = on_object
    _, on_object, _ = world.touches()                                # judged at the end
    held = held and world.object_touched and remove_at < steps
    height = world.object_height()
    grasped = int(height >= GRASP_HEIGHT and bool(on_object))
    return Outcome(grasped, nc, height, onsets, path, len(ever), held, world.object_yaw(),
                   first_touch, collisions)


def fitness(grasps: int, touches: int) -> int:
    """§3.2: fitness = GP * 10000 + NC, summed over an individual's trials."""
    return grasps * 10000 + touches


# ----------------------------------------------------------------------------------------
# The experiments (§4.1, §4.2, §4.3): one table, from which --help draws its text too
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Experiment:
    section: str
    title: str
    trials: int                 # trials per individual
    steps: int                  # steps per trial
    remove_at: int              # the plane is removed after this many steps
    generations: int
    sensors: int                # contact sensors: 6 (§3.1) or 11 (§4.3)
    hidden: int                 # internal neurons: 0 (§3.2) or 4 (§4.3)
    figure: int                 # the paper's figure of test success per generation
    paper_best: float           # %: the paper's best replication at its peak (§4, the text)
    paper_mean: float | None    # %: the peak of the paper's mean over its 10 replications
                                # (the text gives none for §4.3)
    replications: int = 10      # §3.2
    population: int = 100       # §3.2
    test_trials: int = 100      # each generation's best is tested on these (Figures 4, 7, 10)
    base_twist: float = Physics.base_twist  # A2, deg: where the hand starts (210 for §4.1
                                # and §4.2; RESULTS.md has why, and why §4.3 keeps 195)

    @property
    def paper_result(self) -> str:
        """'best run up to 100%, mean of 10 up to 83.6%': the paper's figures, in words."""
        mean = f", mean of 10 up to {self.paper_mean:g}%" if self.paper_mean is not None else ""
        return f"best run up to {self.paper_best:g}%{mean}"

    def physics(self) -> Physics:
        """The world this experiment runs in by default."""
        return Physics(base_twist=self.base_twist)


EXPERIMENTS = {
    "4.1": Experiment("4.1", "cubes (side 15-20 cm) and spheres (radius 10-15 cm)",
                      trials=20, steps=800, remove_at=700, generations=50, sensors=6,
                      hidden=0, figure=4, paper_best=100.0, paper_mean=83.6,
                      base_twist=210.0),
    "4.2": Experiment("4.2", "bars 15 x 15 x 50 cm at any orientation",
                      trials=30, steps=1000, remove_at=900, generations=100, sensors=6,
                      hidden=0, figure=7, paper_best=97.0, paper_mean=76.4,
                      base_twist=210.0),
    "4.3": Experiment("4.3", "20 cm cubes anywhere in x 0.75-1.25 m, z -0.5-0.5 m",
                      trials=20, steps=800, remove_at=700, generations=150, sensors=11,
                      hidden=4, figure=10, paper_best=89.0, paper_mean=None),
}


BAR_SIZE = (0.15, 0.15, 0.50)      # §4.2's bar: 15 x 15 x 50 cm (x, y, z before its yaw), m


def draw_trials(section: str, rng: np.random.Generator, n: int) -> list:
    """The trial conditions of §4.1, §4.2 or §4.3, drawn from `rng`."""
    trials = []
    for k in range(n):
        if section == "4.1":        # half cubes, half spheres (§4.1: 10 + 10 of 20)
            density, yaw = rng.uniform(100, 500), rng.uniform(0, 90)
            if k < n // 2:
                trials.append(Trial("cube", (rng.uniform(0.15, 0.20),), density, yaw))
            else:
                trials.append(Trial("sphere", (rng.uniform(0.10, 0.15),), density, yaw))
        elif section == "4.2":      # §4.2: centre (1.0, 0.075, 0), yaw 0-180, 100-200 kg/m^3
            trials.append(Trial("bar", BAR_SIZE, rng.uniform(100, 200),
                                rng.uniform(0, 180)))
        elif section == "4.3":      # §4.3: x 0.75-1.25, z -0.5-0.5, yaw 0-90, 100-500 kg/m^3
            trials.append(Trial("cube", (0.20,), rng.uniform(100, 500), rng.uniform(0, 90),
                                x=rng.uniform(0.75, 1.25), z=rng.uniform(-0.5, 0.5)))
        else:
            raise ValueError(f"unknown experiment {section!r}: use one of {', '.join(EXPERIMENTS)}")
    return trials


TEST_SEED = 2004    # the 100 test trials: the same for every generation and replication (A6)

# A6: how an individual's training trials are drawn, for --draw (§4.1: "randomly chosen in
# each trial" reads any of these ways). "shared": one draw a generation for all, the default,
# kept by the science issue's screening; "individual": each individual meets trials of its
# own, from a stream of (seed, generation, its index), which grasped in fewer seeds;
# "fixed": one draw for the whole replication, met by every individual of every generation,
# so that a child meets the trial its parent grasped (piloted, RESULTS.md).
DRAWS = ("shared", "individual", "fixed")


def training_trials(setup, generation: int, individual: int) -> tuple:
    """The trials `individual` (its index in the population) meets in `generation` (A6)."""
    if setup.draw == "shared":
        key = [setup.seed, generation, 2]
    elif setup.draw == "fixed":
        key = [setup.seed, 4]
    else:
        key = [setup.seed, generation, 3, individual]
    return _drawn(setup.exp, tuple(key), setup.trials)


@functools.lru_cache(maxsize=8)
def _drawn(exp: str, key: tuple, n: int) -> tuple:
    return tuple(draw_trials(exp, np.random.default_rng(list(key)), n))


def test_trials(exp: str, n: int, seed: int = TEST_SEED) -> tuple:
    """The test trials of Figures 4, 7, 10; `seed` other than TEST_SEED draws fresh ones."""
    return _drawn(exp, (seed,), n)


@dataclass(frozen=True)
class Setup:
    """Every setting of one replication (written to config.json; resumes must match)."""
    exp: str
    seed: int
    generations: int
    population: int
    parents: int
    trials: int
    test_trials: int
    steps: int
    remove_at: int
    physics: Physics = Physics()
    mutation: float = 0.02      # §3.2
    elitism: bool = False       # not in §3.2; an option
    direct: bool = False        # sensor -> motor links besides §4.3's internal neurons; an option
    silence: str = "none"       # inputs held at 0: "contact" or "proprio" (an ablation, SILENCE)
    nc: str = "onsets"          # A5: NC counts each new touch of a finger segment ("onsets"),
                                # finger segments on the object every step ("steps") or once a
                                # trial ("segments")
    draw: str = "shared"        # A6: one draw of trials a generation for all; "individual", "fixed"
    gp: str = "held"            # A7: GP needs the object held after the plane went ("held"),
                                # or only §3.2's test at the last step ("end")

    @property
    def experiment(self) -> Experiment:
        return EXPERIMENTS[self.exp]

    @property
    def architecture(self):
        e = self.experiment
        return network.Architecture(n_inputs=9 + e.sensors, n_hidden=e.hidden,
                                    direct=self.direct and e.hidden > 0)

    @property
    def genome_bits(self) -> int:
        return self.architecture.n_params * ga.BITS


def controller_for(setup: Setup, genome):
    arch = setup.architecture
    net = network.Network(arch, ga.decode(genome, arch.ranges()))
    return net if setup.silence == "none" else Silenced(net, setup.silence)


class Silenced:
    """A controller whose proprioceptive inputs (the first 9) or contact inputs read 0."""

    def __init__(self, net, which: str):
        self.net, self.which = net, which

    def reset(self):
        self.net.reset()

    def __call__(self, inputs):
        zeros = [0.0] * len(inputs)
        if self.which == "proprio":
            return self.net(zeros[:9] + list(inputs[9:]))
        return self.net(list(inputs[:9]) + zeros[9:])


def evaluate(genome, generation: int, setup: Setup, individual: int = 0):
    """Fitness of one genome on its training trials (§3.2): (fitness, grasps)."""
    world, net = world_for(setup.physics), controller_for(setup, genome)
    grasps = touches = 0
    for trial in training_trials(setup, generation, individual):
        net.reset()
        out = run_trial(world, net, trial, setup.steps, setup.remove_at, setup.experiment.sensors)
        grasps += out.gp(setup.gp)
        touches += out.nc(setup.nc)
    return fitness(grasps, touches), grasps


def test_one(index: int, genome, setup: Setup, seed: int = TEST_SEED) -> int:
    """GP of `genome` on test trial `index` (Figures 4, 7, 10; other trials with `seed`)."""
    trial = test_trials(setup.exp, setup.test_trials, seed)[index]
    net = controller_for(setup, genome)
    out = run_trial(world_for(setup.physics), net, trial, setup.steps, setup.remove_at,
                    setup.experiment.sensors)
    return out.gp(setup.gp)


def setup_from_dict(d: dict) -> Setup:
    d = {k: v for k, v in runs.complete(d).items() if k not in runs.NOT_COMPARED}
    d["physics"] = Physics(**d["physics"])
    return Setup(**d)


# ----------------------------------------------------------------------------------------
# One replication: evolve, test each generation's best, record (files: runs.py)
# ----------------------------------------------------------------------------------------
def run_replication(setup: Setup, folder: Path, map_fn, log=runs.say, later: int = 0):
    """Evolve one replication in `folder`, resuming from its checkpoint if there is one.
    `later`: the generations of the replications still to come, for the time left."""
    folder.mkdir(parents=True, exist_ok=True)
    with runs.folder_lock(folder):
        _run_replication(setup, folder, map_fn, log, later)


def _run_replication(setup: Setup, folder: Path, map_fn, log, later: int):
    (folder / "genomes").mkdir(exist_ok=True)
    start = runs.read_checkpoint(folder, setup)
    stats_path = folder / "stats.csv"
    done = 0 if start is None else start[0]
    rows = [r for r in runs.read_stats(stats_path) if int(r[0]) < done]   # drop rows past the checkpoint
    runs.write_atomic(stats_path, lambda f: f.write(runs.csv_text([runs.STATS_HEADER] + rows)))
    config = runs.read_config(folder)
    if start is None or config is None:   # a resumed run keeps the record of the code that began it
        config = runs.setup_dict(setup)
    config["generations"] = setup.generations       # a run continued to more generations
    runs.write_atomic(folder / "config.json", lambda f: f.write(json.dumps(config, indent=2).encode()))
    if done >= setup.generations:
        log(f"{setup.exp} seed {setup.seed}: already complete ({done} generations)")
        return
    if start is not None:
        log(f"{setup.exp} seed {setup.seed}: resuming at generation {done}")
    t_start, first = time.time(), done
    tick = [time.time()]

    def on_generation(generation, population, results, children):
        fits = np.array([r[0] for r in results], dtype=float)
        best = int(ga.select(fits, 1)[0])
        genome = population[best]
        tests = list(map_fn(functools.partial(test_one, genome=genome, setup=setup),
                            range(setup.test_trials)))
        success = 100.0 * sum(tests) / setup.test_trials
        seconds = time.time() - tick[0]
        tick[0] = time.time()
        runs.save_genome(folder / "genomes" / f"gen-{generation:04d}.npz", genome, setup, generation,
                    fits[best], success)
        row = [generation, f"{fits[best]:.0f}", f"{fits.mean():.1f}", results[best][1],
               f"{success:.1f}", f"{seconds:.1f}"]
        with open(stats_path, "ab") as f:
            f.write(runs.csv_text([row]))
        runs.write_atomic(folder / "checkpoint.npz",
                     lambda f: np.savez(f, generation=generation + 1, population=children,
                                        setup=json.dumps(runs.setup_dict(setup))))
        per_generation = (time.time() - t_start) / (generation + 1 - first)
        left = per_generation * (setup.generations - generation - 1 + later)   # all replications
        log(f"{setup.exp} seed {setup.seed} gen {generation} ({generation + 1}/{setup.generations} done)  "
            f"best {fits[best]:.0f}  mean {fits.mean():.0f}  grasps {results[best][1]}/{setup.trials}  "
            f"test {success:.0f}%  {seconds:.1f}s  left ~{runs.duration(left)}")

    ga.evolve(functools.partial(evaluate, setup=setup), setup.genome_bits, setup.generations,
              setup.seed, ga.GA(setup.population, setup.parents, setup.mutation, setup.elitism),
              map=map_fn, start=start, on_generation=on_generation)


# ----------------------------------------------------------------------------------------
# Running an experiment: the plan, the replications, the pool of workers (flags: cli.py)
# ----------------------------------------------------------------------------------------
# Steps a second one worker evaluates at the paper's scale, for the plan's rough estimate only:
# the §4.1 screening and rerun on this 2-core machine (stats.csv's seconds, 2026-12-17/18)
# took a median 230 s a generation on one worker (the other core busy too), 107 s on two.
STEPS_PER_SECOND = 7500


def plan(setups, out: Path, workers: int, starts, dask: bool) -> str:
    """What a run will do, where it writes, and about how long it takes, before it starts."""
    s, e = setups[0], EXPERIMENTS[setups[0].exp]
    seeds = f"seed {s.seed}" if len(setups) == 1 else f"seeds {s.seed}-{setups[-1].seed}"
    paper = (s.population, s.trials) == (e.population, e.trials)
    scale = ("NOT the paper's scale" if not paper else "the paper's scale" if
             s.generations == e.generations else f"the paper's scale, {s.generations} of its "
             f"{e.generations} generations")
    left = sum(max(0, x.generations - (0 if st is None else st[0])) for x, st in zip(setups, starts))
    steps = left * (s.population * s.trials + s.test_trials) * s.steps
    speed = STEPS_PER_SECOND * (workers if workers == 1 else 0.95 * workers)
    when = ("not estimated on a cluster" if dask else
            f"roughly {runs.duration(steps / speed)} on {workers} worker{'s' * (workers > 1)}")
    return (f"§{s.exp}, {e.title}: {len(setups)} replication{'s' * (len(setups) > 1)} ({seeds}) x "
            f"{s.generations} generations x population {s.population} x {s.trials} trials of "
            f"{s.steps} steps; each generation's best on {s.test_trials} test trials "
            f"({scale}). Writing to "
            f"{out / s.exp}/seed-*. {left} generations to run: {when} (Ctrl-C stops; the same "
            f"command resumes).")


def run_experiment(setups, out: Path, workers: int, fresh: bool, dask_address: str | None = None):
    folders = [out / s.exp / f"seed-{s.seed}" for s in setups]
    # Every record is checked before any work: a bad or other run's folder stops it here.
    starts = [None if fresh else runs.read_checkpoint(folder, setup, note=False)
              for setup, folder in zip(setups, folders)]
    runs.say(plan(setups, out, workers, starts, dask_address is not None))
    cores = os.cpu_count() or 1
    if workers > cores and not dask_address:
        runs.say(f"note: --workers {workers} on a machine with {cores} cores: the workers share "
                 f"them, so a run is no faster than with --workers {cores}")
    with evaluator(workers, dask_address) as map_fn:
        for k, (setup, folder) in enumerate(zip(setups, folders)):
            runs.prepare_folder(folder, fresh)
            later = sum(s.generations - (0 if st is None else st[0])
                        for s, st in zip(setups[k + 1:], starts[k + 1:]))
            run_replication(setup, folder, map_fn, later=later)


@contextlib.contextmanager
def evaluator(workers: int, dask_address: str | None = None):
    """The `map` that evaluations run through: plain map, a process pool, or a Dask
    cluster. All three give the same numbers (each trial rebuilds its world)."""
    if dask_address:
        try:
            from dask.distributed import Client
        except ImportError:
            raise UsageError("--dask needs Dask: pip install -r requirements-dask.txt") from None
        try:
            client = Client(dask_address, timeout=10)
        except OSError as e:
            raise UsageError(f"cannot reach a Dask scheduler at {dask_address} ({e})") from None
        try:
            yield lambda fn, items: client.gather(client.map(fn, list(items), pure=False))
        finally:
            client.close()
    elif workers == 1:
        yield map
    else:
        # Workers ignore Ctrl-C: the main process alone stops, and stops them cleanly.
        pool = multiprocessing.get_context("spawn").Pool(workers, signal.signal,
                                                         (signal.SIGINT, signal.SIG_IGN))
        try:
            # chunksize 1: genomes differ in cost (contacts), so hand them out one by one
            yield functools.partial(pool.map, chunksize=1)
        finally:
            pool.terminate()


if __name__ == "__main__":
    import cli      # the command line: it reads the flags and calls back into this module
    sys.exit(cli.main())
