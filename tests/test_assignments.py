"""ASSIGNMENTS.md stays true to the code: every flag it names exists, every function or
class it names is there, and each exercise's commands and code run (at a tiny scale), so
that a rename breaks this test, not a lab session."""
import inspect
import re
import shlex
import subprocess
import sys
from pathlib import Path

import figures
import ga
import cli
import grasp
import network
import runs
import world

ROOT = Path(__file__).resolve().parents[1]
TEXT = (ROOT / "ASSIGNMENTS.md").read_text()
EXERCISES = TEXT.split("## For instructors")[0]
MODULES = (grasp, world, ga, network, runs, figures, cli)
TINY = {"--population": "15", "--trials": "1", "--test-trials": "2", "--generations": "1"}


def commands():
    return [line for block in re.findall(r"```bash\n(.*?)```", EXERCISES, re.S)
            for line in block.splitlines() if line.startswith("python grasp.py")]


def test_every_flag_named_exists():
    options = {o for action in cli.parser()._actions for o in action.option_strings}
    named = set(re.findall(r"(?<![\w-])--[a-z][a-z-]+", EXERCISES))
    assert named - options == set()


def resolves(name: str) -> bool:
    head, *rest = name.split(".")
    for module in MODULES:
        if module.__name__ == head and rest:
            obj = module
            for part in rest:
                if not hasattr(obj, part):
                    return False
                obj = getattr(obj, part)
            return True
        if hasattr(module, head):
            obj = getattr(module, head)
            if not rest or hasattr(obj, rest[0]):
                return True
    return False


def test_every_function_and_class_named_exists():
    named = set(re.findall(r"`((?:[A-Z][A-Za-z]+|[a-z_]+)\.[a-z_]+|[a-z]+_[a-z_]+|[A-Z]{3,}[A-Z_]*)`",
                           EXERCISES))
    named = {n for n in named if not n.endswith((".py", ".md", ".csv", ".npz", ".png"))}
    instance = {"Network.tau", "Network.hidden"}      # set in __init__: checked below
    assert "on_step" in inspect.signature(grasp.run_trial).parameters
    assert hasattr(world.pybullet, "GEOM_CYLINDER")
    missing = {n for n in named - instance - {"on_step", "GEOM_CYLINDER"} if not resolves(n)}
    assert missing == set()
    genome, saved = runs.load_genome(ROOT / "results" / "best-4.3.npz")
    net = grasp.controller_for(grasp.setup_from_dict(saved), genome)
    assert hasattr(net, "tau") and hasattr(net, "hidden") and hasattr(net, "keep")


def tiny(line: str, out: Path) -> list:
    """An exercise's command at a tiny scale, writing under `out` instead of runs/."""
    args = shlex.split(line)[2:]
    for flag, value in TINY.items():
        if flag in args:
            args[args.index(flag) + 1] = value
        elif "--exp" in args and "--plot" not in args:
            args += [flag, value]
    if "--replay" in args and "--test-trials" not in args:
        args += ["--test-trials", "2"]
    args = [str(out / a[len("runs/"):]) if a.startswith("runs/") else a for a in args]
    if "--exp" in args or "--plot" in args or "--plot-trial" in args:
        args += ["--out", str(out)] if "--out" not in args else []
    if "--replay" in args and "--trial-index" not in args:
        args = [a for a in args if a != "--plot-trial"]
    return args


def test_each_exercise_command_runs_at_a_tiny_scale(tmp_path):
    lines = commands()
    assert len(lines) >= 10
    for line in lines:
        args = tiny(line, tmp_path)
        proc = subprocess.run([sys.executable, str(ROOT / "grasp.py"), *args],
                              capture_output=True, text=True, timeout=900)
        assert proc.returncode == 0, f"{line}\n{proc.stderr}"
    assert (tmp_path / "overlay.png").stat().st_size > 1000


def test_the_memory_exercise_code_runs(capsys):
    block = re.search(r"```python\n(.*?)```", EXERCISES, re.S).group(1)
    exec(block, {})
    printed = capsys.readouterr().out
    assert "tau:" in printed and "grasped:" in printed


def test_the_trial_plot_of_exercise_5(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "grasp.py"), "--replay",
                           "results/best-4.3.npz", "--trial-index", "0", "--plot-trial",
                           "--out", str(tmp_path)], capture_output=True, text=True, timeout=600,
                          cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "best-4.3.trial-0.png").stat().st_size > 10000
