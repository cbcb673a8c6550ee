"""The trial loop's speed-ups change nothing: run_trial (batched, pre-bound PyBullet calls,
lean contact parsing) gives bit-identical outcomes to a plain reference loop written with
the obvious per-call API, for a fixed set of genomes and trials."""

import numpy as np
import pytest

import grasp
import world


def reference_trial(w, controller, trial, steps, remove_at, sensors=6):
    """§3.2's loop written plainly: no bound calls, every contact row read in full."""
    c, robot = w.client, w.robot
    w.build(trial)
    nc = 0
    for step in range(steps):
        if step == remove_at:
            c.setCollisionFilterGroupMask(w.plane, -1, 0, 0)
        angles = [c.getJointState(robot, j)[0] for j in range(9)]
        touching, on_object, points = set(), set(), []
        for row in c.getContactPoints():
            if row[8] > world.CONTACT_TOLERANCE:
                continue
            for body, link, pos, other in ((row[1], row[3], row[5], row[2]),
                                           (row[2], row[4], row[6], row[1])):
                if body == robot:
                    touching.add(link)
                    points.append((link, pos))
                    if other == w.object and link in world.FINGER_LINKS:
                        on_object.add(link)
        if sensors == 6:
            contact = [float(link in touching) for link in world.CONTACT_LINKS_6]
        else:
            contact = w.contact_sensors_11(touching, points)
        proprio = [min(1.0, max(0.0, (a - lo) / (hi - lo)))
                   for a, lo, hi in zip(angles, w.lower, w.upper)]
        outputs = controller(proprio + contact)
        speeds = []
        for out, a, lo, hi in zip(outputs, angles, w.lower, w.upper):
            v = w.physics.motor_gain * (lo + out * (hi - lo) - a)
            speeds.append(max(-world.MAX_SPEED, min(world.MAX_SPEED, v)))
        c.setJointMotorControlArray(robot, list(range(9)), 0,  # 0 = VELOCITY_CONTROL
                                    targetVelocities=speeds, forces=[world.MAX_TORQUE] * 9)
        c.stepSimulation()
        nc += len(on_object)
    touching = {row[3] for row in c.getContactPoints(robot, w.object)
                if row[8] <= world.CONTACT_TOLERANCE and row[3] in world.FINGER_LINKS}
    height = c.getBasePositionAndOrientation(w.object)[0][1]
    return int(height >= world.GRASP_HEIGHT and bool(touching)), nc, height


@pytest.mark.parametrize("exp", ["4.1", "4.3"])
def test_fast_loop_equals_the_plain_loop(exp):
    e = grasp.EXPERIMENTS[exp]
    setup = grasp.Setup(exp=exp, seed=1, generations=1, population=5, parents=1, trials=3,
                        test_trials=3, steps=e.steps, remove_at=e.remove_at)
    w = world.World()
    controllers = [lambda s=seed: grasp.controller_for(setup, np.random.default_rng(s).integers(
        0, 2, setup.genome_bits)) for seed in range(3)]
    if exp == "4.1":
        controllers.append(lambda: world.Keyframes(world.SCRIPTED_GRASP))   # contact-heavy
    for make in controllers:
        for trial in grasp.test_trials(exp, 100)[::40]:
            fast = grasp.run_trial(w, make(), trial, e.steps, e.remove_at, e.sensors)
            plain = reference_trial(w, make(), trial, e.steps, e.remove_at, e.sensors)
            assert (fast.grasped, fast.touches, fast.height) == plain
