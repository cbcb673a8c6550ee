"""Evaluation on a Dask cluster (optional: requirements-dask.txt) gives the numbers of the
serial and multiprocessing paths. Runs against a local cluster on this machine."""
import csv

import pytest

import grasp
import runs

distributed = pytest.importorskip("dask.distributed")


def rows(folder):
    with open(folder / "stats.csv") as f:
        return [r[:-1] for r in csv.reader(f)]          # all but the seconds column


def test_a_run_on_a_local_dask_cluster_equals_the_serial_run(tmp_path):
    setup = grasp.Setup(exp="4.1", seed=11, generations=2, population=5, parents=1, trials=2,
                        test_trials=2, steps=800, remove_at=700)
    grasp.run_replication(setup, tmp_path / "serial", map, log=lambda *a: None)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with grasp.evaluator(1, cluster.scheduler_address) as dask_map:
            grasp.run_replication(setup, tmp_path / "dask", dask_map, log=lambda *a: None)
    assert rows(tmp_path / "dask") == rows(tmp_path / "serial")


def test_an_unreachable_scheduler_is_a_clear_error():
    with pytest.raises(runs.UsageError, match="cannot reach a Dask scheduler"):
        with grasp.evaluator(1, "tcp://127.0.0.1:1"):
            pass
