"""studies/failing.py: which replications it replays, and that a replay gives the committed rows."""
import csv
from pathlib import Path

import pytest

from studies import failing

ROOT = Path(__file__).resolve().parents[1]


def test_it_replays_the_41_replications_that_end_holding_nothing():
    assert failing.failing("4.1") == [(3, 49), (5, 49), (8, 49)]      # RESULTS.md, §4.1


def test_a_replay_gives_the_committed_rows():
    """The CSV was written on another machine: the same numbers on any x86-64 CPU with AVX2
    and FMA (RESULTS.md, "Same numbers on any machine, and where they are not")."""
    with open(ROOT / "results" / "studies" / "failing_41.csv", newline="") as f:
        committed = [row for row in csv.DictReader(f) if row["seed"] == "8"]
    got = failing.replay("4.1", 8, 49)
    assert [{k: str(v) for k, v in row.items()} for row in got] == committed, (
        "seed 8's replay differs from results/studies/failing_41.csv")


@pytest.mark.parametrize("argv", [[], ["4.3"], ["4.1", "4.2"]])
def test_bad_arguments_are_refused_with_the_choices(argv):
    with pytest.raises(SystemExit, match="EXP is one of 4.1, 4.2"):
        failing.main(argv)
