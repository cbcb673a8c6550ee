"""A newcomer's first hour (the newcomer issue): what a run says before it starts, flags that
mean what they say, damaged or edited records refused with a message and left untouched,
a run that can be continued, and the README's code that runs as printed."""
import hashlib
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import grasp
import world

ROOT = Path(__file__).resolve().parents[1]
TINY = ["--population", "5", "--trials", "2", "--test-trials", "2", "--workers", "1"]


def cli(*args, env=None):
    return subprocess.run([sys.executable, str(ROOT / "grasp.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=600, env=env)


def snapshot(folder: Path) -> dict:
    """Every file under `folder` and a hash of its bytes: what 'nothing changed' compares."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def refused(proc, *words):
    """Exit code 2, a message with `words`, and no traceback."""
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    for word in words:
        assert word in proc.stderr, proc.stderr


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    """A finished two-generation §4.1 run to damage (each test works on a copy)."""
    out = tmp_path_factory.mktemp("done")
    proc = cli("--exp", "4.1", *TINY, "--generations", "2", "--out", out)
    assert proc.returncode == 0, proc.stderr
    return out


def refused_untouched(run: Path, args, *words):
    """`refused`, and every file under `run` as it was."""
    before = snapshot(run)
    refused(cli(*args), *words)
    assert snapshot(run) == before


def resume(run: Path, generations: int) -> list:
    """The command line that resumes the tiny run in `run` to `generations`."""
    return ["--exp", "4.1", *TINY, "--generations", generations, "--out", run]


def copy_of(done, tmp_path) -> Path:
    subprocess.run(["cp", "-r", str(done), str(tmp_path / "run")], check=True)
    return tmp_path / "run"


def test_the_plan_comes_first_and_pybullet_says_nothing(tmp_path):
    """The paper-scale command says what it will run, where, and how long, before any work;
    PyBullet's own banner lines (build time, argv[0]=) are not printed by any process."""
    proc = subprocess.Popen([sys.executable, str(ROOT / "grasp.py"), "--exp", "4.1",
                             "--out", str(tmp_path)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    t = time.monotonic()
    first = proc.stdout.readline()
    waited = time.monotonic() - t
    os.killpg(proc.pid, signal.SIGINT)
    rest, _ = proc.communicate(timeout=120)
    assert "10 replications (seeds 1-10) x 50 generations x population 100 x 20 trials" in first
    assert str(tmp_path / "4.1") in first and re.search(r"roughly \d+h\d\dm on 2 workers", first)
    assert not (tmp_path / "4.1" / "seed-1" / "stats.csv").exists() or waited < 60
    assert "pybullet build time" not in first + rest and "argv[0]" not in first + rest
    print(f"plan line after {waited:.1f} s")


@pytest.mark.parametrize("args,words", [
    (["--exp", "4.1", "--gui"], ["--gui does not apply to a run", "--replay"]),
    (["--replay", "results/best-4.1.npz", "--plot"], ["one thing at a time"]),
    (["--snapshots", "results/best-4.1.npz", "--workers", "1"], ["--workers does not apply"]),
    (["--plot", "--exp", "4.1", "--gravity", "0.5"], ["--gravity does not apply to --plot"]),
    (["--replay", "results/best-4.1.npz", "--fresh"], ["--fresh does not apply to --replay"]),
])
def test_a_flag_that_does_not_apply_is_refused_before_anything_runs(args, words, tmp_path):
    proc = cli(*args, "--out", tmp_path) if "--replay" not in args else cli(*args)
    refused(proc, *words)
    assert snapshot(tmp_path) == {}


def test_gui_without_a_display_says_what_to_do_instead():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    refused(cli("--replay", "results/best-4.1.npz", "--gui", env=env),
            "needs a display", "--snapshots", "xvfb-run")


def edit_field(line: int, field: int, value: str):
    """A stats.csv text with one field of one line changed, as a hand edit would change it."""
    def edit(text):
        lines = text.splitlines(keepends=True)
        cells = lines[line].rstrip("\n").split(",")
        cells[field] = value
        lines[line] = ",".join(cells) + "\n"
        return "".join(lines)
    return edit


@pytest.mark.parametrize("damage,words", [
    (lambda text: text + "garbage,line,here\n", ["line 4", "3 fields"]),
    (edit_field(2, 4, "99.9"), ["line 3", "test_success 99.9", "gen-0001.npz records"]),
    (edit_field(1, 1, "123456"), ["line 2", "best_fitness 123456", "gen-0000.npz records"]),
    (lambda text: text + "\n", ["line 4", "blank line"]),
    (lambda text: text.replace("\n1,", "\n1,abc,,,\n1,", 1), ["line 3", "5 fields"]),
    (lambda text: text.replace("\n1,", "\n1,abc,,,,\n1,", 1), ["line 3", "'abc' is not a number"]),
])
def test_a_damaged_stats_file_is_refused_and_left_as_it_is(done, tmp_path, damage, words):
    run = copy_of(done, tmp_path)
    stats = run / "4.1" / "seed-1" / "stats.csv"
    stats.write_text(damage(stats.read_text()))
    for args in (resume(run, 3), ["--exp", "4.1", "--plot", "--out", run]):
        refused_untouched(run, args, str(stats), *words)


def test_stats_shorter_than_the_checkpoint_is_refused(done, tmp_path):
    run = copy_of(done, tmp_path)
    stats = run / "4.1" / "seed-1" / "stats.csv"
    stats.write_text("".join(stats.read_text().splitlines(keepends=True)[:2]))
    refused_untouched(run, resume(run, 3), "rows for 1 generations",
                      "checkpoint is at generation 2")


def test_an_edited_config_is_refused_with_the_setting_named(done, tmp_path):
    run = copy_of(done, tmp_path)
    config = run / "4.1" / "seed-1" / "config.json"
    record = json.loads(config.read_text())
    record["population"] = 10
    config.write_text(json.dumps(record, indent=2))
    refused_untouched(run, resume(run, 2), "population: config.json 10, command 5",
                      "config.json is the record")
    config.write_text("{ not json")
    refused(cli(*resume(run, 2)), "config.json is damaged")


def test_more_generations_continue_a_run_to_the_numbers_of_a_longer_one(done, tmp_path):
    run = copy_of(done, tmp_path)
    proc = cli(*resume(run, 3))
    assert proc.returncode == 0, proc.stderr
    whole = tmp_path / "whole"
    assert cli("--exp", "4.1", *TINY, "--generations", "3", "--out", whole).returncode == 0
    rows = lambda out: [r.split(",")[:-1] for r in
                        (out / "4.1" / "seed-1" / "stats.csv").read_text().splitlines()]
    assert rows(run) == rows(whole) and len(rows(run)) == 4
    assert json.loads((run / "4.1" / "seed-1" / "config.json").read_text())["generations"] == 3
    refused_untouched(run, resume(run, 1), "generations: config.json 3, command 1",
                      "not cut short")


def as_if_older_code_wrote(checkpoint: Path):
    with np.load(checkpoint) as f:
        saved = dict(f)
    setup = json.loads(str(saved["setup"]))
    setup["code_version"] = "0123456789ab"
    saved["setup"] = json.dumps(setup)
    np.savez(checkpoint, **saved)


def test_newer_code_resuming_a_run_is_noted_once(done, tmp_path):
    run = copy_of(done, tmp_path)
    checkpoint = run / "4.1" / "seed-1" / "checkpoint.npz"
    as_if_older_code_wrote(checkpoint)
    proc = cli(*resume(run, 3))
    assert proc.returncode == 0, proc.stderr
    output = proc.stdout + proc.stderr
    assert output.count("was started by code version 0123456789ab") == 1, output
    as_if_older_code_wrote(checkpoint)                  # finished: a rerun resumes nothing
    finished = cli(*resume(run, 3))
    assert finished.returncode == 0 and "already complete" in finished.stdout, finished.stderr
    assert "was started by code version" not in finished.stdout + finished.stderr


def test_more_workers_than_cores_is_noted(done, tmp_path):
    run = copy_of(done, tmp_path)
    proc = cli("--exp", "4.1", *TINY[:-2], "--workers", "256", "--generations", "2", "--out", run)
    assert proc.returncode == 0 and "--workers 256 on a machine with" in proc.stdout


def test_a_quick_run_says_what_it_showed_and_where_to_look(tmp_path):
    proc = cli("--exp", "4.1", "--quick", "--generations", "1", "--population", "5",
               "--trials", "1", "--test-trials", "1", "--workers", "1", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    last = proc.stdout.strip().splitlines()[-1]
    assert last.startswith("quick run done (NOT the paper's scale")
    assert "seed 1: the best grasped in training in" in last
    assert "--replay results/best-4.1.npz" in last


def test_snapshots_and_trajectories_go_under_out_not_beside_the_genome(tmp_path):
    beside = lambda: sorted(p.name for p in (ROOT / "results").iterdir() if p.is_file())
    results = beside()                  # the shipped genomes, and nothing written beside them
    proc = cli("--snapshots", "results/best-4.1.npz", "--trial-index", "1", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    png = tmp_path / "best-4.1.trial-1.snapshots.png"
    assert png.stat().st_size > 1000 and f"wrote {png}" in proc.stdout
    proc = cli("--trajectory", "results/best-4.3.npz", "--out", tmp_path)
    assert proc.returncode == 0 and (tmp_path / "best-4.3.trajectory.png").exists()
    assert beside() == results


def test_replay_states_its_summary_once_and_takes_fresh_trials():
    out = cli("--replay", "results/best-4.1.npz", "--test-trials", "3").stdout
    assert out.count("--gp held") == 1 and "success 3/3" in out.splitlines()[-1]
    fresh = cli("--replay", "results/best-4.1.npz", "--test-trials", "3", "--test-seed", "12345")
    assert "drawn from --test-seed 12345" in fresh.stdout
    assert fresh.stdout.splitlines()[0] != out.splitlines()[0]          # other objects


def readme_block(starting: str) -> str:
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)
    return next(b for b in blocks if b.startswith(starting))


def test_the_readme_fitness_example_runs_and_pays_nothing_for_a_resting_object():
    namespace = dict(vars(grasp))
    exec(readme_block("def evaluate("), namespace)
    evaluate = namespace["evaluate"]
    setup = grasp.Setup(exp="4.1", seed=1, generations=1, population=5, parents=1, trials=2,
                        test_trials=1, steps=800, remove_at=700)
    still = world.Keyframes([(0, list(world.INITIAL_POSTURE_DEG))])
    namespace["controller_for"] = lambda setup, genome: still      # touches nothing
    score, grasps = evaluate(np.zeros(setup.genome_bits, np.uint8), 0, setup)
    assert (score, grasps) == (0, 0)
    namespace["controller_for"] = lambda setup, genome: world.Keyframes(world.SCRIPTED_GRASP)
    score, grasps = evaluate(None, 0, setup)
    assert score > 0
