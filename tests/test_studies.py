"""The study scripts that re-measure old records do it in the world those records were made
in, and the one that measures ASSIGNMENTS.md's figures counts what a replay prints."""
import ast
import csv
import dataclasses
import re
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

import figures
import grasp
import runs
from studies import assignments, bar_contacts, bar_plans, cube_plans, plan_coverage, probe
from studies import read_counts
from world import Physics, Trial, World


def test_the_probe_changes_one_setting_at_a_time_in_the_engine_of_its_csv():
    """probe.csv was made before 2026-12-17, with 50 solver iterations for every setting; a
    setting left on today's engine would differ from "defaults" in two things, not one."""
    then = Physics(**probe.ENGINE_THEN)
    for name, physics in probe.SETTINGS.items():
        changed = {f.name for f in dataclasses.fields(Physics)
                   if getattr(physics, f.name) != getattr(then, f.name)}
        assert len(changed) == (0 if name == "defaults" else 1), f"{name!r} changes {sorted(changed)}"


def tiny_exercise_7(rows):
    assignments.exercise_7(rows, n_trials=4, controllers=assignments.BAR_CONTROLLERS[:1])


def test_rerunning_exercise_7_replaces_its_rows_keeps_the_others_and_counts_as_replay(
        tmp_path, monkeypatch):
    out = tmp_path / "assignments.csv"
    out.write_text(",".join(assignments.HEADER) + '\n2,"shipped 4.1, as evolved",100\n'
                   '7,an old row,0/1 0/0 0/0 0/0 0/0 0/0\n')
    monkeypatch.setattr(assignments, "OUT", out)
    monkeypatch.setitem(assignments.EXERCISES, "7", tiny_exercise_7)
    assignments.main(["7"])
    rows = list(csv.reader(out.open()))
    assert rows[:2] == [list(assignments.HEADER), ["2", "shipped 4.1, as evolved", "100"]]
    sevens = rows[2:]
    assert [r[0] for r in sevens] == ["7"] * 4 and "an old row" not in {r[1] for r in sevens}
    bands = [tuple(map(int, b.split("/"))) for b in sevens[0][2].split()]
    assert len(bands) == 6 and sum(total for _, total in bands) == 4
    printed = []                        # the same 4 test trials through --replay's code
    name, path = assignments.BAR_CONTROLLERS[0]
    figures.replay(assignments.ROOT / path, None, 4, False, log=printed.append)
    line = next(p for p in printed if p.startswith("grasped by the bar's yaw"))
    assert re.findall(r"(\d+)/(\d+)", line) == [(str(g), str(t)) for g, t in bands]


def test_exercise_8_moves_every_cube_and_counts_as_replay_does_unmoved():
    rows = []
    assignments.exercise_8(rows, n_trials=3, controllers=assignments.AREA_CONTROLLERS[:1])
    assert [r[1].split("moved ")[1] for r in rows] == [
        f"dx {dx:+} dz {dz:+}" for dx, dz in assignments.SHIFTS]
    name, path = assignments.AREA_CONTROLLERS[0]
    genome, saved = runs.load_genome(assignments.ROOT / path)
    setup = grasp.setup_from_dict(saved)
    assert rows[0][2] == sum(grasp.test_one(k, genome, setup, grasp.TEST_SEED) for k in range(3))
    assert all(0 <= r[2] <= 3 for r in rows)


def test_assignments_refuses_an_unknown_exercise_and_a_damaged_table(tmp_path, monkeypatch):
    with pytest.raises(SystemExit, match="no exercise 9 here; choose from 2 3 5 6 7 8 "):
        assignments.main(["9"])
    out = tmp_path / "assignments.csv"
    damaged = ",".join(assignments.HEADER) + "\n2,a row cut short\n"
    out.write_text(damaged)
    monkeypatch.setattr(assignments, "OUT", out)
    ran = []
    monkeypatch.setitem(assignments.EXERCISES, "7", ran.append)
    with pytest.raises(SystemExit, match="a row that is not exercise, what, value"):
        assignments.main(["7"])
    assert ran == [] and out.read_text() == damaged


def test_bar_contacts_measures_turns_the_short_way_and_points_along_the_bar():
    assert bar_contacts.turn(170.0, 10.0) == 20.0 and bar_contacts.turn(10.0, 170.0) == -20.0
    assert bar_contacts.turn(30.0, 100.0) == 70.0 and bar_contacts.turn(0.0, 90.0) == -90.0
    world = World(Physics())
    world.build(Trial("bar", (0.15, 0.15, 0.5), 150.0, 90.0))   # long side along +X
    x, y, z = world.client.getBasePositionAndOrientation(world.object)[0]
    ends = [bar_contacts.along_the_bar(world, (x + dx, y, z)) for dx in (0.25, -0.25, 0.0)]
    assert ends == pytest.approx([1.0, -1.0, 0.0], abs=1e-6)
    assert bar_contacts.along_the_bar(world, (x, y, z + 0.075)) == pytest.approx(0.0, abs=1e-6)


def test_bar_plans_moves_only_the_arm_and_its_recorded_plans_hold_their_bars():
    scripted = bar_plans.world.SCRIPTED_BAR_GRASP
    too_far = [[a + 500.0 for a in scripted[k][1][:6]] for k in bar_plans.MOVED]
    keyframes = bar_plans.plan(too_far)
    for (step, angles), (step0, angles0) in zip(keyframes, scripted):
        assert step == step0 and angles[6:] == tuple(float(a) for a in angles0[6:])  # fingers
        assert all(a <= hi for a, (_, hi) in zip(angles, bar_plans.world.JOINT_RANGES_DEG))
    assert keyframes[3][1][:6] == keyframes[2][1][:6]     # the arm waits while the hand closes
    rows = {float(r["yaw"]): r for r in csv.DictReader(open(bar_plans.OUT))}
    w = World(bar_plans.EXPERIMENT.physics())           # §4.2's world, base twist 210
    for yaw in (15.0, 45.0):            # the bands the evolved controllers miss (RESULTS.md, §4.2)
        assert int(rows[yaw]["held_after_evaluations"]) >= 0
        out = bar_plans.trial_of(ast.literal_eval(rows[yaw]["plan"]), w, yaw)
        assert out.gp("held") == 1 and out.height >= 0.25


def test_find_tries_each_start_in_turn_and_counts_every_evaluation_spent():
    calls = []

    def search_from(arm, seed):                 # holds only from start "b", its second search
        calls.append((arm, seed))
        if (arm, seed) == ("B", 4):
            return f"arm {arm}/{seed}", 0.0, 7
        return f"fail {seed}", 0.0, -1
    assert bar_plans.find(search_from, [("a", "A"), ("b", "B")], 3, 100) == ("arm B/4", 407, "b")
    assert calls == [("A", 0), ("A", 1), ("A", 2), ("B", 3), ("B", 4)]
    assert bar_plans.find(search_from, [("a", "A")], 2, 100) == ("fail 1", -1, None)


def test_cube_plans_recorded_plans_hold_their_cubes_in_the_43_world():
    rows = list(csv.DictReader(open(cube_plans.OUT)))
    assert {(float(r["x"]), float(r["z"])) for r in rows} == set(cube_plans.PLACES)
    held = [r for r in rows if int(r["held_after_evaluations"]) >= 0]
    assert held, "no plan held: the study's claim would rest on nothing"
    w = World(cube_plans.EXPERIMENT.physics())                  # base twist 195
    for r in (held[0], held[-1]):
        out = cube_plans.trial_of(ast.literal_eval(r["plan"]), w, float(r["x"]), float(r["z"]))
        assert out.gp("held") == 1


def test_plan_coverage_records_what_a_replay_of_each_plan_does(tmp_path):
    rows = list(csv.DictReader(open(plan_coverage.OUT)))
    plans = plan_coverage.read_plans()
    found = [r for r in rows if r["searched"] == "0"]
    assert len(found) == len(plans) * len(plan_coverage.YAWS)
    held = plan_coverage.held_yaws([dict(plan_for_yaw=float(r["plan_for_yaw"]), searched=0,
                                         yaw=float(r["yaw"]), held=int(r["held"]))
                                    for r in found])
    # one held and one missed bar of the plan that holds most (RESULTS.md, §4.2), replayed
    widest = max(held, key=lambda p: len(held[p]))[0]
    yes, no = min(held[widest, 0]), min(set(plan_coverage.YAWS) - held[widest, 0])
    replayed = plan_coverage.coverage({widest: plans[widest]}, [yes, no])
    assert [r["held"] for r in replayed] == [1, 0]
    damaged = tmp_path / "bar_plans.csv"
    damaged.write_text("yaw,held_after_evaluations\n0.0,1\n")
    with pytest.raises(SystemExit, match="not bar_plans.py's table"):
        plan_coverage.read_plans(damaged)


@pytest.mark.parametrize("script", sorted(
    p.name for p in (Path(__file__).resolve().parents[1] / "studies").glob("*.py")
    if "no_arguments(__doc__)" in p.read_text()))
def test_a_study_that_takes_no_arguments_explains_itself_and_refuses_one(script):
    """--help prints the docstring and a stray argument is refused, both before any work (a
    study may run for many minutes and rewrite its committed CSV)."""
    path = Path(__file__).resolve().parents[1] / "studies" / script
    run = lambda *args: subprocess.run([sys.executable, str(path), *args], capture_output=True,
                                       text=True, timeout=120)
    helped, refused = run("--help"), run("--seeds", "3")
    assert helped.returncode == 0 and ast.get_docstring(ast.parse(path.read_text())) in helped.stdout
    assert refused.returncode == 1 and "takes no arguments (got --seeds 3)" in refused.stderr


def test_band_mutants_picks_missed_bars_inside_the_band_and_held_ones_outside(monkeypatch):
    from studies import band_mutants
    setup = types.SimpleNamespace(test_trials=100)      # all bar_sets reads of a Setup
    low, high = band_mutants.CONTROLLERS[-1][2]          # the shipped controller's 0-30
    # a parent that holds every third bar, wherever it lies
    monkeypatch.setattr(band_mutants, "held", lambda s, g, trials, w: [
        round(t.density * 1000) % 3 == 0 for t in trials])
    inside, outside = band_mutants.bar_sets(setup, None, None, (low, high))
    assert len(inside) == len(outside) == band_mutants.BARS
    assert all(low <= t.yaw_deg < high and round(t.density * 1000) % 3 for t in inside)
    assert all(not low <= t.yaw_deg < high and round(t.density * 1000) % 3 == 0 for t in outside)


def test_band_mutants_says_what_it_takes():
    from studies import band_mutants
    with pytest.raises(SystemExit, match="expected nothing or 'fresh', got --seed 3"):
        band_mutants.main(["--seed", "3"])


def test_edge_mutants_picks_missed_cubes_at_each_x_edge_and_held_ones_in_the_middle(monkeypatch):
    from studies import edge_mutants
    setup = types.SimpleNamespace(test_trials=100)      # all cube_sets reads of a Setup
    # a parent that holds every third cube, wherever it lies
    monkeypatch.setattr(edge_mutants, "held", lambda s, g, trials, w: [
        round(t.density * 1000) % 3 == 0 for t in trials])
    sets = edge_mutants.cube_sets(setup, None, None)
    assert [len(cubes) for cubes in sets.values()] == [edge_mutants.CUBES] * 3
    assert all(t.x < 0.875 and round(t.density * 1000) % 3 for t in sets["near"])
    assert all(t.x >= 1.125 and round(t.density * 1000) % 3 for t in sets["far"])
    assert all(0.875 <= t.x < 1.125 and round(t.density * 1000) % 3 == 0 for t in sets["middle"])


def test_edge_mutants_runs_children_holding_two_edge_cubes_then_confirms_the_best_three():
    from studies import edge_mutants
    row = lambda name, child, near, far: dict(controller=name, child=str(child),
                                              near_missed_held=str(near), far_missed_held=str(far))
    measured = [row("a", -1, 0, 0), row("a", 0, 1, 0), row("a", 1, 1, 1), row("a", 2, 0, 3),
                row("b", 0, 5, 5)]
    assert edge_mutants.chosen(measured, "a") == [-1, 1, 2]
    fresh = [dict(controller="a", child=str(k), held_of_100=str(n))
             for k, n in ((-1, 90), (3, 40), (5, 45), (8, 40), (9, 41), (12, 30))]
    assert edge_mutants.best_children(fresh, "a") == [5, 9, 3]    # the parent is not a child
    path = np.array([(0.7, -0.6), (0.8, -0.39), (0.9, -0.1), (1.0, 0.21), (1.1, 0.6)])
    assert edge_mutants.crossings(path) == [0.8, 0.9, 0.9, 1.0, 1.0]    # the nearest point's x
    with pytest.raises(SystemExit, match="expected nothing, 'fresh', 'confirm' or 'paths', got 7"):
        edge_mutants.main(["7"])


def test_the_mutant_studies_refuse_a_missing_or_edited_table_before_any_work(tmp_path, monkeypatch):
    from studies import band_mutants, edge_mutants
    # the committed tables are what the readers ask for
    for table, columns, children in ((band_mutants.OUT, band_mutants.COLUMNS, 101 * 3),
                                     (edge_mutants.OUT, edge_mutants.COLUMNS, 101 * 2),
                                     (edge_mutants.FRESH, edge_mutants.FRESH_COLUMNS, 46),
                                     (edge_mutants.CONFIRM, edge_mutants.CONFIRM_COLUMNS, 8)):
        assert len(read_counts(table, columns, ["child"], "it")) == children
    monkeypatch.setattr(edge_mutants, "OUT", tmp_path / "edge_mutants.csv")
    with pytest.raises(SystemExit, match="edge_mutants.csv is missing: run python studies/edge"):
        edge_mutants.fresh_part()
    edge_mutants.OUT.write_text(",".join(edge_mutants.COLUMNS[:-1]) + "\n")
    with pytest.raises(SystemExit, match="columns .* expected .*middle_kept.*run python studies/ed"):
        edge_mutants.fresh_part()
    edge_mutants.OUT.write_text(",".join(edge_mutants.COLUMNS) + '\n"seed 2, gen 53",-1,0,0,0,10\n'
                                '"seed 2, gen 53",0,10,one,0,0\n')
    with pytest.raises(SystemExit, match="line 3: near_missed_held is 'one', not a whole number"):
        edge_mutants.fresh_part()
    monkeypatch.setattr(band_mutants, "OUT", tmp_path / "band_mutants.csv")
    band_mutants.OUT.write_text(",".join(band_mutants.COLUMNS) + '\n"seed 3, gen 83",-1,0,0,10\n'
                                '"seed 3, gen 83",0,9,,10\n')
    with pytest.raises(SystemExit, match="line 3: missed_band_held is '', not a whole number"):
        band_mutants.fresh_part()


def test_sweep_measures_each_cube_from_the_nearest_point_of_the_path_in_bands():
    from studies import sweep
    path = np.array([(0.8, -0.5), (0.8, 0.0), (1.0, 0.5)])
    assert sweep.distance(path, 0.9, 0.0) == pytest.approx(0.1)
    assert sweep.distance(path, 1.0, 0.6) == pytest.approx(0.1)
    # 0.1 lies in the second band (a band holds its lower edge), 0.35 and 2 in the last
    assert sweep.counts([0.05, 0.1, 0.15, 0.35, 2.0], [1, 0, 1, 1, 0]) == [
        [1, 1], [1, 2], [0, 0], [1, 2]]
    assert sweep.band_names() == ["0.0-0.1 m", "0.1-0.2 m", "0.2-0.3 m", ">= 0.3 m"]
    assert sweep.crossing(path) == 0.8 and sweep.crossing(path, 0.45) == 1.0
    assert sweep.in_area(path) and not sweep.in_area(path - (0.3, 0.0))


def test_sweep_draws_one_panel_a_genome(tmp_path):
    from studies import sweep
    path = np.array([(0.6, -0.6), (0.9, 0.0), (1.0, 0.6)])
    panels = [(f"results/4.3/seed-{s}/genomes/gen-0001.npz", path, [(0.8, 0.0, 1), (1.2, 0.4, 0)])
              for s in (1, 2)]
    assert sweep.draw(panels, tmp_path / "sweep.png").stat().st_size > 5000
    assert sweep.label("results/4.3/seed-2/genomes/gen-0053.npz") == "seed 2, gen 53"
    assert sweep.label("results/variants/solver-iterations-50/4.3/seed-2/genomes/gen-0050.npz") == (
        "solver-iterations-50, seed 2, gen 50")


def test_sweep_refuses_a_damaged_regions_table_before_any_work(tmp_path, monkeypatch):
    from studies import regions, sweep
    table = tmp_path / "regions.csv"
    table.write_text(",".join(regions.COLUMNS) + "\nresults/best-4.3.npz,2004,0,1.0,0.0,yes\n")
    monkeypatch.setattr(sweep, "REGIONS", table)
    monkeypatch.setattr(sys, "argv", ["studies/sweep.py"])
    with pytest.raises(SystemExit, match="line 2: held is 'yes', not a whole number; run python "
                                         "studies/regions.py FILE again"):
        sweep.main()


def test_misses_sorts_each_trial_by_how_it_ended():
    from studies import misses
    end = lambda **kw: misses.ending(grasp.Outcome(**{"grasped": 0, "touches": 0, "height": 0.1,
                                                      **kw}), remove_at=700)
    assert end(first_touch=-1) == "not touched"
    assert end(first_touch=700, grasped=1, held=True) == "not touched"   # met only in its fall
    assert end(first_touch=699) == "not grasped"
    assert end(first_touch=10, grasped=1, held=False) == "not held"
    assert end(first_touch=10, grasped=1, held=True) == "held"
    path = np.array([(0.8, -0.5), (0.8, 0.0), (1.0, 0.5)])
    assert misses.nearest(path, 0.9, 0.1)[0] == 0.8 and misses.nearest(path, 1.2, 0.6)[0] == 1.0


def test_misses_summary_counts_the_strip_by_side_and_the_cubes_rise():
    from studies import misses
    row = dict(band="0.0-0.1 m", beyond=1, first_touch=100, last_touch=400,
               first_contact="tip finger 2", touched_when_the_plane_went=0, rose=0.02,
               moved=0.5, palm_to_cube=0.2, ending="not grasped")
    rows = [row, {**row, "beyond": 0, "rose": 0.1, "moved": 0.7, "palm_to_cube": 0.3},
            {**row, "rose": 0.4, "last_touch": 699, "touched_when_the_plane_went": 1,
             "palm_to_cube": 0.1, "ending": "held"},
            {**row, "band": ">= 0.3 m", "first_touch": -1, "palm_to_cube": float("nan"),
             "ending": "not touched"},
            {**row, "band": ">= 0.3 m", "palm_to_cube": 0.5}]
    lines = misses.summary("results/4.3/seed-2/genomes/gen-0053.npz", rows)
    assert lines[0] == ("seed 2, gen 53: within 0.3 m of its path, 3 cubes: not touched 0, "
                        "not grasped 2, not held 0, held 1")
    assert lines[1].endswith("2 cubes: not touched 0, not grasped 1, not held 0, held 1")
    assert lines[3].endswith("2 cubes: not touched 1, not grasped 1, not held 0, held 0")
    assert lines[4].endswith("0.0-0.1 m 1/2, 0/1, 0.1-0.2 m 0/0, 0/0, 0.2-0.3 m 0/0, 0/0")
    assert lines[5].endswith("first met it: tip finger 2 1/3")
    assert "rose 0.06 m, moved 0.60 m; touched when the plane went: 0" in lines[6]
    assert lines[7].split() == "rose < 0.05 m: 1, 0.05-0.15 m: 1, >= 0.15 m: 0".split()
    assert "touched from step 100 to 699" in lines[8]
    assert lines[9].endswith("first met it, medians: 0.0-0.1 m 0.20 m, >= 0.3 m 0.50 m")


def test_misses_replays_a_cube_as_regions_recorded_it_and_refuses_one_it_does_not():
    from studies import misses
    name = "results/4.3/seed-2/genomes/gen-0053.npz"
    recorded = [r for r in read_counts(misses.REGIONS, misses.COLUMNS, ["held"], "regions")
                if r["genome"] == name and r["test_seed"] == "2004"][:2]
    assert [r["held"] for r in recorded] == ["0", "1"]
    rows = misses.replay(name, recorded)
    assert [r["ending"] for r in rows][1] == "held" and rows[0]["ending"] != "held"
    assert rows[1]["touched_when_the_plane_went"] == 1 and rows[1]["rose"] >= 0.15
    assert set(rows[1]["first_contact"].split("+")) <= set(figures.CONTACT_NAMES[11])
    assert 0.0 < rows[1]["palm_to_cube"] < 1.0      # the fingers reach a cube from the palm
    with pytest.raises(SystemExit, match="test seed 2004 trial 1: held 0 in regions.csv but "
                                         "'held' now; run python studies/regions.py"):
        misses.replay(name, [{**recorded[1], "held": "0"}])


def test_misses_compares_with_where_the_shipped_41_controller_first_meets_its_objects(
        monkeypatch):
    from studies import misses
    drawn = grasp.test_trials
    monkeypatch.setattr(misses.grasp, "test_trials", lambda exp, n, *a: drawn(exp, n, *a)[:3])
    line = misses.first_met_41()
    assert line.startswith("results/best-4.1.npz, held by where a finger first met the object: ")
    counts = [where.rsplit(" ", 1)[1].split("/") for where in line.split(": ", 1)[1].split(", ")]
    assert sum(int(n) for _, n in counts) == 3
    genome, saved = runs.load_genome(misses.ROOT / misses.SHIPPED_41)
    setup = grasp.setup_from_dict(saved)         # the same three trials, held as the test counts
    assert sum(int(held) for held, _ in counts) == sum(grasp.test_one(k, genome, setup)
                                                       for k in range(3))


def test_misses_refuses_a_damaged_regions_table_before_any_work(tmp_path, monkeypatch):
    from studies import misses, regions
    table = tmp_path / "regions.csv"
    table.write_text(",".join(regions.COLUMNS) + "\nresults/best-4.3.npz,2004,x,1.0,0.0,1\n")
    monkeypatch.setattr(misses, "REGIONS", table)
    monkeypatch.setattr(misses, "replay", lambda *a: pytest.fail("replayed"))
    monkeypatch.setattr(sys, "argv", ["studies/misses.py"])
    with pytest.raises(SystemExit, match="line 2: trial is 'x', not a whole number"):
        misses.main()


def test_fresh_trials_explains_itself_and_refuses_a_damaged_table_before_any_work(
        tmp_path, monkeypatch, capsys):
    from studies import fresh_trials
    fresh_trials.main(["--help"])
    assert "python studies/fresh_trials.py 4.1" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="unknown experiment 4.9: expected any of 4.1, 4.2, 4.3"):
        fresh_trials.main(["4.9"])
    table = tmp_path / "fresh_trials.csv"
    damaged = "experiment,fixed_test_set\n4.1,100\n"
    table.write_text(damaged)
    monkeypatch.setattr(fresh_trials, "CSV", table)
    monkeypatch.setattr(fresh_trials, "ROOT", tmp_path)
    monkeypatch.setattr(fresh_trials.runs, "load_genome", lambda path: pytest.fail("measured"))
    with pytest.raises(SystemExit, match=r"columns \['experiment', 'fixed_test_set'\], expected"):
        fresh_trials.main(["4.2"])
    assert table.read_text() == damaged


def test_regions_counts_each_trial_in_one_band_of_each_axis_edges_included():
    from studies import regions
    rows = [{"x": 0.75, "z": -0.5, "held": 1}, {"x": 0.875, "z": 0.0, "held": 0},
            {"x": 1.1249, "z": 0.25, "held": 1}, {"x": 1.25, "z": 0.5, "held": 1}]
    xs = regions.band_counts(rows, "x", regions.X_BANDS)
    zs = regions.band_counts(rows, "z", regions.Z_BANDS)
    assert list(xs.values()) == [(1, 1), (1, 2), (1, 1)]
    assert list(zs.values()) == [(1, 1), (0, 1), (2, 2)]
    assert regions.centre_counts(rows) == (0, 1)


def test_regions_refuses_a_missing_file_another_experiment_and_a_damaged_table(
        tmp_path, monkeypatch):
    from studies import regions
    with pytest.raises(SystemExit, match="no such genome file"):
        regions.main([str(tmp_path / "gone.npz")])
    with pytest.raises(SystemExit, match="expected one genome file, got 2 arguments"):
        regions.main(["a.npz", "b.npz"])
    shipped = Path(__file__).resolve().parents[1] / "results" / "best-4.1.npz"
    with pytest.raises(SystemExit, match="is a §4.1 genome; the bands are §4.3's area"):
        regions.main([str(shipped)])
    table = tmp_path / "regions.csv"
    monkeypatch.setattr(regions, "CSV", table)
    monkeypatch.setattr(regions, "ROOT", tmp_path)
    table.write_text("genome,x,held\na.npz,1.0,1\n")
    with pytest.raises(SystemExit, match=r"columns \['genome', 'x', 'held'\], expected"):
        regions.kept_rows("b.npz")
    table.write_text(",".join(regions.COLUMNS) + "\na.npz,2004,0,1.0,0.0,1\nb.npz,2004,0,1.0,0.0,0\n")
    assert [row["genome"] for row in regions.kept_rows("b.npz")] == ["a.npz"]


def test_first_grasps_finds_each_grasp_after_none_and_runs_it_again(tmp_path, monkeypatch):
    from studies import first_grasps
    folder = tmp_path / "results" / "4.1" / "seed-4"
    folder.mkdir(parents=True)
    rows = [",".join(runs.STATS_HEADER)]
    rows += [f"{g},{10000 * k},0,{k},0.0,60" for g, k in enumerate([1, 0, 0, 2, 3, 0, 1])]
    (folder / "stats.csv").write_text("\n".join(rows) + "\n")
    monkeypatch.setattr(first_grasps, "ROOT", tmp_path)
    assert [g for _, g, _ in first_grasps.first_grasps("4.1")] == [0, 3, 6]
    monkeypatch.undo()
    monkeypatch.setattr(first_grasps, "MUTANTS", 2)
    event = first_grasps.first_grasps("4.1")[0]          # seed 1's generation 5, as recorded
    row = first_grasps.measure(event)
    assert (row["seed"], row["generation"]) == (1, 5)
    assert row["grasps_today"] == row["recorded_grasps"] > 0
    assert row["next_best_grasps"] == int(event[2][6][3]) and row["mutants"] == 2
    assert 0 <= row["children_keeping_all"] <= row["children_keeping_one"] <= 2
    lost = dict(row, grasps_today=1, next_best_grasps=0, parent_on_next_trials=1,
                children_keeping_one=1)
    lines = first_grasps.report([row, lost]).splitlines()
    assert lines[3].startswith("all: 2 first grasps") and "of its 2 children" in lines[3]
    assert lines[-1].startswith("1-2 trials, lost next: 1 first grasps") and "held one of the " \
        "next generation's trials in 1 of 1 (100%)" in lines[-1] and "a mean 50%" in lines[-1]
