"""The engine settings are the same physics as the settings every run before 2026-12-17 used
(50 solver iterations; every pair of robot parts tested for self-collision, which the
option world.Physics.near_pairs_only narrows), measured, not assumed:

- no pair of robot parts left out of SELF_CONTACT_PAIRS can come near enough to make a
  contact point, in random postures or under random controllers;
- the scripted grasps hold as many of §4.1's 100 test trials (within 3) at the same gravity;
- a resting object sinks no further into the plane, a grasped one no further into the fingers
  (within 1 mm);
- the §4.1 controller shipped until 2026-12-18 (seed 2's generation 48, evolved under the old
  settings) loses no more than 3 of its test trials under the new ones (evolved controllers
  are brittle to any change of physics, so this is a reading, held to the same band as the
  scripted grasps).

A trial under the defaults is bit-identical whatever ran before it: tests/test_world.py.
"""
import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
import pytest

import grasp
import runs
import world
from world import Physics, SELF_CONTACT_PAIRS

OLD = dict(solver_iterations=50, near_pairs_only=False)      # before 2026-12-17
BAND = 3                                                     # test trials (the issue's +-3)
NEAR = 0.02     # m: Bullet makes contact points for shapes this close (contactBreakingThreshold)
LEFT_OUT = [(a, b) for a, b in itertools.combinations(range(-1, len(world.JOINTS)), 2)
            if (a, b) not in SELF_CONTACT_PAIRS]


def parent(w, link):
    return w.client.getJointInfo(w.robot, link)[16] if link >= 0 else None


def test_the_pairs_left_out_never_come_near_in_random_postures():
    w = world.World(Physics(near_pairs_only=False))
    w.build(None)
    c = w.client
    others = [(a, b) for a, b in LEFT_OUT if parent(w, b) != a]      # Bullet skips parent-child
    slack = math.radians(3.0)                                        # the soft limits' overshoot
    rng = np.random.default_rng(2026)
    closest = {pair: math.inf for pair in others}
    for q in rng.uniform(np.array(w.lower) - slack, np.array(w.upper) + slack, size=(5000, 9)):
        for j, angle in enumerate(q):
            c.resetJointState(w.robot, j, angle)
        for a, b in others:
            for row in c.getClosestPoints(w.robot, w.robot, NEAR, a, b):
                closest[(a, b)] = min(closest[(a, b)], row[world.C_DISTANCE])
    near = {pair: d for pair, d in closest.items() if d < NEAR}
    assert near == {}, f"pairs left out of SELF_CONTACT_PAIRS came within {NEAR} m: {near}"


@pytest.mark.parametrize("seed", [1, 2, 3, 125])
def test_the_pairs_left_out_never_touch_under_random_controllers(seed):
    rng = np.random.default_rng(seed)
    targets = rng.random((16, 9))
    w = world.World(Physics(near_pairs_only=False))          # every pair collides here
    w.build(world.Trial("cube", (0.2,), 300.0, 0.0))
    for step in range(800):
        angles = w.joint_angles()
        w.act(targets[step // 50], angles)
        w.step()
        for row in w.client.getContactPoints(w.robot, w.robot):
            pair = tuple(sorted((row[world.C_LINK_A], row[world.C_LINK_B])))
            assert pair in SELF_CONTACT_PAIRS, f"links {pair} touched at step {step}"


def held_of_100(physics, make_controller, setup=None) -> int:
    w = world.World(physics)
    held = 0
    for trial in grasp.test_trials("4.1", 100):
        out = grasp.run_trial(w, make_controller(), trial, 800, 700)
        held += out.gp("held")
    return held


@pytest.mark.parametrize("gravity", [0.5, 0.25])
def test_the_scripted_grasp_holds_as_many_test_trials(gravity):
    scripted = lambda: world.Keyframes(world.SCRIPTED_GRASP)
    new = held_of_100(Physics(gravity=gravity), scripted)
    old = held_of_100(Physics(gravity=gravity, **OLD), scripted)
    assert abs(new - old) <= BAND, f"gravity {gravity}: {new} held now, {old} before"
    assert old > 20                                  # the comparison is not between zeros


def deepest(physics, trial, controller, body_pairs, steps=800, remove_at=700) -> float:
    """The deepest penetration (m, >= 0) between the object and the given bodies in a trial."""
    w = world.World(physics)
    worst = [0.0]

    def look(step, w, inputs, outputs):
        for other, link in body_pairs(w):
            for row in w.client.getContactPoints(w.object, other, -1, link):
                worst[0] = max(worst[0], -row[world.C_DISTANCE])

    grasp.run_trial(w, controller, trial, steps, remove_at, on_step=look)
    return worst[0]


@pytest.mark.parametrize("trial", [world.Trial("cube", (0.2,), 500.0, 30.0),
                                   world.Trial("sphere", (0.15,), 500.0, 0.0)])
def test_a_resting_object_sinks_no_further_into_the_plane(trial):
    still = lambda: world.Keyframes([(0, list(world.INITIAL_POSTURE_DEG))])
    plane = lambda w: [(w.plane, -1)]
    new = deepest(Physics(), trial, still(), plane, steps=400, remove_at=400)
    old = deepest(Physics(**OLD), trial, still(), plane, steps=400, remove_at=400)
    assert new <= 1e-3 and abs(new - old) <= 1e-3, f"{new * 1000:.2f} mm now, {old * 1000:.2f} before"


def test_a_grasped_object_sinks_no_further_into_the_fingers():
    trial = world.Trial("cube", (0.20,), 300.0, 0.0)
    fingers = lambda w: [(w.robot, link) for link in world.FINGER_LINKS]
    scripted = lambda: world.Keyframes(world.SCRIPTED_GRASP)
    new = deepest(world.SCRIPTED_PHYSICS, trial, scripted(), fingers)
    old = deepest(dataclasses.replace(world.SCRIPTED_PHYSICS, **OLD), trial, scripted(), fingers)
    assert abs(new - old) <= 1e-3, f"{new * 1000:.2f} mm now, {old * 1000:.2f} before"


# the §4.1 controller shipped until 2026-12-18, evolved under the old settings
EVOLVED_BEFORE = (Path(__file__).resolve().parents[1] / "results/variants/solver-iterations-50"
                  / "4.1" / "seed-2" / "genomes" / "gen-0048.npz")


def test_the_41_controller_evolved_before_loses_no_more_than_the_band():
    genome, saved = runs.load_genome(EVOLVED_BEFORE)
    setup = grasp.setup_from_dict(saved)
    assert (setup.physics.solver_iterations, setup.physics.near_pairs_only) == (50, False)
    new_physics = dataclasses.replace(setup.physics, solver_iterations=Physics.solver_iterations)
    make = lambda: grasp.controller_for(setup, genome)
    old = held_of_100(setup.physics, make)
    new = held_of_100(new_physics, make)
    assert new >= old - BAND, f"{new} held under the new engine settings, {old} under the old"
