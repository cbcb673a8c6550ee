"""A6: by default one draw of trials a generation for every individual (the screening kept
it); as an option each individual meets trials of its own ("randomly chosen in each trial",
§4.1), drawn from (seed, generation, its index) and nothing else, or one draw for the whole
run; the test trials are fixed, and --test-seed draws others."""
import dataclasses

import grasp

SETUP = grasp.Setup(exp="4.1", seed=7, generations=1, population=10, parents=2, trials=20,
                    test_trials=100, steps=800, remove_at=700)


def test_individuals_meet_trials_of_their_own_the_same_every_time():
    own = dataclasses.replace(SETUP, draw="individual")
    a = grasp.training_trials(own, 3, 0)
    assert a == grasp.training_trials(own, 3, 0)                 # a pure function of the key
    assert a != grasp.training_trials(own, 3, 1)                 # another individual
    assert a != grasp.training_trials(own, 4, 0)                 # another generation
    assert a != grasp.training_trials(dataclasses.replace(own, seed=8), 3, 0)
    shapes = [t.shape for t in a]
    assert shapes.count("cube") == shapes.count("sphere") == 10  # §4.1: 10 + 10 of 20


def test_the_shared_draw_gives_every_individual_the_same_trials():
    shared = SETUP                                               # the default
    assert grasp.training_trials(shared, 3, 0) == grasp.training_trials(shared, 3, 9)
    assert grasp.training_trials(shared, 3, 0) != grasp.training_trials(shared, 4, 0)


def test_the_test_trials_are_fixed_and_a_test_seed_draws_others():
    assert grasp.test_trials("4.1", 100) == grasp.test_trials("4.1", 100, grasp.TEST_SEED)
    fresh = grasp.test_trials("4.1", 100, 12345)
    assert fresh != grasp.test_trials("4.1", 100) and len(fresh) == 100


def test_records_from_before_the_draw_read_as_shared():
    import runs
    old = runs.setup_dict(SETUP)
    del old["draw"]
    assert grasp.setup_from_dict(old).draw == "shared"


def test_trials_of_their_own_give_the_same_run_with_1_and_2_workers(tmp_path):
    """The draw that depends on an individual's index must not depend on which worker
    evaluates it (the defaults' runs test the shared draw)."""
    import csv
    own = grasp.Setup(exp="4.1", seed=5, generations=2, population=5, parents=1, trials=2,
                      test_trials=2, steps=800, remove_at=700, draw="individual")
    rows = {}
    for workers in (1, 2):
        with grasp.evaluator(workers) as evaluate:
            grasp.run_replication(own, tmp_path / str(workers), evaluate, log=lambda *a: None)
        with open(tmp_path / str(workers) / "stats.csv") as f:
            rows[workers] = [r[:-1] for r in csv.reader(f)]         # all but the seconds
    assert len(rows[1]) == 3 and rows[1] == rows[2]


def test_the_fixed_draw_gives_every_generation_the_same_trials():
    fixed = dataclasses.replace(SETUP, draw="fixed")
    a = grasp.training_trials(fixed, 0, 0)
    assert a == grasp.training_trials(fixed, 9, 4)               # any generation, any individual
    assert a != grasp.training_trials(dataclasses.replace(fixed, seed=8), 0, 0)
    assert a != grasp.training_trials(SETUP, 0, 0)               # not the shared draw's first
    assert a != grasp.test_trials("4.1", 20)                     # nor the test trials
    shapes = [t.shape for t in a]
    assert shapes.count("cube") == shapes.count("sphere") == 10
