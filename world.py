"""The world of §3.1: the arm, the plane at y = 0, one object; its sensors and motors.

Read top to bottom: the paper's numbers -> what the paper leaves open about the world
(Physics) -> one trial's object (Trial) -> World (build, object, plane, the 6 and 11 contact
sensors, proprioception, motors, readouts) -> the scripted controllers that prove a grasp
is possible. `robot.urdf` is the arm itself. Section numbers (§) are the paper's; A1..A7
are the readings listed in the README where the paper is silent or garbled.

Frame: the paper's own. Y is up, the plane is y = 0, metres, kilograms, seconds, radians.
"""
from __future__ import annotations

import contextlib
import ctypes
import functools
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def quiet():
    """Silence what PyBullet's C code prints on the process's own output (its build time on
    import, "argv[0]=" on connecting, from every worker too), which Python's print and
    redirection cannot reach: file descriptors 1 and 2 go to /dev/null meanwhile."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    try:
        yield
    finally:
        ctypes.CDLL(None).fflush(None)      # what C buffered goes to /dev/null too
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved + [null]:
            os.close(fd)


with quiet():
    import pybullet
    from pybullet_utils.bullet_client import BulletClient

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
# The pairs of robot parts that can touch each other within the joint ranges (§4.3's
# "contacts with other parts of the robot itself"): over 60,000 random postures (ranges
# widened by 3 deg, as far as the soft limits give) these came within 5 cm of each other
# and no other pair of the 36 that are not parent and child did; tests/test_world.py checks
# it. With Physics.near_pairs_only the others are never tested for collision at all (the
# same physics, and no fewer instructions: RESULTS.md, engine settings).
SELF_CONTACT_PAIRS = ((CYLINDER1, CYLINDER2), (CYLINDER2, PALM), (CYLINDER2, PHALANX),
                      (CYLINDER2, FINGER2), (WRIST, FINGER1), (WRIST, PHALANX),
                      (WRIST, FINGER2), (PALM, PHALANX), (FINGER1, FINGER2),
                      (PHALANX, FINGER2))
CONTACT_TOLERANCE = 1e-3                # m: a manifold point farther apart than this is not
                                        # a touch (Bullet keeps points up to 2 cm away)

# Rows of pybullet.getContactPoints, by name (its documentation's order).
C_BODY_A, C_BODY_B, C_LINK_A, C_LINK_B, C_POS_A, C_POS_B, C_DISTANCE = 1, 2, 3, 4, 5, 6, 8


@dataclass(frozen=True)
class Physics:
    """What the paper leaves open about the world (README, assumptions; RESULTS.md)."""
    gravity: float = 0.25       # m/s^2 along -Y. A1: the number is lost ("m/ds 2")
    motor_gain: float = 10.0    # 1/s, motor speed = gain x (desired - current angle). A3
    friction: float = 0.7       # every pair of bodies (§3.1); each body gets sqrt(0.7), as
                                # Bullet multiplies the two bodies' coefficients
    self_collision: bool = True  # robot parts collide with each other (§4.3)
    wrist_collision: bool = True  # the fingers collide with the wrist's box too (hand geometry)
    solver_iterations: int = 30  # PyBullet's constraint solver (its default: 50). Engine
                                # setting, chosen for speed on equivalence tests (README, Speed)
    near_pairs_only: bool = False  # test self-collision only in SELF_CONTACT_PAIRS (the other
                                # pairs cannot meet, tests/test_engine.py); no faster, an option
    base_twist: float = 195.0   # deg, the base turned about BASE_AXIS. A2: Figure 3 is lost.
                                # §4.3's; §4.1 and §4.2 run at Experiment.base_twist, 210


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
        with quiet():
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
        self._link_states = functools.partial(pybullet.getLinkStates, physicsClientId=cid)

    def build(self, trial: Trial | None):
        c, ph = self.client, self.physics
        c.resetSimulation()
        c.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP, deterministicOverlappingPairs=1,
                                    numSolverIterations=ph.solver_iterations)
        c.setGravity(0.0, -ph.gravity, 0.0)                  # Y is up (SPEC, §3.1)
        flags = pybullet.URDF_USE_SELF_COLLISION if ph.self_collision else 0
        self.robot = c.loadURDF(str(URDF), BASE_POSITION, base_orientation(ph.base_twist),
                                useFixedBase=True, flags=flags)
        if ph.self_collision and ph.near_pairs_only:     # test only the pairs that can meet
            for a in range(-1, len(JOINTS)):
                for b in range(a + 1, len(JOINTS)):
                    if (a, b) not in SELF_CONTACT_PAIRS:
                        c.setCollisionFilterPair(self.robot, self.robot, a, b, 0)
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
        scaled = [(a - lo) / s for a, lo, s in zip(angles, self.lower, self.span)]
        return [0.0 if v <= 0.0 else 1.0 if v >= 1.0 else v for v in scaled]   # clipped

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
        cyl = [1.0 if l in touching else 0.0 for l in (CYLINDER1, CYLINDER2, PALM)]
        finger_points = [(l, p) for l, p in points if l in FINGER_LINKS]
        if not finger_points:                                    # the fingers touch nothing
            return cyl + [0.0] * 8
        interior = {l: 0.0 for l in FINGER_LINKS}
        exterior = {l: 0.0 for l in FINGER_LINKS}
        tip = {PHALANX: 0.0, FINGER2: 0.0}
        # Each touched segment's world-to-link transform, once; [4], [5]: the link frame's
        # world position and orientation. (The transforms are plain maths that need no
        # client: called directly, they skip BulletClient's lookup on every call.)
        touched = {l for l, _ in finger_points}
        states = self._link_states(self.robot, FINGER_LINKS)
        inverse = {link: pybullet.invertTransform(state[4], state[5])
                   for link, state in zip(FINGER_LINKS, states) if link in touched}
        for link, pos in finger_points:
            inv = inverse[link]
            local = pybullet.multiplyTransforms(inv[0], inv[1], pos, (0, 0, 0, 1))[0]
            if link in tip and local[1] >= FINGER_LENGTH - TIP_BAND:
                tip[link] = 1.0
            elif local[0] * INTERIOR_SIGN[link] > 0:
                interior[link] = 1.0
            else:
                exterior[link] = 1.0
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


def half_turn(deg: float) -> float:
    """`deg` as an orientation in [0, 180) (a tiny negative angle % 180 gives 180.0)."""
    deg %= 180.0
    return 0.0 if deg >= 180.0 else deg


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
