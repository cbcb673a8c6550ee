"""studies/screening.py: the order it runs the screening in, and the table it reports."""
import subprocess
import sys
from pathlib import Path

import pytest

import runs
from studies import screening

ROOT = Path(__file__).resolve().parents[1]


def write_stats(out, name, seed, tests, grasps, seconds=60.0):
    folder = out / screening.CANDIDATES[name][0] / "4.1" / f"seed-{seed}"
    folder.mkdir(parents=True, exist_ok=True)
    rows = [",".join(runs.STATS_HEADER)]
    rows += [f"{g},{10000 * k},0,{k},{t},{seconds}" for g, (t, k) in enumerate(zip(tests, grasps))]
    (folder / "stats.csv").write_text("\n".join(rows) + "\n")


def test_runs_go_seed_by_seed_every_candidate_in_turn(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    write_stats(tmp_path, "a", 1, [0.0] * 20, [0] * 20)           # finished
    write_stats(tmp_path, "b", 1, [0.0] * 7, [0] * 7)             # under way
    assert screening.queue()[:5] == [("b", 1), ("c", 1), ("d", 1), ("e", 1), ("a", 2)]
    assert len(screening.queue()) == 10 * len(screening.CANDIDATES) - 1
    command = screening.command("c", 3)
    assert command[command.index("--seed") + 1] == "3" and "steps" in command
    out = Path(command[command.index("--out") + 1])
    assert out == tmp_path / "screening" / "draw-individual-nc-steps"


def test_the_table_gives_first_grasp_final_success_and_totals(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    write_stats(tmp_path, "a", 1, [0.0] * 19 + [40.0], [0] * 3 + [2] * 17)
    write_stats(tmp_path, "a", 2, [0.0] * 19 + [5.0], [0] * 20)
    write_stats(tmp_path, "b", 1, [12.0] * 4, [0, 1, 0, 1])
    lines = screening.table().splitlines()
    seed1 = lines[2].split(" | ")
    assert seed1[1] == "first grasp gen 3; **40%** at gen 19"
    assert seed1[2] == "first grasp gen 1; 12% at gen 3 (4 of 20 run)"
    assert lines[3].split(" | ")[1] == "no grasp; **5%** at gen 19"
    totals = lines[-1].split(" | ")
    assert totals[1] == "1 of 2 at >= 10%; mean 22.5%"
    assert totals[2] == "no seed finished"


def test_a_run_continued_past_generation_20_is_judged_at_generation_20(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    tests = [0.0] * 19 + [5.0] + [80.0] * 30          # the §4.1 rerun took it on to 50
    write_stats(tmp_path, "a", 1, tests, [0] * 19 + [1] * 31)
    assert screening.row("a", 1) == (19, 5.0, 20)
    assert screening.finals("a") == [5.0]
    assert screening.table().splitlines()[2].split(" | ")[1] == "first grasp gen 19; **5%** at gen 19"


def test_a_candidate_is_adopted_only_by_the_issues_rule(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    monkeypatch.setattr(screening, "SEEDS", range(1, 11))
    assert screening.decision() == ("no decision yet: seeds still to finish "
                                    + ", ".join(f"({n}) 10" for n in screening.CANDIDATES))
    finals = {"a": [50.0] * 6 + [0.0] * 4,            # the baseline: mean 30%
              "b": [60.0] * 7 + [0.0] * 3,            # 7 of 10 grasp: not enough
              "c": [40.0] * 8 + [5.0] * 2,            # 8 of 10, mean 33%: adopted
              "d": [35.0] * 8 + [0.0] * 2,            # 8 of 10, but mean 28%: below (a)
              "e": [20.0] * 9 + [0.0]}                # 9 of 10, but mean 18%: below (a)
    for name, tests in finals.items():
        for seed, test in enumerate(tests, 1):
            write_stats(tmp_path, name, seed, [0.0] * 19 + [test], [0] * 20)
    assert screening.decision() == ("adopt (c) (b) with NC counted per step: mean 33.0% "
                                    "against 30.0%")
    write_stats(tmp_path, "c", 1, [0.0] * 20, [0] * 20)          # now 7 of 10
    assert screening.decision().startswith("no candidate wins")


def test_a_failed_run_stops_the_screening_and_the_other_run_with_it(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    scripts = {("a", 1): "import sys; sys.exit(3)",             # fails at once
               ("b", 1): "import time; time.sleep(120)"}        # would go on
    monkeypatch.setattr(screening, "queue", lambda: list(scripts))
    monkeypatch.setattr(screening, "command", lambda name, seed: [sys.executable, "-c",
                                                                   scripts[(name, seed)]])
    started = []
    popen = screening.subprocess.Popen
    monkeypatch.setattr(screening.subprocess, "Popen",
                        lambda *a, **k: started.append(popen(*a, **k)) or started[-1])
    with pytest.raises(SystemExit, match=r"\(a\) seed 1 stopped with exit code 3"):
        screening.run(2)
    assert len(started) == 2 and all(p.poll() is not None for p in started)


def test_a_damaged_record_is_named_not_a_traceback(tmp_path):
    folder = tmp_path / "results" / "4.1" / "seed-1"        # (a), the baseline
    folder.mkdir(parents=True)
    (folder / "stats.csv").write_text(",".join(runs.STATS_HEADER) + "\n1,abc,,,\n")
    (tmp_path / "studies").mkdir()
    (tmp_path / "studies" / "screening.py").write_text((ROOT / "studies" / "screening.py").read_text())
    for name in runs.SOURCES + ("runs.py",):
        (tmp_path / name).write_bytes((ROOT / name).read_bytes())
    proc = subprocess.run([sys.executable, str(tmp_path / "studies" / "screening.py")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "stats.csv" in proc.stderr and "line 2" in proc.stderr, proc.stderr
    bad = subprocess.run([sys.executable, str(ROOT / "studies" / "screening.py"), "--parallel",
                          "0"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "at least 1" in bad.stderr


def test_a_candidate_the_rule_can_no_longer_adopt_is_dropped(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    for seed in (1, 2):                                   # two failures: 8 of 10 still possible
        write_stats(tmp_path, "c", seed, [5.0] * 20, [0] * 20)
        write_stats(tmp_path, "a", seed, [5.0] * 20, [0] * 20)
    write_stats(tmp_path, "c", 3, [9.0] * 19, [0] * 19)   # unfinished: not a failure yet
    assert not screening.dropped("c") and ("c", 3) in screening.queue()
    write_stats(tmp_path, "c", 3, [9.0] * 20, [0] * 20)   # the third failure
    write_stats(tmp_path, "a", 3, [9.0] * 20, [0] * 20)
    assert screening.dropped("c") and not screening.dropped("a")     # the baseline stays
    assert [job for job in screening.queue() if job[0] == "c"] == []
    assert ("a", 4) in screening.queue() and ("b", 1) in screening.queue()
    assert "dropped" in screening.table().splitlines()[-1].split(" | ")[3]
    assert screening.decision().startswith("no decision yet")
    for name in ("b", "d", "e"):
        for seed in (1, 2, 3):
            write_stats(tmp_path, name, seed, [0.0] * 20, [0] * 20)
    assert screening.queue() == []                        # only the baseline is left: decided
    assert screening.decision().startswith("no candidate wins")


def test_when_none_wins_the_one_that_wins_most_comparisons_is_kept(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    assert screening.best() == "no seed that every candidate finished, so no best yet"
    finals = {"a": [40.0, 0.0, 5.0, 90.0],      # 1 of 3 (seed 4 is (a)'s alone: not compared)
              "b": [60.0, 0.0, 0.0],            # 1 of 3 grasps, though its mean is the highest
              "c": [20.0, 10.0, 0.0],           # 2 of 3, mean 10%
              "d": [30.0, 0.0, 10.0],           # 2 of 3, mean 13.3%: the best
              "e": [0.0, 0.0, 0.0]}             # 0 of 3
    for name, tests in finals.items():
        for seed, test in enumerate(tests, 1):
            write_stats(tmp_path, name, seed, [0.0] * 19 + [test], [0] * 20)
    write_stats(tmp_path, "b", 4, [50.0] * 12, [0] * 12)          # unfinished: not compared
    assert screening.best() == (
        "keep the best, (d) (b) with NC counting touches 0.1 s apart, which wins against 4 of "
        "the 4 others ((a) 1, (b) 2, (c) 3, (e) 0), each two compared on the seeds both "
        "finished: (a) against (d) on seeds 1, 2, 3: (a) 1 of 3 at >= 10%, mean 15.0%, (d) 2 of "
        "3 at >= 10%, mean 13.3%; (b) against (d) on seeds 1, 2, 3: (b) 1 of 3 at >= 10%, mean "
        "20.0%, (d) 2 of 3 at >= 10%, mean 13.3%; (c) against (d) on seeds 1, 2, 3: (c) 2 of 3 "
        "at >= 10%, mean 10.0%, (d) 2 of 3 at >= 10%, mean 13.3%; (d) against (e) on seeds 1, "
        "2, 3: (d) 2 of 3 at >= 10%, mean 13.3%, (e) 0 of 3 at >= 10%, mean 0.0%")
    write_stats(tmp_path, "a", 2, [0.0] * 19 + [10.0], [0] * 20)   # 2 of 3, mean 18.3%: kept
    assert screening.best().startswith("keep the best, (a) ")
    for name in ("b", "c", "d"):                          # all but the baseline dropped
        write_stats(tmp_path, name, 4, [0.0] * 20, [0] * 20)
        write_stats(tmp_path, name, 5, [0.0] * 20, [0] * 20)
    assert screening.decision().endswith(screening.best())


def test_two_candidates_are_compared_on_all_the_seeds_both_ran(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    finals = {"a": [40.0, 0.0, 30.0, 20.0, 15.0],     # on seeds 1-3: 2 of 3, as (c)
              "b": [0.0, 0.0, 50.0],                  # 1 of 3
              "c": [90.0, 0.0, 80.0, 0.0, 0.0],       # its mean leads on 1-3, not on 1-5
              "d": [0.0, 20.0, 0.0],
              "e": [0.0, 0.0, 0.0]}
    for name, tests in finals.items():
        for seed, test in enumerate(tests, 1):
            write_stats(tmp_path, name, seed, [0.0] * 19 + [test], [0] * 20)
    said = screening.best()
    assert said.startswith("keep the best, (a) ")
    assert ("(a) against (c) on seeds 1, 2, 3, 4, 5: (a) 4 of 5 at >= 10%, mean 21.0%, "
            "(c) 2 of 5 at >= 10%, mean 34.0%") in said


def test_the_best_of_seeds_all_ran_meets_the_others_on_their_further_seeds(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    monkeypatch.setattr(screening, "CANDIDATES", {n: screening.CANDIDATES[n] for n in "ace"})
    finals = {"a": [0.0, 0.0, 0.0] + [30.0] * 7,      # 7 of 10, none on seeds 1-3
              "c": [0.0] * 5,                         # seeds 1-5 only: 0 of 5
              "e": [10.0] * 3 + [0.0] * 7}            # leads on 1-3, the seeds all finished
    for name, tests in finals.items():
        for seed, test in enumerate(tests, 1):
            write_stats(tmp_path, name, seed, [0.0] * 19 + [test], [0] * 20)
    said = screening.best()
    assert said.startswith("keep the best, (a) one shared draw a generation (the baseline), "
                           "which wins against 2 of the 2 others ((c) 0, (e) 1)")
    assert said.endswith("(a) against (e) on seeds 1, 2, 3, 4, 5, 6, 7, 8, 9, 10: (a) 7 of 10 "
                         "at >= 10%, mean 21.0%, (e) 3 of 10 at >= 10%, mean 3.0%")


def test_a_run_of_a_dropped_candidate_is_stopped(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    jobs = [("c", 3)]
    monkeypatch.setattr(screening, "queue", lambda: list(jobs))
    monkeypatch.setattr(screening, "command", lambda name, seed: [
        sys.executable, "-c", "import time; time.sleep(120)"])
    started = []
    popen = screening.subprocess.Popen
    monkeypatch.setattr(screening.subprocess, "Popen",
                        lambda *a, **k: started.append(popen(*a, **k)) or started[-1])
    sleep = screening.time.sleep
    monkeypatch.setattr(screening.time, "sleep", lambda s: jobs.clear() or sleep(0.1))
    screening.run(2)                                      # (c) drops out once it has started
    assert len(started) == 1 and started[0].returncode is not None


def test_what_is_left_is_timed_at_the_pace_so_far(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    assert screening.left() == f"left: {10 * len(screening.CANDIDATES)} runs"
    write_stats(tmp_path, "a", 1, [0.0] * 20, [0] * 20)         # 60 s a generation
    write_stats(tmp_path, "b", 1, [0.0] * 5, [0] * 5)
    runs_left = 10 * len(screening.CANDIDATES) - 1
    generations = runs_left * 20 - 5
    assert screening.left(2) == (f"left: {runs_left} runs, {generations} generations; at 60 s "
                                 f"a generation (the mean so far), about "
                                 f"{generations * 60 / 2 / 3600:.0f} h with 2 at a time")


def test_what_is_left_is_timed_at_the_pace_of_what_is_left(tmp_path, monkeypatch):
    monkeypatch.setattr(screening, "OUT", tmp_path)
    for seed in range(1, 11):                                    # (a), 60 s a generation: done
        write_stats(tmp_path, "a", seed, [0.0] * 20, [0] * 20)
    monkeypatch.setattr(screening, "CANDIDATES", {n: screening.CANDIDATES[n] for n in "ab"})
    write_stats(tmp_path, "b", 1, [0.0] * 20, [0] * 20, seconds=120.0)
    assert screening.left(1) == (f"left: 9 runs, 180 generations; at 120 s a generation "
                                 f"(the mean so far), about 6 h with 1 at a time")
