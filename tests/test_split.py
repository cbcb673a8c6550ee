"""The split of grasp.py into world.py, grasp.py, runs.py and figures.py changed no number:
a tiny run of each experiment, with the engine settings of that time, writes the same
stats.csv (all but the seconds) and the same best genomes and final population as the code
before the split did (tests/data/before-split.json, written by it)."""
import csv
import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
BEFORE = json.loads((ROOT / "tests" / "data" / "before-split.json").read_text())


def digest(path, key) -> str:
    with np.load(path) as f:
        return hashlib.sha256(np.asarray(f[key], dtype=np.uint8).tobytes()).hexdigest()[:16]


@pytest.mark.parametrize("exp", sorted(BEFORE["runs"]))
def test_a_tiny_run_equals_the_one_before_the_split(exp, tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "grasp.py"), "--exp", exp,
                           *BEFORE["command"].split(), "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    folder = tmp_path / exp / "seed-1"
    with open(folder / "stats.csv", newline="") as f:
        stats = [row[:5] for row in csv.reader(f)]
    before = BEFORE["runs"][exp]
    assert stats == before["stats"]
    for generation, sha in before["best_genome_sha256"].items():
        assert digest(folder / "genomes" / f"gen-{int(generation):04d}.npz", "genome") == sha
    assert digest(folder / "checkpoint.npz", "population") == before["checkpoint_population_sha256"]
