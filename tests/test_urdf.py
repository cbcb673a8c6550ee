"""robot.urdf against §3.1: sizes, masses, inertias, joint names, ranges, effort, velocity."""
import math
import xml.etree.ElementTree as ET

import pytest

import world

ROOT = ET.parse(world.URDF).getroot()
LINKS = {l.get("name"): l for l in ROOT.findall("link")}
JOINTS = {j.get("name"): j for j in ROOT.findall("joint")}

# §3.1: (shape, size or (radius, length), mass)
PAPER_LINKS = {
    "box1": ("box", (0.25, 0.15, 0.25), 4.6), "box2": ("box", (0.25, 0.15, 0.25), 4.6),
    "box3": ("box", (0.25, 0.15, 0.25), 4.6),
    "cylinder1": ("cylinder", (0.125, 0.5), 12.3), "cylinder2": ("cylinder", (0.125, 0.5), 12.3),
    "palm": ("cylinder", (0.125, 0.1), 2.5),
    "finger1": ("box", (0.05, 0.20, 0.20), 1.0), "phalanx": ("box", (0.05, 0.20, 0.25), 1.25),
    "finger2": ("box", (0.05, 0.20, 0.20), 1.0),
}
PAPER_JOINTS = {  # §3.1: range in radians
    "R_Joint1": (-math.pi / 2, math.pi / 2), "R_Joint2": (-math.pi / 2, math.pi / 2),
    "R_Joint3": (0.0, math.pi), "E_Joint1": (0.0, math.pi / 2), "E_Joint2": (0.0, math.pi / 2),
    "E_Joint3": (0.0, math.pi / 2), "O_Joint": (-math.pi / 10, math.pi / 6),
    "o_joint": (0.0, math.pi / 2), "P_Joint": (-math.pi / 10, math.pi / 4),
}


def floats(text):
    return tuple(float(v) for v in text.split())


@pytest.mark.parametrize("name", PAPER_LINKS)
def test_link_shape_and_mass(name):
    shape, size, mass = PAPER_LINKS[name]
    link = LINKS[name]
    assert float(link.find("inertial/mass").get("value")) == pytest.approx(mass)
    for tag in ("visual", "collision"):
        geometry = link.find(f"{tag}/geometry/{shape}")
        assert geometry is not None, f"{name} {tag} is not a {shape}"
        if shape == "box":
            assert floats(geometry.get("size")) == pytest.approx(size)
        else:
            assert (float(geometry.get("radius")), float(geometry.get("length"))) == pytest.approx(size)


@pytest.mark.parametrize("name", PAPER_LINKS)
def test_inertia_is_that_of_the_solid_shape(name):
    shape, size, m = PAPER_LINKS[name]
    if shape == "box":
        x, y, z = size
        expected = (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
    else:  # cylinder along the link's Y
        r, length = size
        side = m * (3 * r * r + length * length) / 12
        expected = (side, m * r * r / 2, side)
    inertia = LINKS[name].find("inertial/inertia")
    got = tuple(float(inertia.get(k)) for k in ("ixx", "iyy", "izz"))
    assert got == pytest.approx(expected, rel=1e-5)


def test_joint_names_order_and_paper_ranges():
    assert tuple(JOINTS) == world.JOINTS
    for name, (low, high) in PAPER_JOINTS.items():
        limit = JOINTS[name].find("limit")
        assert float(limit.get("lower")) == pytest.approx(low, abs=1e-6)
        assert float(limit.get("upper")) == pytest.approx(high, abs=1e-6)
        assert float(limit.get("effort")) == pytest.approx(10.0)                 # Nm, §3.1
        assert float(limit.get("velocity")) == pytest.approx(math.radians(500), rel=1e-4)
    assert [tuple(map(math.radians, r)) for r in world.JOINT_RANGES_DEG] == pytest.approx(
        [PAPER_JOINTS[n] for n in world.JOINTS], abs=1e-6)


def test_axes_r_about_y_e_about_z():
    for name, joint in JOINTS.items():
        axis = floats(joint.find("axis").get("xyz"))
        if name.startswith("R_"):
            assert axis == (0, 1, 0)
        else:
            assert abs(axis[2]) == 1 and axis[:2] == (0, 0)


def test_base_axis_and_position():
    import numpy as np
    import pybullet
    q = world.base_orientation(world.Physics().base_twist)
    m = np.array(pybullet.getMatrixFromQuaternion(q)).reshape(3, 3)
    axis = np.array(world.BASE_AXIS) / np.linalg.norm(world.BASE_AXIS)
    assert m[:, 1] == pytest.approx(axis, abs=1e-6)       # local +Y along (0, -0.86, -0.5)
    assert world.BASE_POSITION == (0.0, 1.15, 0.0)
