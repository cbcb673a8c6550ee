"""The evolved controllers the project ships (results/best-<exp>.npz) still grasp: each
reaches at least its recorded test success minus 10 points on the 100 test trials, so a
change to the physics that breaks grasping is caught."""
from functools import partial
from pathlib import Path

import numpy as np
import pytest

import grasp

SHIPPED = sorted((Path(__file__).resolve().parents[1] / "results").glob("best-*.npz"))


@pytest.mark.skipif(not SHIPPED, reason="no evolved controller shipped under results/ yet")
@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_controller_still_grasps(path):
    genome, saved = grasp.load_genome(path)
    setup = grasp.setup_from_dict(saved)
    with np.load(path) as f:
        recorded = float(f["test_success"])
    assert recorded > grasp.SHIP_MARGIN, "a controller this weak makes the check below vacuous"
    grasps = sum(map(partial(grasp.test_one, genome=genome, setup=setup), range(setup.test_trials)))
    success = 100.0 * grasps / setup.test_trials
    assert success >= recorded - grasp.SHIP_MARGIN, f"{path.name}: {success:.0f}% now, {recorded:.0f}% recorded"
