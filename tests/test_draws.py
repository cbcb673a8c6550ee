"""A6: each individual meets trials of its own ("randomly chosen in each trial", §4.1), drawn
from (seed, generation, its index) and nothing else; the shared draw stays as an option; the
test trials are fixed, and --test-seed draws others."""
import dataclasses

import grasp

SETUP = grasp.Setup(exp="4.1", seed=7, generations=1, population=10, parents=2, trials=20,
                    test_trials=100, steps=800, remove_at=700)


def test_individuals_meet_trials_of_their_own_the_same_every_time():
    a = grasp.training_trials(SETUP, 3, 0)
    assert a == grasp.training_trials(SETUP, 3, 0)               # a pure function of the key
    assert a != grasp.training_trials(SETUP, 3, 1)               # another individual
    assert a != grasp.training_trials(SETUP, 4, 0)               # another generation
    assert a != grasp.training_trials(dataclasses.replace(SETUP, seed=8), 3, 0)
    shapes = [t.shape for t in a]
    assert shapes.count("cube") == shapes.count("sphere") == 10  # §4.1: 10 + 10 of 20


def test_the_shared_draw_gives_every_individual_the_same_trials():
    shared = dataclasses.replace(SETUP, draw="shared")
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
