"""Bianco & Nolfi (2004): evolving a tactile grasping controller for a 6+3 DOF arm.

Read top to bottom: constants of the paper -> the world (arm, plane, object) ->
sensors and motors -> one trial (§3.2's four steps) -> fitness -> experiments -> command
line. `robot.urdf` is the arm, `network.py` the controller, `ga.py` the genetic
algorithm. Section numbers (§) are the paper's; A1..A6 are the decisions listed in
SPEC.md and the README where the paper is silent or garbled.

Frame: the paper's own. Y is up, the plane is y = 0, metres, kilograms, seconds, radians.
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import functools
import hashlib
import io
import json
import math
import multiprocessing
import os
import shutil
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

import ga
import network

# ----------------------------------------------------------------------------------------
# The paper's numbers (§3.1, §3.2)
# ----------------------------------------------------------------------------------------
URDF = Path(__file__).resolve().with_name("robot.urdf")
BASE_POSITION = (0.0, 1.15, 0.0)        # m, first element anchored here (§3.1)
BASE_AXIS = (0.0, -0.86, -0.5)          # its long axis (§3.1)
JOINTS = ("R_Joint1", "E_Joint1", "R_Joint2", "E_Joint2", "R_Joint3", "E_Joint3",
          "O_Joint", "o_joint", "P_Joint")  # URDF order = PyBullet joint (and link) index
JOINT_RANGES_DEG = ((-90, 90), (0, 90), (-90, 90), (0, 90), (0, 180), (0, 90),
                    (-18, 30), (0, 90), (-18, 45))
# §3.1: R_Joint1,2 [-pi/2, pi/2], R_Joint3 [0, pi], E_Joints [0, pi/2], O_Joint [-pi/10, pi/6],
# o_joint [0, pi/2], P_Joint [-pi/10, pi/4]; robot.urdf holds the same (tests/test_urdf.py).
INITIAL_POSTURE_DEG = (0.0, 0.0, -30.0, 70.0, 20.0, 30.0, 0.0, 0.0, 0.0)
# §3.2: E_Joints 0, 70, 30 deg; R_Joints 0, -30, 20 deg; O, o, P 0 deg (in JOINTS order).
MAX_TORQUE = 10.0                       # Nm, every motor (§3.1)
MAX_SPEED = math.radians(500.0)         # rad/s, 500 deg/s (§3.2)
TIME_STEP = 0.005                       # s, one step = 5 ms, one network update (§3.2)
GRASP_HEIGHT = 0.25                     # m, object centre y >= 25 cm counts as grasped (§3.2)

# Links that carry contact sensors (PyBullet link index = index of the joint above it).
CYLINDER1, CYLINDER2, PALM, FINGER1, PHALANX, FINGER2 = 1, 3, 5, 6, 7, 8
WRIST = 4                               # the box below the palm (box3), turned by R_Joint3
FINGER_LINKS = (FINGER1, PHALANX, FINGER2)        # the fingers' segments (§3.2 GP, NC)
CONTACT_LINKS_6 = (CYLINDER1, CYLINDER2, PALM, FINGER1, PHALANX, FINGER2)  # §3.1
FINGER_LENGTH = 0.20                    # m, along each segment's local +Y (§3.1)
TIP_BAND = 0.02                         # m. Ours (§4.3 gives no size): a contact within 2 cm
                                        # of a fingertip's end belongs to the tip sensor.
INTERIOR_SIGN = {FINGER1: -1.0, PHALANX: -1.0, FINGER2: +1.0}
# Sign of local x on the side of each segment that faces the other finger (robot.urdf:
# finger 1 sits at +x of the palm, finger 2 at -x).
CONTACT_TOLERANCE = 1e-3                # m: a manifold point farther apart than this is not
                                        # a touch (Bullet keeps points up to 2 cm away)

# Rows of pybullet.getContactPoints, by name (its documentation's order).
C_BODY_A, C_BODY_B, C_LINK_A, C_LINK_B, C_POS_A, C_POS_B, C_DISTANCE = 1, 2, 3, 4, 5, 6, 8


@dataclass(frozen=True)
class Physics:
    """What the paper leaves open about the world; defaults argued in the README."""
    gravity: float = 0.25       # m/s^2 along -Y. A1: the number is lost ("m/ds 2"). SPEC's
                                # 0.98 leaves the 10 Nm shoulder unable to hold the arm over
                                # the object (18-20 Nm, World.holding_torques); at 0.5 it holds
                                # most postures there with little to spare, at 0.25 all of
                                # them, and only at 0.25 did evolution learn to grasp (README;
                                # so slowly do objects fall here that GP needs A7's held test).
    motor_gain: float = 10.0    # 1/s, speed = gain * (desired - current). A3: not given.
    friction: float = 0.7       # pair coefficient (§3.1); Bullet multiplies the two bodies'
                                # coefficients, so each body gets sqrt(0.7).
    self_collision: bool = True  # robot parts collide with each other (§4.3)
    wrist_collision: bool = True  # the fingers collide with the wrist's box too. Our reading
                                # of Figure 1 puts E_Joint3 on that box's top face, so a wrist
                                # bent past 45 deg (hand closed) to 73 deg (open) drives the
                                # second finger into the box; False lets them pass (README)
    solver_iterations: int = 50  # PyBullet's default. Fewer run faster but change behaviour
                                # (README, Speed): an option, not a default.
    base_twist: float = 195.0   # deg about BASE_AXIS. A2: not in the text (Figure 3 is lost).
                                # Puts the open hand above and to the left of the object,
                                # clear of every object of §4.1-§4.3 at the start (>= 3.6 cm),
                                # and the scripted grasps succeed (README). §4.3's default;
                                # §4.1 and §4.2 run at Experiment.base_twist, 210.


@dataclass(frozen=True)
class Trial:
    """One trial's object (§4): shape, size (side, radius, or x/y/z sizes), where, how heavy."""
    shape: str                  # "cube", "sphere" or "bar"
    size: tuple                 # cube (side,), sphere (radius,), bar (x, y, z) in m
    density: float              # kg/m^3
    yaw_deg: float              # rotation about Y
    x: float = 1.0              # m, centre; y follows from the size (resting on the plane)
    z: float = 0.0

    def half_height(self) -> float:
        if self.shape == "cube":
            return self.size[0] / 2
        if self.shape == "sphere":
            return self.size[0]
        return self.size[1] / 2

    def mass(self) -> float:
        if self.shape == "cube":
            return self.density * self.size[0] ** 3
        if self.shape == "sphere":
            return self.density * 4.0 / 3.0 * math.pi * self.size[0] ** 3
        return self.density * self.size[0] * self.size[1] * self.size[2]


# ----------------------------------------------------------------------------------------
# The world (§3.1): the arm, the plane at y = 0, one object
# ----------------------------------------------------------------------------------------
def base_orientation(twist_deg: float):
    """Quaternion taking the URDF's +Y onto BASE_AXIS, then twisting about it (A2)."""
    axis = np.asarray(BASE_AXIS) / np.linalg.norm(BASE_AXIS)
    tilt = math.atan2(axis[2], axis[1])          # rotation about X taking +Y onto the axis
    q_tilt = pybullet.getQuaternionFromEuler((tilt, 0.0, 0.0))
    q_twist = pybullet.getQuaternionFromEuler((0.0, math.radians(twist_deg), 0.0))
    return pybullet.multiplyTransforms((0, 0, 0), q_tilt, (0, 0, 0), q_twist)[1]


class World:
    """One PyBullet client with the arm, the plane and the trial's object.

    `build(trial)` rebuilds everything from nothing (resetSimulation), so a trial never
    depends on what the client simulated before it (tests/test_world.py checks this).
    """

    def __init__(self, physics: Physics = Physics(), gui: bool = False, visuals: bool = False):
        self.physics = physics
        self.visuals = visuals or gui           # object colours are only needed to look at it
        self.client = BulletClient(pybullet.GUI if gui else pybullet.DIRECT)
        self.robot = self.plane = self.object = None
        self.object_touched = False
        self.build(None)
        info = [self.client.getJointInfo(self.robot, j) for j in range(len(JOINTS))]
        assert tuple(i[1].decode() for i in info) == JOINTS, "robot.urdf joint order changed"
        self.lower = [i[8] for i in info]
        self.upper = [i[9] for i in info]
        self.span = [u - l for l, u in zip(self.lower, self.upper)]
        self.joint_ids = list(range(len(JOINTS)))
        self.forces = [MAX_TORQUE] * len(JOINTS)
        # The calls made every step, bound once (BulletClient looks each one up per call).
        cid = self.client._client                # BulletClient's physicsClientId
        self.step = functools.partial(pybullet.stepSimulation, physicsClientId=cid)
        self._joint_states = functools.partial(pybullet.getJointStates, physicsClientId=cid)
        self._contacts = functools.partial(pybullet.getContactPoints, physicsClientId=cid)
        self._motors = functools.partial(pybullet.setJointMotorControlArray, physicsClientId=cid)

    def build(self, trial: Trial | None):
        c, ph = self.client, self.physics
        c.resetSimulation()
        c.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP, deterministicOverlappingPairs=1,
                                    numSolverIterations=ph.solver_iterations)
        c.setGravity(0.0, -ph.gravity, 0.0)                  # Y is up (SPEC, §3.1)
        flags = pybullet.URDF_USE_SELF_COLLISION if ph.self_collision else 0
        self.robot = c.loadURDF(str(URDF), BASE_POSITION, base_orientation(ph.base_twist),
                                useFixedBase=True, flags=flags)
        if not ph.wrist_collision:
            for finger in FINGER_LINKS:
                c.setCollisionFilterPair(self.robot, self.robot, WRIST, finger, 0)
        plane_shape = c.createCollisionShape(pybullet.GEOM_PLANE, planeNormal=(0, 1, 0))
        plane_look = c.createVisualShape(pybullet.GEOM_BOX, halfExtents=(4.0, 0.001, 4.0),
                                         rgbaColor=(0.85, 0.85, 0.8, 1)) if self.visuals else -1
        self.plane = c.createMultiBody(0.0, plane_shape, plane_look)
        mu = math.sqrt(ph.friction)
        for link in range(-1, len(JOINTS)):
            c.changeDynamics(self.robot, link, lateralFriction=mu)
        for link in FINGER_LINKS:                            # bullet3 #1936: anchors help
            c.changeDynamics(self.robot, link, frictionAnchor=1)
        c.changeDynamics(self.plane, -1, lateralFriction=mu)
        for j, angle in enumerate(INITIAL_POSTURE_DEG):      # §3.2 initial posture, at rest
            c.resetJointState(self.robot, j, math.radians(angle), 0.0)
        self.object = None if trial is None else self.add_object(trial)   # None: no object

    def add_object(self, trial: Trial) -> int:
        c = self.client
        if trial.shape == "cube":
            kw = dict(shapeType=pybullet.GEOM_BOX, halfExtents=[trial.size[0] / 2] * 3)
        elif trial.shape == "sphere":
            kw = dict(shapeType=pybullet.GEOM_SPHERE, radius=trial.size[0])
        elif trial.shape == "bar":
            kw = dict(shapeType=pybullet.GEOM_BOX, halfExtents=[s / 2 for s in trial.size])
        else:
            raise ValueError(f"unknown object shape {trial.shape!r}: use cube, sphere or bar")
        shape = c.createCollisionShape(**kw)
        visual = c.createVisualShape(rgbaColor=(0.85, 0.2, 0.2, 1), **kw) if self.visuals else -1
        orientation = pybullet.getQuaternionFromEuler((0.0, math.radians(trial.yaw_deg), 0.0))
        body = c.createMultiBody(trial.mass(), shape, visual,
                                 (trial.x, trial.half_height(), trial.z), orientation)
        c.changeDynamics(body, -1, lateralFriction=math.sqrt(self.physics.friction))
        return body

    def remove_plane(self):
        """§3.2: the plane is taken away; it stops colliding with anything."""
        self.client.setCollisionFilterGroupMask(self.plane, -1, 0, 0)

    # -------------------------------------------------------------- sensors (§3.1, §4.3)
    def joint_angles(self) -> list:
        return [s[0] for s in self._joint_states(self.robot, self.joint_ids)]

    def proprioception(self, angles) -> list:
        """9 joint angles, each normalised to [0, 1] over its range (§3.2)."""
        return [min(1.0, max(0.0, (a - lo) / s))
                for a, lo, s in zip(angles, self.lower, self.span)]

    def touches(self, with_points: bool = False):
        """(links of the robot touching anything, finger links touching the object, points).
        Also sets `object_touched`: whether any part of the robot touches the object.

        One getContactPoints call per step. PyBullet reports the body asked for as body A;
        a contact between two parts of the robot names both. `points` (link, world
        position), for the §4.3 sensor regions, is only collected when asked for.
        """
        touching, on_object, points = set(), set(), []
        robot, obj = self.robot, self.object
        self.object_touched = False                              # by any part of the robot
        for row in self._contacts(bodyA=robot):
            if row[C_DISTANCE] > CONTACT_TOLERANCE:
                continue
            link, other = row[C_LINK_A], row[C_BODY_B]
            touching.add(link)
            if other == robot:                                   # self-contact
                touching.add(row[C_LINK_B])
                if with_points:
                    points.append((row[C_LINK_B], row[C_POS_B]))
            elif other == obj:
                self.object_touched = True
                if link in FINGER_LINKS:
                    on_object.add(link)
            if with_points:
                points.append((link, row[C_POS_A]))
        return touching, on_object, points

    def contact_sensors_11(self, touching, points) -> list:
        """§4.3: 3 cylinders; interior and exterior of each finger segment; 2 fingertips."""
        interior = {l: 0.0 for l in FINGER_LINKS}
        exterior = {l: 0.0 for l in FINGER_LINKS}
        tip = {PHALANX: 0.0, FINGER2: 0.0}
        finger_points = [(l, p) for l, p in points if l in FINGER_LINKS]
        if finger_points:
            states = self.client.getLinkStates(self.robot, FINGER_LINKS)
            frames = {l: s for l, s in zip(FINGER_LINKS, states)}
            for link, pos in finger_points:
                frame = frames[link]       # [4], [5]: the link frame's world position, orientation
                inv = self.client.invertTransform(frame[4], frame[5])
                local = self.client.multiplyTransforms(inv[0], inv[1], pos, (0, 0, 0, 1))[0]
                if link in tip and local[1] >= FINGER_LENGTH - TIP_BAND:
                    tip[link] = 1.0
                elif local[0] * INTERIOR_SIGN[link] > 0:
                    interior[link] = 1.0
                else:
                    exterior[link] = 1.0
        cyl = [1.0 if l in touching else 0.0 for l in (CYLINDER1, CYLINDER2, PALM)]
        fingers = [v for l in FINGER_LINKS for v in (interior[l], exterior[l])]
        return cyl + fingers + [tip[PHALANX], tip[FINGER2]]

    # -------------------------------------------------------------- motors (§3.2, A3)
    def act(self, outputs, angles):
        """Each output in [0, 1] is a desired angle over the joint's range; speed is
        proportional to the error (A3 gain), clipped at 500 deg/s, at most 10 Nm."""
        self.drive(self.motor_speeds(outputs, angles))

    def motor_speeds(self, outputs, angles) -> list:
        gain = self.physics.motor_gain
        speeds = []
        for out, a, lo, s in zip(outputs, angles, self.lower, self.span):
            v = gain * (lo + out * s - a)
            speeds.append(MAX_SPEED if v > MAX_SPEED else -MAX_SPEED if v < -MAX_SPEED else v)
        return speeds

    def drive(self, speeds):
        self._motors(self.robot, self.joint_ids, pybullet.VELOCITY_CONTROL,
                     targetVelocities=speeds, forces=self.forces)

    def object_height(self) -> float:
        if self.object is None:
            return float("nan")
        return self.client.getBasePositionAndOrientation(self.object)[0][1]

    def object_yaw(self) -> float:
        """The object's yaw about Y, deg in [0, 180): the direction of its local Z axis (a
        §4.2 bar's long side) seen from above, as Trial.yaw_deg sets it at the start (of a
        bar held up on end, this says little: its long side then points almost along Y)."""
        if self.object is None:
            return float("nan")
        rotation = self.client.getMatrixFromQuaternion(
            self.client.getBasePositionAndOrientation(self.object)[1])
        axis_x, axis_z = rotation[2], rotation[8]      # the third column: local Z in the world
        return half_turn(math.degrees(math.atan2(axis_x, axis_z)))

    def holding_torques(self, angles) -> list:
        """Torque (Nm) each motor must give to hold the arm still at `angles` (rad) under
        this world's gravity, alone (no contacts, no object): the slope of the arm's
        potential energy, by central differences. Above MAX_TORQUE a motor cannot hold the
        posture (A1, README). Leaves the arm at `angles`.

        Not PyBullet's calculateInverseDynamics: it ignores a fixed base's orientation
        (bullet3 #2876) and so puts gravity along our tilted base's axis (it gives 0 Nm
        for R_Joint1 in every posture)."""
        c, links = self.client, list(range(len(JOINTS)))
        masses = [c.getDynamicsInfo(self.robot, link)[0] for link in links]

        def energy(q):
            for j, a in enumerate(q):
                c.resetJointState(self.robot, j, a, 0.0)
            states = c.getLinkStates(self.robot, links, computeForwardKinematics=True)
            return self.physics.gravity * sum(m * s[0][1] for m, s in zip(masses, states))

        h, torques = 1e-5, []
        for j in links:
            up, down = list(angles), list(angles)
            up[j] += h
            down[j] -= h
            torques.append((energy(up) - energy(down)) / (2 * h))
        energy(angles)
        return torques


# ----------------------------------------------------------------------------------------
# One trial (§3.2): sense, think, act, step; plane removed after `remove_at` steps
# ----------------------------------------------------------------------------------------
@dataclass
class Outcome:
    grasped: int                # GP of this trial as §3.2 judges it at the end: 1 or 0
    touches: int                # finger segments on the object, summed over steps (--nc steps)
    height: float               # object centre's y at the end, m
    onsets: int = 0             # times a finger segment began to touch the object (A5 default)
    path: list = field(default_factory=list)   # palm positions per step, if asked for
    segments: int = 0           # finger segments that touched it at all, 0-3 (--nc segments)
    held: bool = False          # the robot touched the object at every step after the plane went
    yaw: float = float("nan")   # object's yaw at the end, deg in [0, 180) (World.object_yaw)
    first_touch: int = -1       # the step a finger segment first touched the object (-1: never)

    def gp(self, judging: str) -> int:
        """GP of this trial (§3.2) as `judging` (one of GP_READINGS) reads it (A7): "end" is
        the paper's test at the last step; "held" also needs the robot to have touched the
        object at every step since the plane was removed."""
        return {"end": self.grasped, "held": int(self.grasped and self.held)}[judging]

    def nc(self, counting: str) -> int:
        """NC of this trial (§3.2) as `counting` (one of NC_READINGS) reads it (A5)."""
        return {"onsets": self.onsets, "steps": self.touches, "segments": self.segments}[counting]


# A5: the ways of reading the paper's NC, "the number of collisions between the objects and
# the fingers during the whole lifetime" (§3.2), that `--nc` offers.
NC_READINGS = ("onsets", "steps", "segments")

# A7: how the paper's "checked whether the object fell down" (§3.2) is judged, for --gp.
GP_READINGS = ("end", "held")


def run_trial(world: World, controller, trial: Trial | None, steps: int, remove_at: int,
              sensors: int = 6, record_path: bool = False) -> Outcome:
    """Run one trial of `controller` (sensor list -> 9 outputs in [0, 1]) on `trial`
    (None: no object at all). `sensors` is 6 (§3.1) or 11 (§4.3) contact sensors."""
    world.build(trial)
    nc, onsets, before, ever, path, eleven = 0, 0, set(), set(), [], sensors == 11
    first_touch = -1
    held = world.object is not None
    for step in range(steps):
        if step == remove_at:
            world.remove_plane()                                     # §3.2
        angles = world.joint_angles()                                # (1) sense
        touching, on_object, points = world.touches(with_points=eleven)
        if step > remove_at:                                         # the state after step - 1
            held = held and world.object_touched
        if eleven:
            contact = world.contact_sensors_11(touching, points)
        else:
            contact = [1.0 if link in touching else 0.0 for link in CONTACT_LINKS_6]
        outputs = controller(world.proprioception(angles) + contact)  # (2) think
        world.act(outputs, angles)                                   # (3) act
        world.step()                                                 # (4) step
        if record_path:
            path.append(world.client.getLinkState(world.robot, PALM)[4])
        nc += len(on_object)
        if on_object and first_touch < 0:
            first_touch = step
        began = on_object - before
        onsets += len(began)
        ever |= began                       # a segment enters `ever` only when it begins to touch
        before = on_object
    _, on_object, _ = world.touches()                                # judged at the end
    held = held and world.object_touched and remove_at < steps
    height = world.object_height()
    grasped = int(height >= GRASP_HEIGHT and bool(on_object))
    return Outcome(grasped, nc, height, onsets, path, len(ever), held, world.object_yaw(),
                   first_touch)


def fitness(grasps: int, touches: int) -> int:
    """§3.2: fitness = GP * 10000 + NC, summed over an individual's trials."""
    return grasps * 10000 + touches


# ----------------------------------------------------------------------------------------
# A hand-written controller: a timed sequence of desired angles (the proof that a grasp
# is physically possible, tests/test_scripted.py; and a template for driving the arm)
# ----------------------------------------------------------------------------------------
SCRIPTED_GRASP = (
    (  0, (0, 0, -30, 70, 20, 30, -18, 0, -18)),
    (150, (-20, 30.8, -3.3, 45.6, 45, 72.2, -18, 0, -18)),
    (300, (6.3, 21.8, -11.5, 46.2, 65.1, 77.7, -18, 0, -18)),
    (380, (6.3, 21.8, -11.5, 46.2, 65.1, 77.7, 30, 90, 45)),
    (650, (-29.1, 35.5, -26.8, 39.3, 89.9, 72.3, 30, 90, 45)),
)
# (step, desired angles in deg, in JOINTS order): start -> above-left of the object, fingers
# open -> down beside it -> close the fingers -> lift. Found offline by inverse kinematics on
# palm poses, then refined by trial and error in the simulator (README, "A grasp is possible").
# It lifts §4.1's 20 cm cube and 12.5 cm sphere, as tests/test_scripted.py checks, in the
# world it was tuned in, SCRIPTED_PHYSICS: at gravity 0.5 the arm sags below its targets and
# the keyframes count on that. At the default 0.25 it lifts them only to 0.15-0.19 m (a
# closed-loop, evolved controller grasps there: tests/test_shipped.py).
SCRIPTED_PHYSICS = Physics(gravity=0.5)


SCRIPTED_BAR_GRASP = (
    (  0, (0, 0, -30, 70, 20, 30, -18, 0, -18)),
    (150, (10.4, 22.4, 4.2, 49, 77.5, 28.6, -18, 0, -18)),
    (300, (16.4, 0, -10.1, 58.4, 71.1, 64.7, -18, 0, -18)),
    (380, (16.4, 0, -10.1, 58.4, 71.1, 64.7, 30, 90, 45)),
    (650, (-74.8, 48, -16.5, 11.9, 76.9, 66.1, 30, 90, 45)),
)
# The same plan for a §4.2 bar lying along Z (yaw 0): the fingers close across its near end.


class Keyframes:
    """Controller that ignores its sensors and moves through (step, angles in degrees)
    keyframes, linearly in between; outputs are the angles normalised to [0, 1]."""

    def __init__(self, keyframes):
        self.keyframes = sorted(keyframes)
        self.step = 0

    def reset(self):
        self.step = 0

    def __call__(self, sensors):
        k, t = self.keyframes, self.step
        self.step += 1
        if t <= k[0][0]:
            angles = k[0][1]
        elif t >= k[-1][0]:
            angles = k[-1][1]
        else:
            i = next(i for i in range(1, len(k)) if k[i][0] >= t)
            (t0, a0), (t1, a1) = k[i - 1], k[i]
            f = (t - t0) / (t1 - t0)
            angles = [x0 + f * (x1 - x0) for x0, x1 in zip(a0, a1)]
        return [min(1.0, max(0.0, (a - lo) / (hi - lo)))
                for a, (lo, hi) in zip(angles, JOINT_RANGES_DEG)]


# ----------------------------------------------------------------------------------------
# The experiments (§4.1, §4.2, §4.3): one table, from which --help draws its text too
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Experiment:
    section: str
    title: str
    trials: int                 # trials per individual
    steps: int                  # steps per trial
    remove_at: int              # the plane is removed after this many steps
    generations: int
    sensors: int                # contact sensors: 6 (§3.1) or 11 (§4.3)
    hidden: int                 # internal neurons: 0 (§3.2) or 4 (§4.3)
    figure: int                 # the paper's figure of test success per generation
    paper_result: str
    replications: int = 10      # §3.2
    population: int = 100       # §3.2
    test_trials: int = 100      # each generation's best is tested on these (Figures 4, 7, 10)
    base_twist: float = Physics.base_twist  # A2, deg: where the hand starts (README: "Where
                                # the hand starts"). 210 starts it 20 cm from §4.1's objects,
                                # not 41, and first held grasps came far sooner there; it
                                # would start inside 18 of §4.3's test cubes, so §4.3 keeps 195

    def physics(self) -> Physics:
        """The world this experiment runs in by default."""
        return Physics(base_twist=self.base_twist)


EXPERIMENTS = {
    "4.1": Experiment("4.1", "cubes (side 15-20 cm) and spheres (radius 10-15 cm)",
                      trials=20, steps=800, remove_at=700, generations=50, sensors=6,
                      hidden=0, figure=4, paper_result="best run 100%, mean of 10 up to 83.6%",
                      base_twist=210.0),
    "4.2": Experiment("4.2", "bars 15 x 15 x 50 cm at any orientation",
                      trials=30, steps=1000, remove_at=900, generations=100, sensors=6,
                      hidden=0, figure=7, paper_result="best run 97%, mean of 10 up to 76.4%",
                      base_twist=210.0),
    "4.3": Experiment("4.3", "20 cm cubes anywhere in x 0.75-1.25 m, z -0.5-0.5 m",
                      trials=20, steps=800, remove_at=700, generations=150, sensors=11,
                      hidden=4, figure=10, paper_result="best run up to 89%"),
}


def draw_trials(section: str, rng: np.random.Generator, n: int) -> list:
    """The trial conditions of §4.1, §4.2 or §4.3, drawn from `rng`."""
    trials = []
    for k in range(n):
        if section == "4.1":        # half cubes, half spheres (§4.1: 10 + 10 of 20)
            density, yaw = rng.uniform(100, 500), rng.uniform(0, 90)
            if k < n // 2:
                trials.append(Trial("cube", (rng.uniform(0.15, 0.20),), density, yaw))
            else:
                trials.append(Trial("sphere", (rng.uniform(0.10, 0.15),), density, yaw))
        elif section == "4.2":      # §4.2: centre (1.0, 0.075, 0), yaw 0-180, 100-200 kg/m^3
            trials.append(Trial("bar", (0.15, 0.15, 0.50), rng.uniform(100, 200),
                                rng.uniform(0, 180)))
        elif section == "4.3":      # §4.3: x 0.75-1.25, z -0.5-0.5, yaw 0-90, 100-500 kg/m^3
            trials.append(Trial("cube", (0.20,), rng.uniform(100, 500), rng.uniform(0, 90),
                                x=rng.uniform(0.75, 1.25), z=rng.uniform(-0.5, 0.5)))
        else:
            raise ValueError(f"unknown experiment {section!r}: use one of {', '.join(EXPERIMENTS)}")
    return trials


TEST_SEED = 2004    # A6: the 100 test trials are the same for every generation and replication


@functools.lru_cache(maxsize=4)
def training_trials(setup, generation: int) -> tuple:
    """A6: every individual of a generation meets the same trials, new ones each generation."""
    return tuple(draw_trials(setup.exp, np.random.default_rng([setup.seed, generation, 2]),
                             setup.trials))


@functools.lru_cache(maxsize=8)
def test_trials(exp: str, n: int) -> tuple:
    return tuple(draw_trials(exp, np.random.default_rng([TEST_SEED]), n))


@dataclass(frozen=True)
class Setup:
    """Every setting of one replication (written to config.json; resumes must match)."""
    exp: str
    seed: int
    generations: int
    population: int
    parents: int
    trials: int
    test_trials: int
    steps: int
    remove_at: int
    physics: Physics = Physics()
    mutation: float = 0.02      # §3.2
    elitism: bool = False       # not in §3.2; an option
    direct: bool = False        # sensor -> motor links besides §4.3's internal neurons; an option
    nc: str = "onsets"          # A5: "onsets" counts each new touch of a finger segment once
                                # (the paper's "number of collisions"); "steps" counts finger
                                # segments on the object at every step (SPEC's reading), which
                                # outweighs grasps. Onsets pay for tapping instead (README);
                                # "segments" counts each finger segment once a trial (0-3).
    gp: str = "held"            # A7: "end" judges GP at the last step only (§3.2); "held" also
                                # needs the robot on the object at every step after the plane
                                # went: at gravity 0.25 (A1) an unheld object falls only
                                # 0.5 g t^2 = 3 cm in those 100 steps of 5 ms (§3.2, §4.1), so
                                # "end" also pays for tossing (README).

    @property
    def experiment(self) -> Experiment:
        return EXPERIMENTS[self.exp]

    @property
    def architecture(self):
        e = self.experiment
        return network.Architecture(n_inputs=9 + e.sensors, n_hidden=e.hidden,
                                    direct=self.direct and e.hidden > 0)

    @property
    def genome_bits(self) -> int:
        return self.architecture.n_params * ga.BITS


@functools.lru_cache(maxsize=4)
def world_for(physics: Physics) -> World:
    """One World per process and physics (workers build their own: bullet3 #4152)."""
    return World(physics)


def starts_inside(physics: Physics, trials) -> list:
    """Indices of the `trials` whose object the arm, in its initial posture (§3.2), overlaps
    (A2: the base's twist decides where the hand starts)."""
    world = world_for(physics)
    inside = []
    for k, trial in enumerate(trials):
        world.build(trial)
        if world.client.getClosestPoints(world.robot, world.object, 0.0):
            inside.append(k)
    return inside


def controller_for(setup: Setup, genome):
    arch = setup.architecture
    return network.Network(arch, ga.decode(genome, arch.ranges()))


def evaluate(genome, generation: int, setup: Setup):
    """Fitness of one genome on its generation's trials (§3.2): (fitness, grasps)."""
    world, net = world_for(setup.physics), controller_for(setup, genome)
    grasps = touches = 0
    for trial in training_trials(setup, generation):
        net.reset()
        out = run_trial(world, net, trial, setup.steps, setup.remove_at, setup.experiment.sensors)
        grasps += out.gp(setup.gp)
        touches += out.nc(setup.nc)
    return fitness(grasps, touches), grasps


def test_one(index: int, genome, setup: Setup) -> int:
    """GP of `genome` on test trial `index` (Figures 4, 7, 10)."""
    trial = test_trials(setup.exp, setup.test_trials)[index]
    net = controller_for(setup, genome)
    out = run_trial(world_for(setup.physics), net, trial, setup.steps, setup.remove_at,
                    setup.experiment.sensors)
    return out.gp(setup.gp)


# ----------------------------------------------------------------------------------------
# One replication on disk: config.json, stats.csv, genomes/, checkpoint.npz
# ----------------------------------------------------------------------------------------
STATS_HEADER = ("generation", "best_fitness", "mean_fitness", "best_grasps", "test_success",
                "seconds")
NOT_COMPARED = ("code_version",)        # a resume may run newer code (it is warned about)


class UsageError(Exception):
    """Bad input from the user: the message says what is wrong and what would be right."""


@functools.cache
def code_version() -> str:
    """A hash of the sources, taken once when this module is imported: a record names the
    code that ran, even if the files are edited while a run goes on."""
    digest = hashlib.sha256()
    for name in ("grasp.py", "ga.py", "network.py", "robot.urdf"):
        digest.update((Path(__file__).resolve().parent / name).read_bytes())
    return digest.hexdigest()[:12]


code_version()


def setup_dict(setup: Setup) -> dict:
    d = dataclasses.asdict(setup)
    d["code_version"] = code_version()
    return d


def write_atomic(path: Path, write):
    """Write through a temporary file and rename, so a stop never leaves half a file."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def save_genome(path: Path, genome, setup: Setup, generation: int, fit: float, test: float):
    write_atomic(path, lambda f: np.savez(f, genome=np.asarray(genome, dtype=np.uint8),
                                          exp=setup.exp, generation=generation,
                                          fitness=fit, test_success=test,
                                          setup=json.dumps(setup_dict(setup))))


def load_genome(path) -> tuple:
    """(genome bits, setup dict) from a genome file, refused clearly if it is not one."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"{path}: no such genome file (expected a .npz written by a run, "
                         f"e.g. runs/4.1/seed-1/genomes/gen-0049.npz)")
    try:
        with np.load(path) as f:
            genome = np.array(f["genome"], dtype=np.uint8)
            setup = json.loads(str(f["setup"]))
    except Exception as e:
        raise UsageError(f"{path}: not a readable genome file ({e}); expected a .npz with "
                         f"'genome' and 'setup', as runs write under genomes/") from None
    return genome, setup


# Settings added after runs were already on disk, with the value every run made before them
# used. A record without one is read with this value, never with today's default (the
# default of nc changed after runs without it had been recorded).
BEFORE_RECORDED = {"nc": "steps", "direct": False, "physics.solver_iterations": 50,
                   "gp": "end", "physics.wrist_collision": True}


def complete(d: dict) -> dict:
    """A setup dict as a run saved it, with the settings it predates filled in."""
    d = {**d, "physics": dict(d["physics"])}
    for key, value in BEFORE_RECORDED.items():
        if key.startswith("physics."):
            d["physics"].setdefault(key[len("physics."):], value)
        else:
            d.setdefault(key, value)
    return d


def setup_from_dict(d: dict) -> Setup:
    d = {k: v for k, v in complete(d).items() if k not in NOT_COMPARED}
    d["physics"] = Physics(**d["physics"])
    return Setup(**d)


# The recorded settings that a command-line flag of the same name sets to a value
# (--gravity 0.5, --nc steps), so that a refused resume can say what to pass.
VALUED_FLAGS = ("generations", "population", "trials", "test_trials", "nc", "gp",
                "physics.gravity", "physics.motor_gain", "physics.friction",
                "physics.base_twist", "physics.solver_iterations")


def as_flag(key: str, value) -> str:
    """The flag that sets recorded setting `key` to `value`: ("physics.base_twist", 195.0)
    -> "--base-twist 195"."""
    text = format(value, "g") if isinstance(value, float) else str(value)
    return f"--{key.split('.')[-1].replace('_', '-')} {text}"


def read_checkpoint(folder: Path, setup: Setup):
    """(generation, population) to resume from, or None for a fresh run. A checkpoint of
    other settings, or a damaged one, is refused before anything is touched."""
    path = folder / "checkpoint.npz"
    if not path.exists():
        return None
    try:
        with np.load(path) as f:
            generation = int(f["generation"])
            population = np.array(f["population"], dtype=np.uint8)
            saved = json.loads(str(f["setup"]))
    except Exception as e:
        raise UsageError(f"{path} is damaged or truncated ({e}). Nothing was changed. Move it "
                         f"away to resume from nothing, or pass --fresh to start over.") from None
    # Compare setting by setting; a setting added since the checkpoint was written counts
    # as the value runs had before it (BEFORE_RECORDED).
    flat = lambda d: {**{k: v for k, v in d.items() if k != "physics"},
                      **{f"physics.{k}": v for k, v in d["physics"].items()}}
    mine, saved = flat(setup_dict(setup)), flat(complete(saved))
    differ = [k for k in mine if k not in NOT_COMPARED and saved.get(k) != mine[k]]
    if differ:
        lines = "; ".join(f"{k}: checkpoint {saved.get(k)!r}, command {mine[k]!r}" for k in differ)
        flags = [as_flag(k, saved[k]) for k in differ
                 if k in VALUED_FLAGS and saved.get(k) is not None]
        if flags:               # e.g. a default changed since the run began (A2's twist did)
            lines += f"; pass {' '.join(flags)} to resume it"
        raise UsageError(f"{folder} holds a run with other settings ({lines}). Run the same "
                         f"command as before to resume it, choose another --out or --seed, or "
                         f"pass --fresh to delete it and start over.")
    if population.shape != (setup.population, setup.genome_bits):
        raise UsageError(f"{path}: population of shape {population.shape}, expected "
                         f"{(setup.population, setup.genome_bits)}; pass --fresh to start over")
    if saved.get("code_version") != mine["code_version"]:
        print(f"note: {folder} was started by code version {saved.get('code_version')}, this is "
              f"{mine['code_version']}; the resumed numbers may differ from an uninterrupted run")
    return generation, population


def read_stats(path: Path) -> list:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or tuple(rows[0]) != STATS_HEADER:
        raise UsageError(f"{path}: not a stats file of this program (header {rows[:1]})")
    return rows[1:]


def say(*args):
    print(*args, flush=True)        # progress lines reach a log file as they happen


@contextlib.contextmanager
def folder_lock(folder: Path):
    """Refuse a second process on the same run folder (two writers would mix their
    generations); a lock left by a process that no longer exists is taken over."""
    lock = folder / "running.lock"
    try:
        other = int(lock.read_text())
        os.kill(other, 0)                       # raises if no such process
    except (FileNotFoundError, ValueError, ProcessLookupError):
        pass
    except PermissionError:                     # exists, owned by someone else
        raise UsageError(f"{folder} is being run by process {other}; wait for it or stop it") from None
    else:
        if other != os.getpid():
            raise UsageError(f"{folder} is being run by process {other}; wait for it or stop it "
                             f"(then run the same command again to resume)")
    lock.write_text(str(os.getpid()))
    try:
        yield
    finally:
        lock.unlink(missing_ok=True)


def run_replication(setup: Setup, folder: Path, map_fn, log=say):
    """Evolve one replication in `folder`, resuming from its checkpoint if there is one."""
    folder.mkdir(parents=True, exist_ok=True)
    with folder_lock(folder):
        _run_replication(setup, folder, map_fn, log)


def _run_replication(setup: Setup, folder: Path, map_fn, log):
    (folder / "genomes").mkdir(exist_ok=True)
    start = read_checkpoint(folder, setup)
    stats_path = folder / "stats.csv"
    done = 0 if start is None else start[0]
    rows = [r for r in read_stats(stats_path) if int(r[0]) < done]   # drop rows past the checkpoint
    write_atomic(stats_path, lambda f: f.write(_csv_text([STATS_HEADER] + rows)))
    if start is None:           # a resumed run keeps the record of the code that started it
        write_atomic(folder / "config.json",
                     lambda f: f.write(json.dumps(setup_dict(setup), indent=2).encode()))
    if done >= setup.generations:
        log(f"{setup.exp} seed {setup.seed}: already complete ({done} generations)")
        return
    if start is not None:
        log(f"{setup.exp} seed {setup.seed}: resuming at generation {done}")
    t_start, first = time.time(), done
    tick = [time.time()]

    def on_generation(generation, population, results, children):
        fits = np.array([r[0] for r in results], dtype=float)
        best = int(ga.select(fits, 1)[0])
        genome = population[best]
        tests = list(map_fn(functools.partial(test_one, genome=genome, setup=setup),
                            range(setup.test_trials)))
        success = 100.0 * sum(tests) / setup.test_trials
        seconds = time.time() - tick[0]
        tick[0] = time.time()
        save_genome(folder / "genomes" / f"gen-{generation:04d}.npz", genome, setup, generation,
                    fits[best], success)
        row = [generation, f"{fits[best]:.0f}", f"{fits.mean():.1f}", results[best][1],
               f"{success:.1f}", f"{seconds:.1f}"]
        with open(stats_path, "ab") as f:
            f.write(_csv_text([row]))
        write_atomic(folder / "checkpoint.npz",
                     lambda f: np.savez(f, generation=generation + 1, population=children,
                                        setup=json.dumps(setup_dict(setup))))
        left = (time.time() - t_start) / (generation + 1 - first) * (setup.generations - generation - 1)
        log(f"{setup.exp} seed {setup.seed} gen {generation} ({generation + 1}/{setup.generations} done)  "
            f"best {fits[best]:.0f}  mean {fits.mean():.0f}  grasps {results[best][1]}/{setup.trials}  "
            f"test {success:.0f}%  {seconds:.1f}s  left ~{_duration(left)}")

    ga.evolve(functools.partial(evaluate, setup=setup), setup.genome_bits, setup.generations,
              setup.seed, ga.GA(setup.population, setup.parents, setup.mutation, setup.elitism),
              map=map_fn, start=start, on_generation=on_generation)


def _csv_text(rows) -> bytes:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue().encode()


def _duration(seconds: float) -> str:
    m = int(seconds // 60)
    return f"{m // 60}h{m % 60:02d}m" if m >= 60 else f"{m}m{int(seconds % 60):02d}s"


# ----------------------------------------------------------------------------------------
# Looking at results: replay, figures 4/7/10, snapshots (5, 8), trajectories (11)
# ----------------------------------------------------------------------------------------
def replay(path, exp: str | None, n_trials: int | None, gui: bool, log=say) -> float:
    genome, saved = load_genome(path)
    setup = setup_from_dict(saved)
    if exp is not None and exp != setup.exp:
        raise UsageError(f"{path} is a genome of experiment {setup.exp}, not {exp}; "
                         f"drop --exp or pass --exp {setup.exp}")
    if genome.size != setup.genome_bits:
        raise UsageError(f"{path}: genome of {genome.size} bits, experiment {setup.exp} needs "
                         f"{setup.genome_bits}")
    n = n_trials or setup.test_trials
    world = World(setup.physics, gui=gui)
    if gui:
        world.client.configureDebugVisualizer(pybullet.COV_ENABLE_Y_AXIS_UP, 1)
        world.client.resetDebugVisualizerCamera(2.6, 200.0, -25.0, (0.6, 0.4, 0.0))
    net = controller_for(setup, genome)
    grasps = held = 0
    turned = []                         # (yaw at the start, at the end) of each grasped bar
    for k, trial in enumerate(test_trials(setup.exp, max(n, setup.test_trials))[:n]):
        net.reset()
        out = run_trial(world, net, trial, setup.steps, setup.remove_at, setup.experiment.sensors)
        grasps += out.gp(setup.gp)
        held += out.gp("held")
        end_yaw = f" -> {out.yaw:5.1f}" if trial.shape == "bar" else ""
        log(f"trial {k:3d}  {trial.shape:6s} size {', '.join(f'{s:.3f}' for s in trial.size)}  "
            f"density {trial.density:5.0f}  yaw {trial.yaw_deg:5.1f}{end_yaw}  at ({trial.x:.2f}, "
            f"{trial.z:.2f})  -> {'GRASPED' if out.gp(setup.gp) else 'missed '}  height "
            f"{out.height:.3f}  NC {out.nc(setup.nc)}  {'held' if out.held else 'not held'} "
            f"after the plane went")
        if trial.shape == "bar" and out.gp(setup.gp):
            turned.append((trial.yaw_deg, out.yaw))
    rate = 100.0 * grasps / n
    log(f"success {grasps}/{n} = {rate:.1f}% (--gp {setup.gp}); grasped at the end and held at "
        f"every step after the plane went (--gp held): {held}/{n}")
    if turned:                          # §4.2: are bars turned to a preferred orientation?
        (mean0, r0), (mean1, r1) = (axial_mean(list(yaws)) for yaws in zip(*turned))
        log(f"the {len(turned)} grasped bars' yaw (deg): at the start mean {mean0:.0f}, "
            f"concentration {r0:.2f}; at the end mean {mean1:.0f}, concentration {r1:.2f} "
            f"(0: any orientation, 1: all alike)")
    return rate


def axial_mean(yaws_deg) -> tuple:
    """(mean, concentration) of orientations that repeat every 180 deg, such as a bar's yaw:
    the mean of the doubled angles as unit vectors, halved back; the concentration is that
    mean vector's length, 0 for orientations spread evenly, 1 for all the same."""
    doubled = np.radians(2.0 * np.asarray(yaws_deg, dtype=float))
    c, s = np.cos(doubled).mean(), np.sin(doubled).mean()
    return half_turn(float(np.degrees(np.arctan2(s, c)) / 2.0)), float(np.hypot(c, s))


def half_turn(deg: float) -> float:
    """`deg` as an orientation in [0, 180) (a tiny negative angle % 180 gives 180.0)."""
    deg %= 180.0
    return 0.0 if deg >= 180.0 else deg


class Replication(NamedTuple):
    name: str                   # its folder, seed-<S>
    generations: list
    success: list               # % of the test trials, each generation's best (Figures 4, 7, 10)
    seconds: float              # the time all its generations took
    planned: int                # the generations it was started for (config.json)


def planned_generations(folder: Path, done: int) -> int:
    """The generations a replication was started for, from its config.json (`done`, the ones
    it has, where there is none), so that an unfinished run is shown as unfinished."""
    path = folder / "config.json"
    if not path.exists():
        return done
    try:
        return int(json.loads(path.read_text())["generations"])
    except (ValueError, KeyError, TypeError) as e:
        raise UsageError(f"{path}: not a replication's config.json ({e!r}); it should be the "
                         f"JSON a run writes, with \"generations\": N") from None


def replications(out_dir: Path, exp: str) -> list:
    """Every replication of `exp` under `out_dir` that has finished a generation."""
    curves = []
    def by_seed(folder):                 # seed-2 before seed-10
        number = folder.name.removeprefix("seed-")
        return (int(number), "") if number.isdigit() else (math.inf, folder.name)
    for folder in sorted((out_dir / exp).glob("seed-*"), key=by_seed):
        rows = read_stats(folder / "stats.csv")
        if rows:
            curves.append(Replication(folder.name, [int(r[0]) for r in rows],
                                      [float(r[4]) for r in rows], sum(float(r[5]) for r in rows),
                                      planned_generations(folder, len(rows))))
    if not curves:
        raise UsageError(f"no stats.csv under {out_dir / exp}/seed-*/: run "
                         f"`python grasp.py --exp {exp} --out {out_dir}` first")
    return curves


def means(curves) -> list:
    """The mean success curves to report, as (replications, curve) pairs: the mean of all the
    replications over the generations they all have, then, where two or more ran further,
    the mean of those that got furthest. The first is the paper's thick line cut short; the
    second goes further but over fewer runs, and those may be the ones that were kept going.
    One replication that ran further gets no mean of its own: it is its own line already."""
    shortest = min(len(c.success) for c in curves)
    found = [(len(curves), np.mean([c.success[:shortest] for c in curves], axis=0))]
    longest = max(len(c.success) for c in curves)
    done = [c.success for c in curves if len(c.success) == longest]
    if longest > shortest and len(done) > 1:
        found.append((len(done), np.mean(done, axis=0)))
    return found


def how_many(n: int, every: bool) -> str:
    """How a mean names its replications, in the summary and the figure alike: 'all 3
    replications' (or 'both replications') when it takes every one, 'the 2 replications'
    (or 'the 1') otherwise."""
    if every and n == 2:
        return "both replications"
    return f"{'all' if every and n > 1 else 'the'} {n} replication{'s' * (n != 1)}"


def summary(out_dir: Path, exp: str) -> str:
    """The figures the paper reports (§4: the best replication's best, and the best of the
    mean over replications), for the README's table, one line per replication."""
    curves = replications(out_dir, exp)
    lines = []
    for name, gens, success, seconds, planned in curves:
        last = success[-10:]
        of = f" of {planned}" if planned > len(gens) else ""
        lines.append(f"{name}: {len(gens)}{of} generations in {seconds / 60:.0f} min, best "
                     f"{max(success):.0f}% (generation {gens[int(np.argmax(success))]}), last "
                     f"{len(last)} {min(last):.0f}-{max(last):.0f}% (mean {np.mean(last):.1f}%), "
                     f"mean over all {np.mean(success):.1f}%")
    for k, (n, mean) in enumerate(means(curves)):
        lines.append(f"mean of {how_many(n, every=k == 0)} over "
                     f"{'their' if n != 1 else 'its'} first {len(mean)} generations: up to "
                     f"{mean.max():.1f}% (generation {int(np.argmax(mean))}), "
                     f"{mean[-1]:.1f}% at the last")
    return "\n".join(lines)


def unfinished(curves) -> str:
    """Which replications have not yet run their planned generations, and how far each got
    ('unfinished: seed-1 17 of 100 generations'), or '' when all have: for the figure's
    title, so that one finished replication does not make the figure look finished."""
    short = [f"{c.name} {len(c.success)} of {c.planned}" for c in curves
             if len(c.success) < c.planned]
    return f"unfinished: {', '.join(short)} generations" if short else ""


def plot(out_dir: Path, exp: str) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator
    curves = replications(out_dir, exp)
    e = EXPERIMENTS[exp]
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, c in enumerate(curves):      # each replication, faintly, so the spread shows
        ax.plot(c.generations, c.success, lw=0.6, color="0.75",
                label="each replication" if k == 0 else None)
    best = max(curves, key=lambda c: max(c.success))
    ax.plot(best.generations, best.success, lw=0.8, color="k",
            label=f"best replication ({best.name})")
    found = means(curves)
    n, mean = found[0]
    ax.plot(range(len(mean)), mean, lw=2.5, color="k",
            label=f"mean of {how_many(n, every=True)}")
    if len(found) > 1:
        n, mean = found[1]
        ax.plot(range(len(mean)), mean, lw=2.5, color="0.45", ls="--",
                label=f"mean of {how_many(n, every=False)} with {len(mean)} generations")
    length = max(len(c.success) for c in curves)
    planned = max(c.planned for c in curves)
    title = f"Figure {e.figure} (§{exp}): each generation's best on the test trials"
    note = unfinished(curves)
    if note:                            # the axis runs to the end, so a partial run looks it
        title += f"\n({note})"
    # The y axis starts a little below 0 so that a replication stuck at 0% shows as a line
    # of its own rather than hiding in the x axis.
    ax.set(xlabel="generations", ylabel="% success", ylim=(-3, 101),
           xlim=(0, max(planned, length) - 1), title=title)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend(loc="best")
    path = out_dir / exp / f"figure-{e.figure}.png"
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


SHIP_MARGIN = 10.0      # points of test success a shipped controller may lose (tests/test_shipped.py)


def ship(out_dir: Path, exp: str) -> Path:
    """Copy the genome with the best test success of all replications (ties: the later
    generation) to <out>/best-<exp>.npz, the controller the project ships."""
    best = None
    for path in sorted((out_dir / exp).glob("seed-*/genomes/gen-*.npz")):
        with np.load(path) as f:
            key = (float(f["test_success"]), int(f["generation"]))
        if best is None or key > best[0]:
            best = (key, path)
    if best is None:
        raise UsageError(f"no genomes under {out_dir / exp}/seed-*/genomes/: run "
                         f"`python grasp.py --exp {exp} --out {out_dir}` first")
    if best[0][0] <= SHIP_MARGIN:        # its test (recorded - 10 points) could not fail
        raise UsageError(f"the best genome ({best[1]}) grasps only {best[0][0]:.0f}% of the test "
                         f"trials; a shipped controller must beat {SHIP_MARGIN:.0f}% so that "
                         f"tests/test_shipped.py can catch a change that breaks grasping")
    target = out_dir / f"best-{exp}.npz"
    shutil.copyfile(best[1], target)
    print(f"{best[1]}: {best[0][0]:.0f}% of the test trials -> {target}")
    return target


CAMERA = dict(eye=(1.9, 1.3, -1.9), target=(0.75, 0.25, -0.1), up=(0.0, 1.0, 0.0))
FOV_DEG = 50.0                          # vertical field of view of every picture
NEAR, FAR = 0.1, 10.0                   # m, what a picture shows lies between these


def camera_matrices(camera: dict, width: int, height: int) -> tuple:
    """PyBullet's view and projection matrices (flat, column-major) of `camera`."""
    view = pybullet.computeViewMatrix(camera["eye"], camera["target"], camera["up"])
    proj = pybullet.computeProjectionMatrixFOV(FOV_DEG, width / height, NEAR, FAR)
    return view, proj


def render(world: World, width=320, height=240, camera=CAMERA) -> np.ndarray:
    view, proj = camera_matrices(camera, width, height)
    img = world.client.getCameraImage(width, height, view, proj,
                                      renderer=pybullet.ER_TINY_RENDERER)[2]
    return np.reshape(img, (height, width, 4))[:, :, :3].astype(np.uint8)


def picture(out_png: Path, trial: Trial = Trial("cube", (0.2,), 300.0, 0.0),
            physics: Physics = EXPERIMENTS["4.1"].physics()) -> Path:
    """The counterpart of Figure 3: the arm in its initial posture beside the object (as
    §4.1 starts), seen from the front (looking along +Z) and from above."""
    from PIL import Image
    world = World(physics, visuals=True)
    world.build(trial)
    front = dict(eye=(0.6, 1.4, -3.1), target=(0.6, 0.4, 0.0), up=(0.0, 1.0, 0.0))
    above = dict(eye=(0.6, 3.4, -0.01), target=(0.6, 0.0, 0.0), up=(0.0, 0.0, 1.0))
    images = [render(world, 480, 360, camera) for camera in (front, above)]
    Image.fromarray(np.concatenate(images, axis=1)).save(out_png)
    return out_png


SNAPSHOT_VIEW = (0.0, 1.0, -0.6)   # from above and in front (-Z): an arm that swings the object
                                  # toward +Z stays in view, which CAMERA's view loses


def framing(points, away=SNAPSHOT_VIEW, nearest: float = 2.0) -> dict:
    """A camera looking from direction `away` at the middle of `points` (x, y, z), from far
    enough (but at least `nearest` m, so that a short trial is not filmed from close up)
    that all of them are in view. Points more than 2.8 m from their middle would reach
    past FAR (a distance of 2.47 radii, and the farthest point one radius beyond)."""
    points = np.asarray(points, dtype=float)
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    radius = np.linalg.norm(points - centre, axis=1).max()
    # a sphere of `radius` fits a cone of half-angle FOV/2 from radius / sin(FOV/2) away;
    # 1.15 / tan(FOV/2) is a little more, a margin round the edge of the picture
    distance = max(nearest, 1.15 * radius / math.tan(math.radians(FOV_DEG / 2)))
    eye = centre + distance * np.asarray(away) / np.linalg.norm(away)
    return dict(eye=tuple(eye), target=tuple(centre), up=(0.0, 1.0, 0.0))


def snapshots(path, out_png: Path, trial_index: int = 0, frames: int = 8) -> Path:
    """Figures 5 and 8: eight frames of one of a saved genome's test trials."""
    genome, saved = load_genome(path)
    setup = setup_from_dict(saved)
    trial = test_trials(setup.exp, max(setup.test_trials, trial_index + 1))[trial_index]
    return film(setup.physics, controller_for(setup, genome), trial, setup.steps,
                setup.remove_at, setup.experiment.sensors, out_png, frames)


def film(physics: Physics, net, trial: Trial, steps: int, remove_at: int, sensors: int,
         out_png: Path, frames: int = 8) -> Path:
    """`frames` frames of one trial of `net`, left to right, top to bottom. The camera is
    fixed for the whole trial and frames the arm's base and everywhere the hand goes (a
    first, unfilmed run of the same trial finds where that is)."""
    from PIL import Image
    world = World(physics, visuals=True)
    net.reset()
    scouting = run_trial(world, net, trial, steps, remove_at, sensors, record_path=True)
    camera = framing(scouting.path + [BASE_POSITION, (trial.x, 0.0, trial.z)])
    net.reset()
    when = set(np.linspace(0, steps - 1, frames).astype(int).tolist())
    images = []

    class Filming:                      # the trial's controller, plus a camera after each step
        step = 0

        def __call__(self, sensors):
            if Filming.step in when:
                images.append(render(world, camera=camera))
            Filming.step += 1
            return net(sensors)

    run_trial(world, Filming(), trial, steps, remove_at, sensors)
    rows = [np.concatenate(images[i:i + 4], axis=1) for i in range(0, len(images), 4)]
    Image.fromarray(np.concatenate(rows, axis=0)).save(out_png)
    return out_png


def footprint(trial: Trial) -> np.ndarray:
    """The x, z corners (closed) of a cube's or bar's outline seen from above at the start."""
    half = np.array(trial.size if trial.shape == "bar" else trial.size * 3) / 2   # cube: side x3
    turn = np.reshape(pybullet.getMatrixFromQuaternion(
        pybullet.getQuaternionFromEuler((0.0, math.radians(trial.yaw_deg), 0.0))), (3, 3))
    corners = [(sx * half[0], 0.0, sz * half[2])
               for sx, sz in ((1, 1), (1, -1), (-1, -1), (-1, 1), (1, 1))]
    return np.array([turn @ c for c in corners])[:, [0, 2]] + (trial.x, trial.z)


def trajectory(path, out_png: Path, n_trials: int = 10) -> Path:
    """Figure 11: the hand's x-z path, thin lines with the cube at random positions (its
    outline at the start in the same colour, a dot where a finger first touches it),
    thick line without any object."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    genome, saved = load_genome(path)
    setup = setup_from_dict(saved)
    world = World(setup.physics)
    net = controller_for(setup, genome)
    fig, ax = plt.subplots(figsize=(5.5, 6))
    trials = draw_trials("4.3", np.random.default_rng([TEST_SEED, 11]), n_trials)
    for k, trial in enumerate(trials + [None]):
        net.reset()
        out = run_trial(world, net, trial, setup.steps, setup.remove_at,
                        setup.experiment.sensors, record_path=True)
        xyz = np.array(out.path)
        colour = "k" if trial is None else plt.cm.tab10(k % 10)
        ax.plot(xyz[:, 0], xyz[:, 2], color=colour, lw=2.5 if trial is None else 0.8)
        if trial is not None:
            ax.plot(*footprint(trial).T, color=colour, lw=0.8, alpha=0.6)
            if out.first_touch >= 0:
                ax.plot(*xyz[out.first_touch, [0, 2]], "o", color=colour, ms=4)
    ax.add_patch(plt.Rectangle((0.75, -0.5), 0.5, 1.0, fill=False, ls="--", color="0.5"))
    ax.set(xlabel="x (m)", ylabel="z (m)", aspect="equal",    # dashed: §4.3's area
           title="Figure 11: hand (palm) path; thick: no object\n"
                 "outline: the cube at the start; dot: a finger first touches it")
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    plt.close(fig)
    return out_png


# ----------------------------------------------------------------------------------------
# Command line
# ----------------------------------------------------------------------------------------
QUICK = dict(population=20, trials=4, test_trials=10, generations=15)
# --quick: NOT the paper's scale. A small population on few trials, to watch evolution
# work (fitness rising, first grasps) in a few minutes on 2 cores.


def positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a number of at least 1, got {value}")
    return value


def at_least(low: float, inclusive: bool = True):
    """An argparse type: a number >= low (> low if not inclusive), refused clearly otherwise."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or value < low or (value == low and not inclusive):
            raise argparse.ArgumentTypeError(
                f"expected a number {'at least' if inclusive else 'above'} {low:g}, got {text}")
        return value
    return parse


def parser() -> argparse.ArgumentParser:
    table = "\n".join(f"  {k}: {e.title}; {e.trials} trials x {e.steps} steps (plane removed "
                      f"after {e.remove_at}), {e.generations} generations, {e.sensors} contact "
                      f"sensors, {e.hidden} internal neurons, Figure {e.figure}; paper: "
                      f"{e.paper_result}" for k, e in EXPERIMENTS.items())
    p = argparse.ArgumentParser(
        prog="grasp.py", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Bianco & Nolfi (2004): evolve a neural controller that grasps objects "
                    "with a simulated arm, using touch and joint-angle sensors only.",
        epilog=f"experiments (paper's scale unless overridden):\n{table}\n\n"
               f"examples:\n  python grasp.py --exp 4.1 --quick\n  python grasp.py --exp 4.2\n"
               f"  python grasp.py --exp 4.2 --plot\n"
               f"  python grasp.py --replay runs/4.2/seed-1/genomes/gen-0099.npz --gui")
    p.add_argument("--exp", choices=list(EXPERIMENTS), help="the paper's experiment (section)")
    g = p.add_argument_group("scale (defaults: the paper's, from the table below)")
    g.add_argument("--replications", type=positive, help="replications to run (paper: 10)")
    g.add_argument("--seed", type=int, default=1, help="seed of the first replication; "
                   "replication k uses seed+k (default 1)")
    g.add_argument("--generations", type=positive, help="generations per replication")
    g.add_argument("--population", type=positive, help="individuals per generation (paper: 100); "
                   "the best fifth reproduce, 5 copies each")
    g.add_argument("--trials", type=positive, help="trials per individual")
    g.add_argument("--test-trials", type=positive, help="test trials for each generation's best "
                   "(paper: 100)")
    g.add_argument("--quick", action="store_true", help="NOT the paper's scale: population 20, "
                   "4 trials, 10 test trials, 15 generations, to see evolution work in minutes")
    g.add_argument("--elitism", action="store_true", help="keep each parent unmutated among "
                   "its children (not in the paper)")
    g.add_argument("--nc", choices=NC_READINGS, default=Setup.nc, help="A5, how NC counts "
                   "touches: each new touch once (default), per step, or each finger segment "
                   "once a trial")
    g.add_argument("--gp", choices=GP_READINGS, default=Setup.gp, help="A7, when a trial counts "
                   "as grasped: the paper's test at the last step and held by the robot at every "
                   "step after the plane went (default), or the paper's test alone")
    g.add_argument("--direct-links", action="store_true", help="§4.3 only: add sensor -> motor "
                   "links beside the internal neurons (not in the paper)")
    g = p.add_argument_group("world (assumptions A1-A3 and §3.1's friction; see README)")
    g.add_argument("--gravity", type=at_least(0.0), default=Physics.gravity,
                   help=f"m/s^2 (default {Physics.gravity})")
    g.add_argument("--motor-gain", type=at_least(0.0, inclusive=False),
                   default=Physics.motor_gain,
                   help=f"1/s, speed = gain x angle error (default {Physics.motor_gain})")
    g.add_argument("--friction", type=at_least(0.0), default=Physics.friction,
                   help=f"friction coefficient of every pair of bodies (default "
                        f"{Physics.friction}, §3.1)")
    twists = ", ".join(f"{e.base_twist:g} for §{x}" for x, e in EXPERIMENTS.items())
    g.add_argument("--base-twist", type=at_least(0.0),
                   help=f"deg, the arm's base turned about its axis, which decides where the "
                        f"hand starts (A2; default {twists}); values that put the hand "
                        f"inside an object at the start are refused")
    g.add_argument("--no-wrist-collision", dest="wrist_collision", action="store_false",
                   help="let the fingers pass through the wrist's box, which a bent wrist "
                        "drives the second finger into (hand geometry; see README)")
    g.add_argument("--solver-iterations", type=positive, default=Physics.solver_iterations,
                   help=f"PyBullet's constraint solver iterations (default "
                        f"{Physics.solver_iterations}); fewer are faster but change the physics")
    g = p.add_argument_group("running")
    g.add_argument("--workers", type=positive, default=2, help="processes (default 2)")
    g.add_argument("--out", type=Path, default=Path("runs"), help="output folder (default runs/)")
    g.add_argument("--dask", metavar="ADDRESS", help="evaluate on an existing Dask cluster: the "
                   "scheduler's address, e.g. tcp://10.0.0.5:8786 (pip install -r "
                   "requirements-dask.txt; each worker needs this project, see README)")
    g.add_argument("--fresh", action="store_true", help="delete an existing run of the same "
                   "seed and start it over (otherwise a run resumes from its checkpoint)")
    g = p.add_argument_group("looking at results")
    g.add_argument("--replay", type=Path, metavar="FILE", help="run a saved genome on its "
                   "experiment's test trials and print each outcome")
    g.add_argument("--gui", action="store_true", help="with --replay: open PyBullet's window")
    g.add_argument("--plot", action="store_true", help="draw Figure 4, 7 or 10 of --exp from "
                   "the runs in --out")
    g.add_argument("--ship", action="store_true", help="copy the best genome of --exp's runs "
                   "in --out (by test success) to <out>/best-<exp>.npz")
    g.add_argument("--snapshots", type=Path, metavar="FILE", help="eight frames of one trial "
                   "of a genome (Figures 5, 8), saved as a PNG beside it")
    g.add_argument("--trajectory", type=Path, metavar="FILE", help="Figure 11: the hand's x-z "
                   "path of a §4.3 genome, saved as a PNG beside it")
    g.add_argument("--trial-index", type=int, default=0, help="which test trial --snapshots films")
    g.add_argument("--picture", type=Path, metavar="PNG", help="draw the arm in its initial "
                   "posture beside a cube (the counterpart of Figure 3)")
    return p


def setups_from(args) -> list:
    e = EXPERIMENTS[args.exp]
    scale = dict(QUICK) if args.quick else {}
    for name in ("generations", "population", "trials", "test_trials"):
        if getattr(args, name) is not None:
            scale[name] = getattr(args, name)
    population = scale.get("population", e.population)
    if population % 5:
        raise UsageError(f"--population {population}: use a multiple of 5 (the best fifth "
                         f"reproduce with 5 copies each, §3.2)")
    n = args.replications or (1 if args.quick else e.replications)
    twist = e.base_twist if args.base_twist is None else args.base_twist
    physics = Physics(gravity=args.gravity, motor_gain=args.motor_gain, friction=args.friction,
                      base_twist=twist, wrist_collision=args.wrist_collision,
                      solver_iterations=args.solver_iterations)
    if twist != e.base_twist:           # the defaults are tested (test_scripted.py)
        inside = starts_inside(physics, test_trials(args.exp, 100))
        if inside:
            raise UsageError(f"--base-twist {twist:g} puts the hand inside the object "
                             f"at the start in {len(inside)} of §{args.exp}'s 100 test trials "
                             f"(the first: trial {inside[0]}); §{args.exp}'s default "
                             f"{e.base_twist:g} leaves every object clear")
    return [Setup(exp=args.exp, seed=args.seed + k,
                  generations=scale.get("generations", e.generations), population=population,
                  parents=population // 5, trials=scale.get("trials", e.trials),
                  test_trials=scale.get("test_trials", e.test_trials), steps=e.steps,
                  remove_at=e.remove_at, physics=physics, elitism=args.elitism,
                  direct=args.direct_links, nc=args.nc, gp=args.gp) for k in range(n)]


def prepare_folder(folder: Path, fresh: bool):
    try:
        if fresh and folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as e:
        raise UsageError(f"cannot write to {folder} ({e.strerror}); choose a writable --out") from None


def stop(signum, frame):
    raise KeyboardInterrupt     # `kill PID` stops a run as cleanly as Ctrl-C does


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    signal.signal(signal.SIGTERM, stop)
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:   # started in the background by a
        signal.signal(signal.SIGINT, signal.default_int_handler)   # shell: Ctrl-C ignored
    try:
        if args.replay:
            replay(args.replay, args.exp, args.test_trials, args.gui)
        elif args.snapshots:
            out = snapshots(args.snapshots, args.snapshots.with_suffix(".snapshots.png"),
                            args.trial_index)
            print(f"wrote {out}")
        elif args.trajectory:
            print(f"wrote {trajectory(args.trajectory, args.trajectory.with_suffix('.trajectory.png'))}")
        elif args.picture:
            print(f"wrote {picture(args.picture)}")
        elif args.exp is None:
            parser().error("say which experiment: --exp 4.1, 4.2 or 4.3 (or --replay FILE)")
        elif args.plot:
            print(f"wrote {plot(args.out, args.exp)}")
            print(summary(args.out, args.exp))
        elif args.ship:
            ship(args.out, args.exp)
        else:
            run_experiment(setups_from(args), args.out, args.workers, args.fresh, args.dask)
    except UsageError as e:
        print(f"grasp.py: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\ninterrupted: the checkpoint of the last finished generation is kept; run the "
              "same command again to resume", file=sys.stderr)
        return 130
    return 0


def run_experiment(setups, out: Path, workers: int, fresh: bool, dask_address: str | None = None):
    folders = [out / s.exp / f"seed-{s.seed}" for s in setups]
    for setup, folder in zip(setups, folders):          # refuse bad checkpoints before any work
        if not fresh:
            read_checkpoint(folder, setup)
    e = EXPERIMENTS[setups[0].exp]
    if (setups[0].population, setups[0].trials) != (e.population, e.trials):
        print(f"note: not the paper's scale (population {setups[0].population}, "
              f"{setups[0].trials} trials)")
    with evaluator(workers, dask_address) as map_fn:
        for setup, folder in zip(setups, folders):
            prepare_folder(folder, fresh)
            run_replication(setup, folder, map_fn)


@contextlib.contextmanager
def evaluator(workers: int, dask_address: str | None = None):
    """The `map` that evaluations run through: plain map, a process pool, or a Dask
    cluster. All three give the same numbers (each trial rebuilds its world)."""
    if dask_address:
        try:
            from dask.distributed import Client
        except ImportError:
            raise UsageError("--dask needs Dask: pip install -r requirements-dask.txt") from None
        try:
            client = Client(dask_address, timeout=10)
        except OSError as e:
            raise UsageError(f"cannot reach a Dask scheduler at {dask_address} ({e})") from None
        try:
            yield lambda fn, items: client.gather(client.map(fn, list(items), pure=False))
        finally:
            client.close()
    elif workers == 1:
        yield map
    else:
        # Workers ignore Ctrl-C: the main process alone stops, and stops them cleanly.
        pool = multiprocessing.get_context("spawn").Pool(workers, signal.signal,
                                                         (signal.SIGINT, signal.SIG_IGN))
        try:
            # chunksize 1: genomes differ in cost (contacts), so hand them out one by one
            yield functools.partial(pool.map, chunksize=1)
        finally:
            pool.terminate()


if __name__ == "__main__":
    sys.exit(main())
