"""One replication on disk: config.json, stats.csv, genomes/, checkpoint.npz, the lock.

Nothing here knows the paper: a setup is any dataclass (grasp.Setup) with `population` and
`genome_bits`; this module writes it, reads it back and refuses a record that does not
match it, damaged or edited, before anything is used or written over.

    runs/<exp>/seed-<S>/config.json         every setting and the code version
    runs/<exp>/seed-<S>/stats.csv           one row per generation (STATS_HEADER)
    runs/<exp>/seed-<S>/genomes/gen-NNNN.npz  each generation's best genome
    runs/<exp>/seed-<S>/checkpoint.npz      the next generation's population
"""
from __future__ import annotations

import contextlib
import csv
import dataclasses
import functools
import hashlib
import io
import json
import os
import shutil
import zipfile
from pathlib import Path

import numpy as np

STATS_HEADER = ("generation", "best_fitness", "mean_fitness", "best_grasps", "test_success",
                "seconds")
NOT_COMPARED = ("code_version",)        # a resume may run newer code (it is warned about)


class UsageError(Exception):
    """Bad input from the user: the message says what is wrong and what would be right."""


SOURCES = ("world.py", "grasp.py", "ga.py", "network.py", "robot.urdf")   # what decides a run's numbers


@functools.cache
def code_version() -> str:
    """A hash of the sources, taken once when this module is imported: a record names the
    code that ran, even if the files are edited while a run goes on."""
    digest = hashlib.sha256()
    for name in SOURCES:
        digest.update((Path(__file__).resolve().parent / name).read_bytes())
    return digest.hexdigest()[:12]


code_version()


def setup_dict(setup) -> dict:
    """A Setup (grasp.py) as the dict a run records: every setting and the code version."""
    d = dataclasses.asdict(setup)
    d["code_version"] = code_version()
    return d


def write_atomic(path: Path, write):
    """Write through a temporary file and rename, so a stop never leaves half a file."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def open_npz(path: Path):
    """np.load of a .npz archive, refusing anything else with ValueError: given a file that
    is not a zip, NumPy would try it as a pickle and suggest loading it unsafely."""
    if not zipfile.is_zipfile(path):
        raise ValueError("not a .npz archive: it does not start as a zip file")
    return np.load(path, allow_pickle=False)


def save_genome(path: Path, genome, setup, generation: int, fit: float, test: float):
    write_atomic(path, lambda f: np.savez(f, genome=np.asarray(genome, dtype=np.uint8),
                                          exp=setup.exp, generation=generation,
                                          fitness=fit, test_success=test,
                                          setup=json.dumps(setup_dict(setup))))


def load_genome(path) -> tuple:
    """(genome bits, setup dict) from a genome file, refused clearly if it is not one."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"{path}: no such genome file (expected a .npz written by a run, "
                         f"e.g. runs/4.1/seed-1/genomes/gen-0049.npz)")
    try:
        with open_npz(path) as f:
            genome = np.array(f["genome"], dtype=np.uint8)
            setup = json.loads(str(f["setup"]))
    except Exception as e:
        raise UsageError(f"{path}: not a readable genome file ({e}); expected a .npz with "
                         f"'genome' and 'setup', as runs write under genomes/") from None
    return genome, setup


def seed_folders(exp_dir: Path) -> list:
    """The replication folders (seed-<S>) of one experiment's folder, seed 2 before seed 10."""
    def by_seed(folder):
        number = folder.name.removeprefix("seed-")
        return (int(number), "") if number.isdigit() else (float("inf"), folder.name)
    return sorted((p for p in exp_dir.glob("seed-*") if p.is_dir()), key=by_seed)


def code_history(folder: Path) -> list:
    """[(code version, first generation, last generation), ...] of a replication, read from
    its genome files, each of which records the code that evaluated its generation: the
    record of a run resumed under newer code, where config.json names only the code that
    started it. A span runs from the first to the last genome file of its version (a
    variant may keep only some); generations without a readable one are left out."""
    history = []
    for path in sorted(folder.glob("genomes/gen-*.npz")):
        try:
            generation, version = int(path.stem[4:]), load_genome(path)[1].get("code_version")
        except (ValueError, UsageError):
            continue
        if history and history[-1][0] == version:
            history[-1] = (version, history[-1][1], generation)
        else:
            history.append((version, generation, generation))
    return history


# Settings added after runs were already on disk, with the value every run made before them
# used. A record without one is read with this value, never with today's default (the
# default of nc changed after runs without it had been recorded).
BEFORE_RECORDED = {"nc": "steps", "direct": False, "physics.solver_iterations": 50,
                   "gp": "end", "physics.wrist_collision": True,
                   "physics.near_pairs_only": False, "draw": "shared",
                   "silence": "none"}


def complete(d: dict) -> dict:
    """A setup dict as a run saved it, with the settings it predates filled in."""
    d = {**d, "physics": dict(d["physics"])}
    for key, value in BEFORE_RECORDED.items():
        if key.startswith("physics."):
            d["physics"].setdefault(key[len("physics."):], value)
        else:
            d.setdefault(key, value)
    return d


# The recorded settings that a command-line flag of the same name sets to a value
# (--gravity 0.5, --nc steps), so that a refused resume can say what to pass.
VALUED_FLAGS = ("generations", "population", "parents", "mutation", "trials", "test_trials", "nc",
                "gp", "draw", "silence",
                "physics.gravity", "physics.motor_gain", "physics.friction",
                "physics.base_twist", "physics.solver_iterations")


# The recorded settings that a switch sets, with the value the switch gives them.
SWITCHES = {("elitism", True): "--elitism", ("direct", True): "--direct-links",
            ("physics.wrist_collision", False): "--no-wrist-collision",
            ("physics.near_pairs_only", True): "--near-self-pairs"}


def as_flag(key: str, value) -> str:
    """The flag that sets recorded setting `key` to `value`: ("physics.base_twist", 195.0)
    -> "--base-twist 195"."""
    text = format(value, "g") if isinstance(value, float) else str(value)
    return f"--{key.split('.')[-1].replace('_', '-')} {text}"


def flat(d: dict) -> dict:
    """A setup dict with its physics spelled out: {"physics.gravity": 0.25, ...}."""
    return {**{k: v for k, v in d.items() if k != "physics"},
            **{f"physics.{k}": v for k, v in d["physics"].items()}}


def differences(recorded: dict, setup, what: str) -> list:
    """The settings in which `setup` differs from a `recorded` setup dict, as sentences. A
    larger number of generations is not a difference: it continues the run."""
    mine, saved = flat(setup_dict(setup)), flat(complete(recorded))
    out = []
    for k in mine:
        if k in NOT_COMPARED or saved.get(k) == mine[k]:
            continue
        if k == "generations" and isinstance(saved.get(k), int) and mine[k] > saved[k]:
            continue
        line = f"{k}: {what} {saved.get(k)!r}, command {mine[k]!r}"
        if k == "generations":
            line += " (a run can be continued to more generations, not cut short)"
        out.append((k, saved.get(k), line))
    return out


def refuse_differences(folder: Path, found: list, what: str):
    if not found:
        return
    lines = "; ".join(line for _, _, line in found)
    flags = [as_flag(k, value) for k, value, _ in found if k in VALUED_FLAGS and value is not None]
    flags += [SWITCHES[(k, value)] for k, value, _ in found if (k, value) in SWITCHES]
    if flags:               # e.g. a default changed since the run began (A2's twist did)
        lines += f"; pass {' '.join(flags)} to resume it"
    raise UsageError(f"{folder} holds a run with other settings ({lines}; {what}). Run the same "
                     f"command as before to resume it, choose another --out or --seed, or pass "
                     f"--fresh to delete it and start over.")


def read_config(folder: Path):
    """The setup dict of a run's config.json, or None where there is none; refused if damaged."""
    path = folder / "config.json"
    if not path.exists():
        return None
    try:
        d = json.loads(path.read_text())
        if not isinstance(d, dict) or not isinstance(d.get("physics"), dict):
            raise ValueError("no settings in it")
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise UsageError(f"{path} is damaged ({e}). Nothing was changed. It is the record of the "
                         f"run's settings: restore it (git checkout, or from a copy), or pass "
                         f"--fresh to start the run over.") from None
    return d


def read_checkpoint(folder: Path, setup, note: bool = True):
    """(generation, population) to resume from, or None for a fresh run. The checkpoint,
    config.json and stats.csv are checked against the command and against each other; a
    record of other settings, or a damaged one, is refused before anything is touched.
    `note`: say so when newer code resumes the run (the replication says it, not the plan;
    a finished run resumes nothing, so it is not noted)."""
    path = folder / "checkpoint.npz"
    config = read_config(folder)
    if config is not None:
        refuse_differences(folder, differences(config, setup, "config.json"),
                           "config.json is the record of the run")
    if not path.exists():
        rows = read_stats(folder / "stats.csv")
        if rows or list(folder.glob("genomes/gen-*.npz")):
            raise UsageError(f"{folder} has {'stats' if rows else 'genomes'} but no "
                             f"checkpoint.npz to resume from. Nothing was changed. Restore the "
                             f"checkpoint, or pass --fresh to start the run over.")
        return None
    try:
        with open_npz(path) as f:
            generation = int(f["generation"])
            population = np.array(f["population"], dtype=np.uint8)
            saved = json.loads(str(f["setup"]))
    except Exception as e:
        raise UsageError(f"{path} is damaged or truncated ({e}). Nothing was changed. Move it "
                         f"away to resume from nothing, or pass --fresh to start over.") from None
    # Compare setting by setting; a setting added since the checkpoint was written counts
    # as the value runs had before it (BEFORE_RECORDED).
    refuse_differences(folder, differences(saved, setup, "checkpoint"), "the checkpoint's")
    if population.shape != (setup.population, setup.genome_bits):
        raise UsageError(f"{path}: population of shape {population.shape}, expected "
                         f"{(setup.population, setup.genome_bits)}; pass --fresh to start over")
    rows = read_stats(folder / "stats.csv")
    if len(rows) < generation:
        raise UsageError(f"{folder / 'stats.csv'} has rows for {len(rows)} generations, but the "
                         f"checkpoint is at generation {generation}: the record is incomplete. "
                         f"Nothing was changed. Restore stats.csv, or pass --fresh to start over.")
    mine = setup_dict(setup)
    if note and generation < setup.generations and saved.get("code_version") != mine["code_version"]:
        print(f"note: {folder} was started by code version {saved.get('code_version')}, this is "
              f"{mine['code_version']}; the resumed numbers may differ from an uninterrupted run")
    return generation, population


NUMBER_FIELDS = ("best_fitness", "mean_fitness", "best_grasps", "test_success", "seconds")


def row_problem(row: list, generation: int) -> str:
    """What is wrong with one row of stats.csv that should be `generation`'s ('' if nothing)."""
    if not row or all(not field.strip() for field in row):
        return "a blank line"
    if len(row) != len(STATS_HEADER):
        return f"{len(row)} fields, expected {len(STATS_HEADER)} ({', '.join(STATS_HEADER)})"
    if row[0] != str(generation):
        return f"generation {row[0]!r} where generation {generation} belongs"
    for name, field in zip(NUMBER_FIELDS, row[1:]):
        try:
            value = float(field)
        except ValueError:
            return f"{name} {field!r} is not a number"
        if value != value:
            return f"{name} is NaN"
    return ""


def against_genome(row: list, genomes: Path) -> str:
    """What in a well-formed row disagrees with its generation's genome file, which records
    the same best fitness and test success ('' if nothing, or if there is no such file or it
    cannot be read: load_genome refuses a damaged genome file where one is used)."""
    path = genomes / f"gen-{int(row[0]):04d}.npz"
    if not path.exists():
        return ""
    try:
        with open_npz(path) as f:
            fit, test = float(f["fitness"]), float(f["test_success"])
    except Exception:
        return ""
    if (f"{fit:.0f}", f"{test:.1f}") != (row[1], row[4]):
        return (f"best_fitness {row[1]} and test_success {row[4]}, where {path} records "
                f"{fit:.0f} and {test:.1f}")
    return ""


def read_stats(path: Path) -> list:
    """The rows of a run's stats.csv, every one checked, and checked against the genome file
    of its generation where there is one; a damaged or edited file is refused with the line
    that is wrong, before anything reads or writes it."""
    if not path.exists():
        return []
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise UsageError(f"{path}: unreadable ({e})") from None
    if not rows or tuple(rows[0]) != STATS_HEADER:
        raise UsageError(f"{path}, line 1: not the header of a stats file of this program (expected "
                         f"{','.join(STATS_HEADER)})")
    for number, row in enumerate(rows[1:], start=2):
        problem = row_problem(row, number - 2) or against_genome(row, path.parent / "genomes")
        if problem:
            raise UsageError(f"{path}, line {number}: {problem}. Nothing was changed. The file is "
                             f"damaged or was edited: restore it (git checkout, or from a copy) "
                             f"or move the run folder away; --fresh starts the run over.")
    return rows[1:]


def say(*args):
    print(*args, flush=True)        # progress lines reach a log file as they happen


@contextlib.contextmanager
def folder_lock(folder: Path):
    """Refuse a second process on the same run folder (two writers would mix their
    generations); a lock left by a process that no longer exists is taken over."""
    lock = folder / "running.lock"
    try:
        other = int(lock.read_text())
        os.kill(other, 0)                       # raises if no such process
    except (FileNotFoundError, ValueError, ProcessLookupError):
        pass
    except PermissionError:                     # exists, owned by someone else
        raise UsageError(f"{folder} is being run by process {other}; wait for it or stop it") from None
    else:
        if other != os.getpid():
            raise UsageError(f"{folder} is being run by process {other}; wait for it or stop it "
                             f"(then run the same command again to resume)")
    lock.write_text(str(os.getpid()))
    try:
        yield
    finally:
        lock.unlink(missing_ok=True)


def csv_text(rows) -> bytes:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue().encode()


def duration(seconds: float) -> str:
    m = int(seconds // 60)
    return f"{m // 60}h{m % 60:02d}m" if m >= 60 else f"{m}m{int(seconds % 60):02d}s"


def prepare_folder(folder: Path, fresh: bool = False, flag: str = "--out"):
    """Make `folder` (emptied first if `fresh`) and check that it takes a file; a folder that
    cannot be is refused with `flag`, the option that chose it, named."""
    try:
        if fresh and folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as e:
        files = [p for p in (folder, *folder.parents) if p.exists() and not p.is_dir()]
        blocker = files[0] if files else None
        why = f"{blocker} is a file, not a folder" if blocker else e.strerror
        raise UsageError(f"cannot write to {folder} ({why}); choose a writable {flag}") from None
