"""Proof that the task is possible in this world (issue: the arm and its world).

A hand-written, open-loop controller (world.SCRIPTED_GRASP) reaches, grasps and lifts the
objects of §4.1 so that they are still held above 25 cm after the plane is removed; a
second one does the same for a §4.2 bar. Both were tuned at gravity 0.5
(world.SCRIPTED_PHYSICS); at the default 0.25 the evolved controllers of results/ show that
grasping works (tests/test_shipped.py). The fingertips reach the whole area of §4.3, and
no object of any experiment starts inside the arm.
"""
import numpy as np
import pytest

import grasp
import world

WORLD = world.World(world.SCRIPTED_PHYSICS)   # the world the keyframes were tuned in


@pytest.mark.parametrize("trial,keyframes,steps,remove_at", [
    (world.Trial("cube", (0.20,), 300.0, 0.0), world.SCRIPTED_GRASP, 800, 700),       # §4.1
    (world.Trial("sphere", (0.125,), 300.0, 0.0), world.SCRIPTED_GRASP, 800, 700),    # §4.1
    (world.Trial("bar", (0.15, 0.15, 0.50), 150.0, 0.0), world.SCRIPTED_BAR_GRASP, 1000, 900),  # §4.2
])
def test_scripted_grasp_lifts_and_holds_the_object(trial, keyframes, steps, remove_at):
    out = grasp.run_trial(WORLD, world.Keyframes(keyframes), trial, steps, remove_at)
    assert out.grasped == 1, f"object ended at y = {out.height:.3f} m"
    assert out.height >= world.GRASP_HEIGHT
    assert out.touches > 100 * 2                     # fingers on it for hundreds of steps


def test_scripted_grasp_needs_the_plane_gone_to_be_judged():
    """Dropping the same object without a grasp is judged a failure (no finger contact)."""
    trial = world.Trial("cube", (0.20,), 300.0, 0.0)
    out = grasp.run_trial(WORLD, world.Keyframes(world.SCRIPTED_GRASP[:1]), trial, 800, 700)
    assert out.grasped == 0


def test_fingertips_reach_the_whole_area_of_section_4_3():
    """Random postures within the joint ranges put a fingertip, at the height of a cube on
    the plane (y 0..0.2 m), within 5 cm of every point of a 10 cm grid over x 0.75..1.25 m,
    z -0.5..0.5 m."""
    c, robot = WORLD.client, WORLD.robot
    WORLD.build(None)
    rng = np.random.default_rng(0)
    tips = []
    for q in rng.uniform(WORLD.lower, WORLD.upper, size=(20000, 9)):
        for j, a in enumerate(q):
            c.resetJointState(robot, j, a)
        for s in c.getLinkStates(robot, [world.PHALANX, world.FINGER2], computeForwardKinematics=True):
            tips.append(c.multiplyTransforms(s[4], s[5], (0, world.FINGER_LENGTH, 0), (0, 0, 0, 1))[0])
    tips = np.array(tips)
    low = tips[(tips[:, 1] >= 0.0) & (tips[:, 1] <= 0.2)]
    far = [(x, z) for x in np.linspace(0.75, 1.25, 6) for z in np.linspace(-0.5, 0.5, 11)
           if np.hypot(low[:, 0] - x, low[:, 2] - z).min() > 0.05]
    assert far == []


@pytest.mark.parametrize("exp", list(grasp.EXPERIMENTS))
def test_no_object_starts_inside_the_arm(exp):
    """A2: the initial posture leaves room for every object of every experiment, both at
    the experiment's own base twist and at Physics()'s (where the scripted grasps run)."""
    trials = grasp.draw_trials(exp, np.random.default_rng(1), 200)
    assert world.starts_inside(grasp.EXPERIMENTS[exp].physics(), trials) == []
    assert world.starts_inside(world.Physics(), trials) == []
