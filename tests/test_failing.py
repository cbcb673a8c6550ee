"""studies/failing.py: which replications it replays, and that a replay gives the committed rows."""
import csv
from pathlib import Path

import pytest

from studies import failing

ROOT = Path(__file__).resolve().parents[1]


def test_it_replays_the_replications_that_end_holding_nothing():
    assert failing.failing("4.1") == [(3, 49), (5, 49), (8, 49)]      # RESULTS.md, §4.1
    assert failing.failing("4.3") == [(5, 149), (8, 149), (9, 149)]  # RESULTS.md, §4.3


@pytest.mark.parametrize("exp, last", [("4.1", 49), ("4.3", 149)])   # 6 and 11 sensors
def test_a_replay_gives_the_committed_rows(exp, last):
    """The CSVs may come from another machine: the same numbers on any x86-64 CPU with AVX2 and
    FMA (RESULTS.md, "Same numbers on any machine, and where they are not")."""
    name = f"failing_{exp.replace('.', '')}.csv"
    with open(ROOT / "results" / "studies" / name, newline="") as f:
        committed = [row for row in csv.DictReader(f) if row["seed"] == "8"]
    got = failing.replay(exp, 8, last)
    assert [{k: str(v) for k, v in row.items()} for row in got] == committed, (
        f"seed 8's replay differs from results/studies/{name}")


@pytest.mark.parametrize("argv", [[], ["4.4"], ["4.1", "4.2"]])
def test_bad_arguments_are_refused_with_the_choices(argv):
    with pytest.raises(SystemExit, match="EXP is one of 4.1, 4.2, 4.3"):
        failing.main(argv)
