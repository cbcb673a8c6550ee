"""The evolved controllers the project ships (results/best-<exp>.npz) still grasp: each
reaches at least its recorded test success minus 10 points on the 100 test trials, and its
figure on 100 trials it was never chosen on (results/studies/fresh_trials.csv, drawn with
--test-seed 12345) minus 10 points, so a change to the physics that breaks grasping is
caught, and the fresh figure, not the best-of-many one, is what is guarded."""
import csv
from functools import partial
from pathlib import Path

import numpy as np
import pytest

import grasp
import figures
import runs

SHIPPED = sorted((Path(__file__).resolve().parents[1] / "results").glob("best-*.npz"))


@pytest.mark.skipif(not SHIPPED, reason="no evolved controller shipped under results/ yet")
@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_controller_still_grasps(path):
    genome, saved = runs.load_genome(path)
    setup = grasp.setup_from_dict(saved)
    with np.load(path) as f:
        recorded = float(f["test_success"])
    assert recorded > figures.SHIP_MARGIN, "a controller this weak makes the check below vacuous"
    grasps = sum(map(partial(grasp.test_one, genome=genome, setup=setup), range(setup.test_trials)))
    success = 100.0 * grasps / setup.test_trials
    assert success >= recorded - figures.SHIP_MARGIN, f"{path.name}: {success:.0f}% now, {recorded:.0f}% recorded"


FRESH = {row["exp"]: row for row in csv.DictReader(
    open(Path(__file__).resolve().parents[1] / "results" / "studies" / "fresh_trials.csv"))}


@pytest.mark.parametrize("exp", sorted(FRESH))
def test_shipped_controller_holds_fresh_trials_as_measured(exp):
    genome, saved = runs.load_genome(Path(__file__).resolve().parents[1] / "results" / f"best-{exp}.npz")
    setup = grasp.setup_from_dict(saved)
    measured = float(FRESH[exp]["seed_12345"])
    assert measured > figures.SHIP_MARGIN
    grasps = sum(map(partial(grasp.test_one, genome=genome, setup=setup, seed=12345), range(100)))
    assert grasps >= measured - figures.SHIP_MARGIN, f"{exp}: {grasps} of 100 fresh trials, {measured:.0f} measured"
