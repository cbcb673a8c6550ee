"""Bianco & Nolfi (2004): evolving a tactile grasping controller for a 6+3 DOF arm.

Read top to bottom: constants of the paper -> the world (arm, plane, object) ->
sensors and motors -> one trial (§3.2's four steps) -> fitness -> experiments -> command
line. `robot.urdf` is the arm, `network.py` the controller, `ga.py` the genetic
algorithm. Section numbers (§) are the paper's; A1..A6 are the decisions listed in
SPEC.md and the README where the paper is silent or garbled.

Frame: the paper's own. Y is up, the plane is y = 0, metres, kilograms, seconds, radians.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

# ----------------------------------------------------------------------------------------
# The paper's numbers (§3.1, §3.2)
# ----------------------------------------------------------------------------------------
URDF = Path(__file__).resolve().with_name("robot.urdf")
BASE_POSITION = (0.0, 1.15, 0.0)        # m, first element anchored here (§3.1)
BASE_AXIS = (0.0, -0.86, -0.5)          # its long axis (§3.1)
BASE_TWIST_DEG = 225.0                  # A2: twist about that axis, not in the text; puts the
                                        # open hand above-left of the object (README, Figure 3)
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
    gravity: float = 0.5        # m/s^2 along -Y. A1: the number is lost ("m/ds 2"). SPEC's
                                # 0.98 leaves the 10 Nm shoulder unable to lift anything at
                                # x = 1 m (it needs ~21 Nm there); 0.5 is the largest value
                                # tried at which the scripted grasps lift their objects (README).
    motor_gain: float = 10.0    # 1/s, speed = gain * (desired - current). A3: not given.
    friction: float = 0.7       # pair coefficient (§3.1); Bullet multiplies the two bodies'
                                # coefficients, so each body gets sqrt(0.7).
    self_collision: bool = True  # robot parts collide with each other (§4.3)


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
def base_orientation(twist_deg: float = BASE_TWIST_DEG):
    """Quaternion taking the URDF's +Y onto BASE_AXIS, then twisting about it (A2)."""
    axis = np.asarray(BASE_AXIS) / np.linalg.norm(BASE_AXIS)
    tilt = math.atan2(axis[2], axis[1])          # rotation about X taking +Y onto the axis
    q_tilt = pybullet.getQuaternionFromEuler((tilt, 0.0, 0.0))
    q_twist = pybullet.getQuaternionFromEuler((0.0, math.radians(twist_deg), 0.0))
    return pybullet.multiplyTransforms((0, 0, 0), q_tilt, (0, 0, 0), q_twist)[1]


class World:
    """One PyBullet client with the arm, the plane and the trial's object.

    `reset(trial)` rebuilds everything from nothing (resetSimulation), so a trial never
    depends on what the client simulated before it (tests/test_world.py checks this).
    """

    def __init__(self, physics: Physics = Physics(), gui: bool = False, visuals: bool = False):
        self.physics = physics
        self.gui = gui
        self.visuals = visuals or gui           # object colours are only needed to look at it
        self.client = BulletClient(pybullet.GUI if gui else pybullet.DIRECT)
        self.robot = self.plane = self.object = None
        self.build(None)
        info = [self.client.getJointInfo(self.robot, j) for j in range(len(JOINTS))]
        assert tuple(i[1].decode() for i in info) == JOINTS, "robot.urdf joint order changed"
        self.lower = [i[8] for i in info]
        self.upper = [i[9] for i in info]
        self.span = [u - l for l, u in zip(self.lower, self.upper)]
        self.joint_ids = list(range(len(JOINTS)))
        self.forces = [MAX_TORQUE] * len(JOINTS)

    def build(self, trial: Trial | None):
        c, ph = self.client, self.physics
        c.resetSimulation()
        c.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP, deterministicOverlappingPairs=1)
        c.setGravity(0.0, -ph.gravity, 0.0)                  # Y is up (SPEC, §3.1)
        flags = pybullet.URDF_USE_SELF_COLLISION if ph.self_collision else 0
        self.robot = c.loadURDF(str(URDF), BASE_POSITION, base_orientation(),
                                useFixedBase=True, flags=flags)
        plane_shape = c.createCollisionShape(pybullet.GEOM_PLANE, planeNormal=(0, 1, 0))
        self.plane = c.createMultiBody(0.0, plane_shape)
        mu = math.sqrt(ph.friction)
        for link in range(-1, len(JOINTS)):
            c.changeDynamics(self.robot, link, lateralFriction=mu)
        for link in FINGER_LINKS:                            # bullet3 #1936: anchors help
            c.changeDynamics(self.robot, link, frictionAnchor=1)
        c.changeDynamics(self.plane, -1, lateralFriction=mu)
        for j, angle in enumerate(INITIAL_POSTURE_DEG):      # §3.2 initial posture, at rest
            c.resetJointState(self.robot, j, math.radians(angle), 0.0)
        self.object = None if trial is None else self.add_object(trial)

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
        return [s[0] for s in self.client.getJointStates(self.robot, self.joint_ids)]

    def proprioception(self, angles) -> list:
        """9 joint angles, each normalised to [0, 1] over its range (§3.2)."""
        return [min(1.0, max(0.0, (a - lo) / s))
                for a, lo, s in zip(angles, self.lower, self.span)]

    def touches(self):
        """(links of the robot touching anything, finger links touching the object, points).

        One getContactPoints call per step; points are (link, world position) for the
        robot's side of each contact, for the §4.3 sensor regions.
        """
        touching, on_object, points = set(), set(), []
        robot, obj = self.robot, self.object
        for row in self.client.getContactPoints(bodyA=robot):
            if row[C_DISTANCE] > CONTACT_TOLERANCE:
                continue
            for body, link, pos, other in ((row[C_BODY_A], row[C_LINK_A], row[C_POS_A], row[C_BODY_B]),
                                           (row[C_BODY_B], row[C_LINK_B], row[C_POS_B], row[C_BODY_A])):
                if body == robot:
                    touching.add(link)
                    points.append((link, pos))
                    if other == obj and link in FINGER_LINKS:
                        on_object.add(link)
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
        gain = self.physics.motor_gain
        speeds = []
        for out, a, lo, s in zip(outputs, angles, self.lower, self.span):
            v = gain * (lo + out * s - a)
            speeds.append(MAX_SPEED if v > MAX_SPEED else -MAX_SPEED if v < -MAX_SPEED else v)
        self.client.setJointMotorControlArray(self.robot, self.joint_ids, pybullet.VELOCITY_CONTROL,
                                              targetVelocities=speeds, forces=self.forces)

    def object_height(self) -> float:
        return self.client.getBasePositionAndOrientation(self.object)[0][1]


# ----------------------------------------------------------------------------------------
# One trial (§3.2): sense, think, act, step; plane removed after `remove_at` steps
# ----------------------------------------------------------------------------------------
@dataclass
class Outcome:
    grasped: int                # GP of this trial: 1 or 0 (§3.2)
    touches: int                # NC of this trial (A5: finger segments on the object, per step)
    height: float               # object centre's y at the end, m
    path: list = field(default_factory=list)   # palm positions per step, if asked for


def run_trial(world: World, controller, trial: Trial, steps: int, remove_at: int,
              sensors: int = 6, record_path: bool = False) -> Outcome:
    """Run one trial of `controller` (sensor list -> 9 outputs in [0, 1]) on `trial`."""
    world.build(trial)
    nc = 0
    on_object = set()
    path = []
    for step in range(steps):
        if step == remove_at:
            world.remove_plane()                                     # §3.2
        angles = world.joint_angles()                                # (1) sense
        touching, on_object, points = world.touches()
        if sensors == 6:
            contact = [1.0 if l in touching else 0.0 for l in CONTACT_LINKS_6]
        else:
            contact = world.contact_sensors_11(touching, points)
        outputs = controller(world.proprioception(angles) + contact)  # (2) think
        world.act(outputs, angles)                                   # (3) act
        world.client.stepSimulation()                                # (4) step
        if record_path:
            path.append(world.client.getLinkState(world.robot, PALM)[4])
        nc += len(on_object)
    _, on_object, _ = world.touches()                                # judged at the end
    height = world.object_height()
    grasped = int(height >= GRASP_HEIGHT and bool(on_object))
    return Outcome(grasped, nc, height, path)


def fitness(grasps: int, touches: int) -> int:
    """§3.2: fitness = GP * 10000 + NC, summed over an individual's trials."""
    return grasps * 10000 + touches


# ----------------------------------------------------------------------------------------
# A hand-written controller: a timed sequence of desired angles (the proof that a grasp
# is physically possible, tests/test_scripted.py; and a template for driving the arm)
# ----------------------------------------------------------------------------------------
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
