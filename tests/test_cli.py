"""The command line: every experiment end to end on a tiny budget, resume, bad input."""
import csv
import dataclasses
import json
import multiprocessing
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import cli as command_line
import grasp
import figures
import runs
import world

ROOT = Path(__file__).resolve().parents[1]
TINY = ["--population", "5", "--trials", "2", "--test-trials", "2", "--generations", "2",
        "--workers", "1"]


def cli(*args, ok=True):
    proc = subprocess.run([sys.executable, str(ROOT / "grasp.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=600)
    if ok:
        assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc


def stats(folder, drop_seconds=True):
    with open(folder / "stats.csv") as f:
        rows = list(csv.reader(f))
    return [r[:-1] for r in rows] if drop_seconds else rows


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    for exp in grasp.EXPERIMENTS:
        proc = cli("--exp", exp, *TINY, "--out", out)
        assert f"{exp} seed 1 gen 1 (2/2 done)" in proc.stdout
    return out


@pytest.mark.parametrize("exp", list(grasp.EXPERIMENTS))
def test_every_experiment_runs_to_its_final_save(run_dir, exp):
    folder = run_dir / exp / "seed-1"
    config = json.loads((folder / "config.json").read_text())
    assert config["exp"] == exp and config["population"] == 5 and config["code_version"]
    rows = stats(folder)
    assert rows[0] == list(runs.STATS_HEADER[:-1]) and [r[0] for r in rows[1:]] == ["0", "1"]
    assert sorted(p.name for p in (folder / "genomes").iterdir()) == ["gen-0000.npz", "gen-0001.npz"]
    with np.load(folder / "checkpoint.npz") as ck:
        assert int(ck["generation"]) == 2
        assert ck["population"].shape == (5, grasp.setup_from_dict(config).genome_bits)


def test_running_again_resumes_a_finished_run_without_redoing_it(run_dir):
    folder = run_dir / "4.1" / "seed-1"
    before = stats(folder, drop_seconds=False)
    config = json.loads((folder / "config.json").read_text())
    config["code_version"] = "started-by-older-code"
    (folder / "config.json").write_text(json.dumps(config))
    proc = cli("--exp", "4.1", *TINY, "--out", run_dir)
    assert "already complete" in proc.stdout
    assert stats(folder, drop_seconds=False) == before
    # the record of the code that made the run is kept
    assert json.loads((folder / "config.json").read_text())["code_version"] == "started-by-older-code"


def test_replay_plot_snapshots_trajectory(run_dir):
    genome = run_dir / "4.1" / "seed-1" / "genomes" / "gen-0001.npz"
    proc = cli("--replay", genome)
    assert "trial   0" in proc.stdout and "success" in proc.stdout
    bars = cli("--replay", run_dir / "4.2" / "seed-1" / "genomes" / "gen-0001.npz").stdout
    assert re.search(r"trial   0  bar .* yaw +[\d.]+ -> +[\d.]+  at", bars)   # §4.2: turned?
    bins = re.search(r"grasped by the bar's yaw at the start \(deg\): (.*)", bars).group(1)
    counts = [tuple(map(int, c.split()[1].split("/"))) for c in bins.split(", ")]
    assert [c.split()[0] for c in bins.split(", ")] == ["0-30", "30-60", "60-90", "90-120",
                                                        "120-150", "150-180"]
    assert sum(n for _, n in counts) == bars.count(" bar ")            # every trial, once
    assert sum(g for g, _ in counts) == bars.count("GRASPED")
    proc = cli("--exp", "4.1", "--plot", "--out", run_dir)
    assert (run_dir / "4.1" / "figure-4.png").stat().st_size > 1000
    assert "seed-1: 2 generations" in proc.stdout
    assert "mean of all 10 replications over their first 2 generations" in proc.stdout
    proc = cli("--snapshots", genome, "--out", run_dir)
    assert (run_dir / "gen-0001.trial-0.snapshots.png").stat().st_size > 1000
    genome43 = run_dir / "4.3" / "seed-1" / "genomes" / "gen-0001.npz"
    proc = cli("--trajectory", genome43, "--out", run_dir)
    assert (run_dir / "gen-0001.trajectory.png").stat().st_size > 1000
    cubes = cli("--replay", ROOT / "results" / "best-4.3.npz", "--test-trials", "5",
                "--shift", "0.3", "0")
    *axes, note = re.search(r"grasped by the cube's place: (.*)", cubes.stdout).group(1).split("; ")
    assert note == "a cube --shift moved out of the area counts in the edge band it went past"
    places = [[tuple(map(int, band.rsplit(" ", 1)[1].split("/"))) for band in axis.split(", ")]
              for axis in axes]
    assert [band.split(" (")[0] for band in axes[0].split(", ")] == ["x near", "x middle", "x far"]
    for axis in places:                 # every cube once on each axis, moved out of the area too
        assert sum(n for _, n in axis) == 5
        assert sum(g for g, _ in axis) == cubes.stdout.count("GRASPED")
    assert places[0][2][1] == sum(1 for x in re.findall(r"at \(([\d.]+),", cubes.stdout)
                                  if float(x) >= 1.125)


def interrupt_after(calls):
    """A `map` that runs `calls` evaluation batches and then acts like Ctrl-C."""
    count = [0]

    def mapper(fn, items):
        count[0] += 1
        if count[0] > calls:
            raise KeyboardInterrupt
        return list(map(fn, items))
    return mapper


def tiny_setup(exp="4.1", generations=4):
    return grasp.Setup(exp=exp, seed=7, generations=generations, population=5, parents=1,
                       trials=2, test_trials=2, steps=grasp.EXPERIMENTS[exp].steps,
                       remove_at=grasp.EXPERIMENTS[exp].remove_at)


def test_stopped_and_resumed_equals_uninterrupted_with_1_and_2_workers(tmp_path):
    setup = tiny_setup()
    grasp.run_replication(setup, tmp_path / "whole", map, log=lambda *a: None)
    with pytest.raises(KeyboardInterrupt):          # dies inside generation 2 (2 maps per gen)
        grasp.run_replication(setup, tmp_path / "cut", interrupt_after(5), log=lambda *a: None)
    assert [r[0] for r in stats(tmp_path / "cut")[1:]] == ["0", "1"]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        grasp.run_replication(setup, tmp_path / "cut", pool.map, log=lambda *a: None)
    assert stats(tmp_path / "cut") == stats(tmp_path / "whole")
    for g in range(4):
        a = np.load(tmp_path / "whole" / "genomes" / f"gen-{g:04d}.npz")["genome"]
        b = np.load(tmp_path / "cut" / "genomes" / f"gen-{g:04d}.npz")["genome"]
        assert np.array_equal(a, b)


def test_a_checkpoint_of_other_settings_is_refused_and_kept(run_dir):
    ck = run_dir / "4.2" / "seed-1" / "checkpoint.npz"
    before = ck.read_bytes()
    proc = cli("--exp", "4.2", *TINY[:-6], "--trials", "3", "--workers", "1", "--out", run_dir,
               ok=False)
    assert proc.returncode == 2
    assert "trials: config.json 2, command 3" in proc.stderr and "--fresh" in proc.stderr
    assert ck.read_bytes() == before


def test_a_damaged_checkpoint_is_refused_before_anything_is_touched(tmp_path):
    folder = tmp_path / "4.1" / "seed-1"
    folder.mkdir(parents=True)
    (folder / "checkpoint.npz").write_bytes(b"PK\x03\x04 not really a zip")
    (folder / "stats.csv").write_text("keep me\n")
    proc = cli("--exp", "4.1", *TINY, "--out", tmp_path, ok=False)
    assert proc.returncode == 2 and "damaged or truncated" in proc.stderr
    assert (folder / "stats.csv").read_text() == "keep me\n"
    assert (folder / "checkpoint.npz").read_bytes() == b"PK\x03\x04 not really a zip"


@pytest.mark.parametrize("config,said", [
    (None, "config.json: missing"), ("{bad", "config.json is damaged"),
    ('{"physics": {}, "exp": "9"}', "config.json: names no experiment")])
def test_a_run_whose_config_is_missing_or_damaged_is_not_plotted(tmp_path, config, said):
    folder = tmp_path / "seed-1"
    folder.mkdir()
    (folder / "stats.csv").write_text(",".join(runs.STATS_HEADER) + "\n0,1,1,0,0,1.0\n")
    if config is not None:
        (folder / "config.json").write_text(config)
    for where in (folder, tmp_path):
        proc = cli("--plot", where, "--out", tmp_path / "pictures", ok=False)
        assert proc.returncode == 2 and said in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "pictures" / "overlay.png").exists()
    neighbour = tmp_path / "seed-2"                 # a sound replication beside the damaged one
    neighbour.mkdir()
    (neighbour / "stats.csv").write_text((folder / "stats.csv").read_text())
    (neighbour / "config.json").write_text(json.dumps({"exp": "4.1", "physics": {},
                                                       "generations": 1}))
    cli("--plot", neighbour, "--out", tmp_path / "pictures")
    assert (tmp_path / "pictures" / "overlay.png").stat().st_size > 1000


def test_bad_genome_files_are_refused(run_dir, tmp_path):
    genome = run_dir / "4.1" / "seed-1" / "genomes" / "gen-0000.npz"
    proc = cli("--replay", genome, "--exp", "4.3", ok=False)
    assert proc.returncode == 2 and "genome of experiment 4.1, not 4.3" in proc.stderr
    with np.load(genome) as f:
        parts = dict(f)
    parts["genome"] = parts["genome"][:-8]
    short = tmp_path / "short.npz"
    np.savez(short, **parts)
    proc = cli("--replay", short, ok=False)
    assert "1144 bits, experiment 4.1 needs 1152" in proc.stderr
    junk = tmp_path / "junk.npz"
    junk.write_text("hello")
    message = cli("--replay", junk, ok=False).stderr
    assert "not a readable genome file (not a .npz archive" in message
    assert "pickle" not in message      # NumPy's own message would suggest loading it unsafely
    assert "no such genome file" in cli("--replay", tmp_path / "none.npz", ok=False).stderr


@pytest.mark.parametrize("args,message", [
    (["--exp", "4.4"], "invalid choice: '4.4'"),
    (["--exp", "4.1", "--generations", "0"], "expected a number of at least 1, got 0"),
    (["--exp", "4.1", "--population", "-5"], "expected a number of at least 1, got -5"),
    (["--exp", "4.1", "--trials", "two"], "expected a whole number, got 'two'"),
    (["--exp", "4.1", "--seed", "-1"], "--seed: expected a number of at least 0, got -1"),
    (["--replay", ROOT / "results" / "best-4.1.npz", "--test-seed", "-3"],
     "--test-seed: expected a number of at least 0, got -3"),
    (["--replay", ROOT / "results" / "best-4.1.npz", "--shift", "0.1", "nan"],
     "--shift: expected a finite number, got nan"),
    (["--snapshots", ROOT / "results" / "best-4.1.npz", "--trial-index", "-3"],
     "--trial-index: expected a number of at least 0, got -3"),
    (["--snapshots", ROOT / "results" / "best-4.1.npz", "--trial-index", "100"],
     "--trial-index 100: there are 100 test trials, 0 to 99"),
    (["--replay", ROOT / "results" / "best-4.1.npz", "--test-trials", "10", "--trial-index", "10"],
     "--trial-index 10: there are 10 test trials, 0 to 9"),
    (["--exp", "4.1", "--population", "12"], "use a multiple of 5"),
    (["--exp", "4.1", "--friction", "-1"], "--friction: expected a number at least 0, got -1"),
    (["--exp", "4.1", "--motor-gain", "0"], "--motor-gain: expected a number above 0, got 0"),
    (["--exp", "4.1", "--gravity", "heavy"], "--gravity: expected a number, got 'heavy'"),
    (["--exp", "4.1", "--gravity", "nan"], "--gravity: expected a number at least 0, got nan"),
    (["--exp", "4.1", "--base-twist", "inf"], "--base-twist: expected a number at least 0, "
                                              "got inf"),
    (["--exp", "4.3", "--base-twist", "210"], "--base-twist 210 puts the hand inside the object "
                                              "at the start in 18 of §4.3's 100 test trials"),
    ([], "say which experiment"),
])
def test_bad_arguments_get_clear_messages(args, message):
    proc = cli(*args, ok=False)
    assert proc.returncode == 2 and message in proc.stderr


@pytest.mark.parametrize("flag", ["--repeats", "--genomes", "--trials"])
def test_the_benchmark_refuses_a_count_below_one_before_it_starts(flag):
    proc = subprocess.run([sys.executable, str(ROOT / "benchmark.py"), flag, "0"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert f"argument {flag}: expected a number of at least 1, got 0" in proc.stderr
    assert proc.stdout == ""


def test_world_flags_reach_the_physics_of_every_replication():
    args = command_line.parser().parse_args(["--exp", "4.1", "--replications", "2", "--friction", "1.0",
                                      "--base-twist", "200", "--motor-gain", "5",
                                      "--gravity", "0.5", "--no-wrist-collision"])
    physics = world.Physics(gravity=0.5, motor_gain=5.0, friction=1.0, base_twist=200.0,
                            wrist_collision=False)
    assert [s.physics for s in command_line.setups_from(args)] == [physics, physics]
    assert world.starts_inside(physics, grasp.test_trials("4.1", 100)) == []   # 200 deg: clear


def test_each_experiment_starts_at_its_own_base_twist_unless_told():
    """A2: §4.1 and §4.2 default to 210 deg, §4.3 to 195; --base-twist overrides all three."""
    twist = lambda *a: command_line.setups_from(command_line.parser().parse_args(a))[0].physics.base_twist
    assert [twist("--exp", x) for x in ("4.1", "4.2", "4.3")] == [210.0, 210.0, 195.0]
    assert [twist("--exp", x, "--base-twist", "195") for x in ("4.1", "4.2")] == [195.0, 195.0]


def test_a_run_at_the_old_default_twist_says_how_to_resume(tmp_path):
    cli("--exp", "4.1", *TINY, "--base-twist", "195", "--out", tmp_path)
    proc = cli("--exp", "4.1", *TINY, "--out", tmp_path, ok=False)
    assert proc.returncode == 2
    assert "physics.base_twist: config.json 195.0, command 210.0" in proc.stderr
    assert "pass --base-twist 195 to resume it" in proc.stderr
    again = cli("--exp", "4.1", *TINY, "--base-twist", "195", "--out", tmp_path)
    assert "already complete" in again.stdout


@pytest.mark.parametrize("key,value", [
    ("generations", 3), ("population", 10), ("trials", 2), ("test_trials", 4), ("nc", "steps"),
    ("gp", "end"), ("physics.gravity", 0.5), ("physics.motor_gain", 5.0),
    ("physics.friction", 1.0), ("physics.base_twist", 200.0), ("physics.solver_iterations", 20)])
def test_the_flag_a_refused_resume_names_sets_that_setting(key, value):
    assert key in runs.VALUED_FLAGS
    setup = command_line.setups_from(command_line.parser().parse_args(
        ["--exp", "4.1", *runs.as_flag(key, value).split()]))[0]
    d = runs.setup_dict(setup)
    assert (d["physics"][key[8:]] if key.startswith("physics.") else d[key]) == value


def test_an_unwritable_output_folder_is_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = cli("--exp", "4.1", *TINY, "--out", blocker, ok=False)
    assert proc.returncode == 2 and "cannot write to" in proc.stderr


@pytest.mark.parametrize("args", [
    ["--snapshots", ROOT / "results" / "best-4.1.npz"],
    ["--trajectory", ROOT / "results" / "best-4.1.npz"],
    ["--replay", ROOT / "results" / "best-4.1.npz", "--test-trials", "1", "--trial-index", "0",
     "--plot-trial"],
    ["--plot", ROOT / "results" / "4.1"],
])
def test_a_picture_into_a_file_named_as_the_output_folder_is_refused(tmp_path, args):
    blocker = tmp_path / "file"
    blocker.write_text("kept")
    proc = cli(*args, "--out", blocker / "pictures", ok=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert f"cannot write to {blocker / 'pictures'} ({blocker} is a file, not a folder); " \
           "choose a writable --out" in proc.stderr
    assert blocker.read_text() == "kept"


def test_a_picture_or_a_plot_given_a_file_for_a_folder_is_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("kept")
    proc = cli("--picture", blocker / "figure-3.png", ok=False)
    assert proc.returncode == 2 and "choose a writable --picture" in proc.stderr
    proc = cli("--plot", blocker, ok=False)
    assert proc.returncode == 2 and f"{blocker}: a file, not a folder" in proc.stderr
    assert blocker.read_text() == "kept"


def test_a_file_the_disk_refuses_is_named_without_a_traceback(monkeypatch, capsys):
    def full(*args):
        raise OSError(28, "No space left on device", "runs/4.1/seed-1/checkpoint.npz.tmp")
    monkeypatch.setattr(command_line.signal, "signal", lambda *a: None)   # pytest's stay
    monkeypatch.setattr(command_line, "run_experiment", full)
    assert command_line.main(["--exp", "4.1", "--quick"]) == 1
    said = capsys.readouterr().err
    assert said == ("grasp.py: error: runs/4.1/seed-1/checkpoint.npz.tmp: No space left on "
                    "device (the checkpoint of the last finished generation is kept: the same "
                    "command resumes it)\n")
    monkeypatch.setattr(figures, "main", full)
    assert command_line.main(["--replay", str(ROOT / "results" / "best-4.1.npz")]) == 1
    assert capsys.readouterr().err.endswith("No space left on device\n")


def test_output_read_only_in_part_ends_quietly():
    """`python grasp.py --replay FILE | head -1`: the reader leaves, the replay stops, no trace."""
    proc = subprocess.Popen([sys.executable, str(ROOT / "grasp.py"), "--replay",
                             ROOT / "results" / "best-4.1.npz", "--test-trials", "1000"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().startswith("trial   0")
    proc.stdout.close()
    assert proc.wait(timeout=300) == 1
    assert proc.stderr.read() == ""


def test_ctrl_c_keeps_a_checkpoint_that_resumes(tmp_path):
    """SIGINT to the whole process group, as a terminal's Ctrl-C sends it, with 2 workers."""
    import os
    import signal
    args = [sys.executable, str(ROOT / "grasp.py"), "--exp", "4.1", "--population", "5",
            "--trials", "2", "--test-trials", "2", "--generations", "4", "--workers", "2",
            "--seed", "3"]
    proc = subprocess.Popen(args + ["--out", str(tmp_path / "cut")], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    for line in proc.stdout:
        if "(2/4 done)" in line:
            os.killpg(proc.pid, signal.SIGINT)
            break
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and "interrupted" in err, err
    done = [r[0] for r in stats(tmp_path / "cut" / "4.1" / "seed-3")[1:]]
    assert done[:2] == ["0", "1"] and len(done) < 4
    resumed = subprocess.run(args + ["--out", str(tmp_path / "cut")], capture_output=True,
                             text=True, timeout=600)
    assert "resuming at generation" in resumed.stdout, resumed.stdout + resumed.stderr
    subprocess.run(args + ["--out", str(tmp_path / "whole")], capture_output=True, text=True,
                   timeout=600, check=True)
    assert stats(tmp_path / "cut" / "4.1" / "seed-3") == stats(tmp_path / "whole" / "4.1" / "seed-3")


def test_a_second_process_on_the_same_run_is_refused(tmp_path):
    folder = tmp_path / "4.1" / "seed-1"
    folder.mkdir(parents=True)
    (folder / "running.lock").write_text("1")              # a live process (init)
    proc = cli("--exp", "4.1", *TINY, "--out", tmp_path, ok=False)
    assert proc.returncode == 2 and "is being run by process 1" in proc.stderr
    assert not (folder / "stats.csv").exists()
    (folder / "running.lock").write_text("999999999")      # no such process: a stale lock
    cli("--exp", "4.1", *TINY, "--out", tmp_path)
    assert not (folder / "running.lock").exists()
    assert [r[0] for r in stats(folder)[1:]] == ["0", "1"]


def test_records_older_than_a_setting_are_read_with_the_value_they_ran_with(tmp_path):
    """A run recorded before `nc`, `direct`, `solver_iterations` and `gp` existed counted NC
    per step, without direct links, with 50 solver iterations, judging GP at the end: that is
    how its checkpoint and genomes are read, whatever today's defaults are, so it resumes only
    under its own settings."""
    old = runs.setup_dict(grasp.Setup(exp="4.1", seed=1, generations=3, population=5,
                                       parents=1, trials=2, test_trials=2, steps=800,
                                       remove_at=700))
    del old["nc"], old["direct"], old["physics"]["solver_iterations"], old["gp"]
    setup = grasp.setup_from_dict(old)
    assert (setup.nc, setup.direct, setup.physics.solver_iterations, setup.gp) == \
        ("steps", False, 50, "end")
    folder = tmp_path / "4.1" / "seed-1"
    folder.mkdir(parents=True)
    np.savez(folder / "checkpoint.npz", generation=1, setup=json.dumps(old),
             population=np.zeros((5, setup.genome_bits), dtype=np.uint8))
    (folder / "stats.csv").write_text(",".join(runs.STATS_HEADER) + "\n0,0,0.0,0,0.0,1.0\n")
    assert runs.read_checkpoint(folder, setup)[0] == 1
    with pytest.raises(runs.UsageError, match="nc: checkpoint 'steps', command 'onsets'"):
        runs.read_checkpoint(folder, dataclasses.replace(setup, nc="onsets"))
    with pytest.raises(runs.UsageError, match="direct: checkpoint False, command True"):
        runs.read_checkpoint(folder, dataclasses.replace(setup, direct=True))
    with pytest.raises(runs.UsageError, match="gp: checkpoint 'end', command 'held'"):
        runs.read_checkpoint(folder, dataclasses.replace(setup, gp="held"))


def test_the_code_version_is_the_code_that_was_imported(monkeypatch):
    """Editing the sources during a run must not change the version its records name."""
    version = runs.code_version()
    monkeypatch.setattr(grasp.Path, "read_bytes", lambda self: b"edited while running")
    assert runs.code_version() == version


def test_genome_files_name_the_code_that_made_each_generation_and_rescore_it(
        run_dir, tmp_path, monkeypatch):
    """A run resumed under newer code shows both versions, generation by generation, and
    today's code gives each recorded best its recorded fitness and grasps again."""
    from studies import rescore
    folder = tmp_path / "seed-1"
    shutil.copytree(run_dir / "4.1" / "seed-1", folder)
    version = runs.code_version()
    assert runs.code_history(folder) == [(version, 0, 1)]
    genome, saved = runs.load_genome(folder / "genomes" / "gen-0001.npz")
    with np.load(folder / "genomes" / "gen-0001.npz") as f:
        fit, test = float(f["fitness"]), float(f["test_success"])
    monkeypatch.setattr(runs, "code_version", lambda: "0123456789ab")   # as if resumed later
    runs.save_genome(folder / "genomes" / "gen-0001.npz", genome, grasp.setup_from_dict(saved),
                     1, fit, test)
    history = runs.code_history(folder)
    assert history == [(version, 0, 0), ("0123456789ab", 1, 1)]
    assert rescore.picks(history) == [0, 1] and rescore.picks(history, after=1) == [1]
    for generation in (0, 1):
        row = rescore.rescore(folder, generation, runs.read_stats(folder / "stats.csv"))
        assert row["same"] and row["rescored_fitness"] == row["recorded_fitness"], row
    # An edited record is named, and the study's table is not written.
    stats = folder / "stats.csv"
    stats.write_text(stats.read_text().replace("\n1,", "\n1,9", 1))
    monkeypatch.setattr(rescore, "folders", lambda: [(folder, 0)])
    monkeypatch.setattr(rescore, "CSV", tmp_path / "rescore.csv")
    with pytest.raises(SystemExit, match=r"stats.csv, line 3: best_fitness 9"):
        rescore.main()
    assert not (tmp_path / "rescore.csv").exists()


def test_the_overlay_shows_a_folders_longer_mean_when_one_replication_has_just_begun(
        tmp_path, monkeypatch):
    import matplotlib.axes
    for name, lengths in (("base", (4, 4, 1)), ("variant", (4, 4))):
        for seed, n in enumerate(lengths, 1):
            folder = tmp_path / name / "4.1" / f"seed-{seed}"
            folder.mkdir(parents=True)
            rows = [",".join(runs.STATS_HEADER)]
            rows += [f"{g},0,0,0,{10 * g + seed},60" for g in range(n)]
            (folder / "stats.csv").write_text("\n".join(rows) + "\n")
            (folder / "config.json").write_text(json.dumps({"exp": "4.1", "generations": 4}))
    labels, plot = [], matplotlib.axes.Axes.plot
    monkeypatch.setattr(matplotlib.axes.Axes, "plot", lambda self, x, y, *a, **k: (
        labels.append((k.get("label"), list(y))), plot(self, x, y, *a, **k))[1])
    figures.overlay([tmp_path / "base", tmp_path / "variant"], "4.1", tmp_path / "o.png")
    means = [(label, y) for label, y in labels if label]
    assert means == [(f"{tmp_path / 'base'} (mean of 3, up to 2.0%)", [2.0]),
                     ("  the 2 with 4 generations, up to 31.5%", [1.5, 11.5, 21.5, 31.5]),
                     (f"{tmp_path / 'variant'} (mean of 2, up to 31.5%)", [1.5, 11.5, 21.5, 31.5])]


def test_summary_says_when_a_replication_never_grasped_and_when_it_has_not_yet(tmp_path):
    for seed, planned in ((1, 3), (2, 50)):          # seed 2 was started for 50 generations
        folder = tmp_path / "4.1" / f"seed-{seed}"
        folder.mkdir(parents=True)
        rows = [",".join(runs.STATS_HEADER)] + [f"{g},120,40,0,5,60" for g in range(3)]
        (folder / "stats.csv").write_text("\n".join(rows) + "\n")
        (folder / "config.json").write_text(json.dumps({"generations": planned}))
    lines = figures.summary(tmp_path, "4.1").splitlines()
    assert lines[0].endswith("; no grasp in training, never 10% of the test trials")
    assert lines[1].startswith("seed-2: 3 of 50 generations")
    assert lines[1].endswith("; no grasp in training yet, not 10% of the test trials yet")


def test_summary_reports_the_best_run_the_mean_of_all_and_of_those_that_ran_furthest(tmp_path):
    def write(seed, success):
        folder = tmp_path / "4.1" / f"seed-{seed}"
        folder.mkdir(parents=True)
        rows = [",".join(runs.STATS_HEADER)]
        rows += [f"{g},0,0,{int(x >= 30)},{x},60" for g, x in enumerate(success)]
        (folder / "stats.csv").write_text("\n".join(rows) + "\n")
    write(1, [0, 10, 40, 20])
    write(2, [0, 30, 20, 20])
    write(10, [90, 50])                  # unfinished: in the mean of all, not in the longer one
    lines = figures.summary(tmp_path, "4.1").splitlines()
    assert [line.split(":")[0] for line in lines[:3]] == ["seed-1", "seed-2", "seed-10"]
    assert lines[0] == ("seed-1: 4 generations in 4 min, best 40% (generation 2), "
                        "last 4 0-40% (mean 17.5%), mean over all 17.5%; first grasp in training "
                        "at generation 2 (in 1 of 4 generations, up to 1 trial), first >= 10% of "
                        "the test trials at generation 1")
    assert lines[3] == "replications whose best reached 10%: 3 of 3, 50%: 1 of 3"
    assert lines[4] == ("after a generation whose best grasped in training, the next one's "
                        "did too 1 time in 3; the 2 losses followed bests that grasped 1 trial")
    assert lines[-2] == ("mean of all 3 replications over their first 2 generations: up to "
                         "30.0% (generation 0), 30.0% at the last")
    assert lines[-1] == ("mean of the 2 replications over their first 4 generations: up to "
                         "30.0% (generation 2), 20.0% at the last")
    assert figures.plot(tmp_path, "4.1").stat().st_size > 1000
    (tmp_path / "4.1" / "seed-10" / "stats.csv").unlink()      # all as long: one mean
    assert figures.summary(tmp_path, "4.1").splitlines()[-1] == (
        "mean of both replications over their first 4 generations: up to 30.0% "
        "(generation 2), 20.0% at the last")
    assert len(figures.summary(tmp_path, "4.1").splitlines()) == 5
    write(3, [0, 0, 0, 0, 80, 90])       # one ran further: its line is its own, no mean of 1
    lines = figures.summary(tmp_path, "4.1").splitlines()
    assert len(lines) == 6 and lines[-1].startswith("mean of all 3 replications over their "
                                                    "first 4 generations")


@pytest.mark.parametrize("grasps, said", [
    ([[0, 0], [0]], "no generation's best grasped in training before the last"),
    ([[0, 2, 3, 5]], "after a generation whose best grasped in training, the next one's did "
                     "too 2 times in 2; none was lost"),
    ([[4, 0, 1, 1], [2, 0]], "after a generation whose best grasped in training, the next "
                             "one's did too 1 time in 3; the 2 losses followed bests that "
                             "grasped 2-4 trials"),
    ([[3, 0]], "after a generation whose best grasped in training, the next one's did too 0 "
               "times in 1; the 1 loss followed a best that grasped 3 trials")])
def test_the_summary_says_how_often_a_grasp_is_kept(grasps, said):
    """The tapping trap's signature (RESULTS.md, Summary): a grasp is lost only while rare."""
    curves = [figures.Replication(f"seed-{k}", list(range(len(g))), [0.0] * len(g), 60.0,
                                  len(g), g) for k, g in enumerate(grasps, 1)]
    assert figures.kept(curves) == said


def test_an_unfinished_replication_says_how_far_it_got(tmp_path):
    folder = tmp_path / "4.2" / "seed-1"
    folder.mkdir(parents=True)
    rows = [",".join(runs.STATS_HEADER)] + [f"{g},0,0,0,0.0,60" for g in range(3)]
    (folder / "stats.csv").write_text("\n".join(rows) + "\n")
    (folder / "config.json").write_text(json.dumps({"exp": "4.2", "generations": 100}))
    assert figures.summary(tmp_path, "4.2").startswith("seed-1: 3 of 100 generations in 3 min")
    assert figures.summary(tmp_path, "4.2").splitlines()[-1] == (
        "mean of the 1 replication over its first 3 generations: up to 0.0% (generation 0), "
        "0.0% at the last")
    assert figures.unfinished(figures.replications(tmp_path, "4.2")) == (
        "unfinished: seed-1 3 of 100 generations")
    (folder / "config.json").write_text(json.dumps({"exp": "4.2", "generations": 3}))
    assert figures.unfinished(figures.replications(tmp_path, "4.2")) == ""
    (folder / "config.json").write_text(json.dumps({"exp": "4.2", "generations": 100}))
    assert figures.plot(tmp_path, "4.2").stat().st_size > 1000
    (folder / "config.json").write_text("{not json")
    with pytest.raises(runs.UsageError, match="config.json.*generations"):
        figures.summary(tmp_path, "4.2")


@pytest.mark.parametrize("exp, marks", [("4.1", [100.0, 83.6]), ("4.2", [97.0, 76.4]),
                                        ("4.3", [89.0])])
def test_the_success_figures_mark_the_papers_numbers(tmp_path, monkeypatch, exp, marks):
    """Figures 4, 7 and 10 draw the paper's peaks (SPEC's table) as lines to compare with."""
    import matplotlib.axes
    drawn, axhline = [], matplotlib.axes.Axes.axhline
    monkeypatch.setattr(matplotlib.axes.Axes, "axhline",
                        lambda self, y=0, *a, **k: (drawn.append((y, k.get("label"))),
                                                    axhline(self, y, *a, **k))[1])
    folder = tmp_path / exp / "seed-1"
    folder.mkdir(parents=True)
    rows = [",".join(runs.STATS_HEADER)] + [f"{g},0,0,0,{10 * g}.0,60" for g in range(3)]
    (folder / "stats.csv").write_text("\n".join(rows) + "\n")
    assert figures.plot(tmp_path, exp).stat().st_size > 1000
    assert [y for y, _ in drawn] == marks
    assert all(label.startswith("paper: ") and f"{y:g}%" in label for y, label in drawn)
    assert grasp.EXPERIMENTS[exp].paper_result.startswith(f"best run up to {marks[0]:g}%")


def test_picture_makes_the_folder_it_is_asked_to_write_into(tmp_path):
    png = tmp_path / "not-yet" / "figure-3.png"
    proc = cli("--picture", png)
    assert png.stat().st_size > 0 and f"wrote {png}" in proc.stdout


def test_ship_copies_the_best_test_success_and_on_a_tie_the_later_generation(tmp_path):
    def genome(seed, generation, success):
        folder = tmp_path / "4.2" / f"seed-{seed}" / "genomes"
        folder.mkdir(parents=True, exist_ok=True)
        np.savez(folder / f"gen-{generation:04d}.npz", test_success=success, generation=generation)
    with pytest.raises(runs.UsageError, match="no genomes under"):
        figures.ship(tmp_path, "4.2")
    genome(1, 0, 5.0)
    with pytest.raises(runs.UsageError, match="grasps only 5% of the test trials"):
        figures.ship(tmp_path, "4.2")
    genome(1, 7, 62.0), genome(2, 3, 62.0), genome(2, 9, 61.0)
    figures.ship(tmp_path, "4.2")
    with np.load(tmp_path / "best-4.2.npz") as f:
        assert (float(f["test_success"]), int(f["generation"])) == (62.0, 7)
    (tmp_path / "4.2" / "seed-2" / "genomes" / "gen-0003.npz").write_bytes(b"PK\x03\x04 cut")
    with pytest.raises(runs.UsageError, match="gen-0003.npz: not a readable genome file"):
        figures.ship(tmp_path, "4.2")
