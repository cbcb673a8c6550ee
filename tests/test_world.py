"""The world of §3.1-§3.2: joint limits, sensors, motors, the trial, determinism."""
import functools
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pybullet
import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

import grasp
import figures
import pictures
import world

WORLD = world.World()
CUBE = world.Trial("cube", (0.2,), 300.0, 0.0)
LIMIT_TOLERANCE = math.radians(3.0)     # the solver's limits are soft: of 151 random
                                        # controllers, seed 125 overshot R_Joint2's by 2.65 deg,
                                        # the next worst by 1.66 deg


def random_controller(seed):
    """Piecewise-constant random outputs (a new target every 50 steps)."""
    rng = np.random.default_rng(seed)
    targets = rng.random((40, 9))
    step = [0]

    def controller(sensors):
        step[0] += 1
        return list(targets[(step[0] // 50) % 40])
    return controller


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1))
@example(125)                           # the worst overshoot found so far (2.65 deg)
def test_random_controllers_never_leave_the_joint_ranges(seed):
    controller = random_controller(seed)
    WORLD.build(CUBE)
    worst = 0.0
    for step in range(400):
        angles = WORLD.joint_angles()
        sensors = WORLD.proprioception(angles)
        assert all(0.0 <= s <= 1.0 for s in sensors)
        for a, lo, hi in zip(angles, WORLD.lower, WORLD.upper):
            worst = max(worst, lo - a, a - hi)
        WORLD.act(controller(sensors), angles)
        WORLD.client.stepSimulation()
    assert worst <= LIMIT_TOLERANCE, f"a joint left its range by {math.degrees(worst):.2f} deg"


def test_proprioception_matches_the_joint_angles():
    WORLD.build(None)
    values = WORLD.proprioception(WORLD.joint_angles())
    for v, deg, (lo, hi) in zip(values, world.INITIAL_POSTURE_DEG, world.JOINT_RANGES_DEG):
        assert v == pytest.approx((deg - lo) / (hi - lo), abs=1e-6)


def test_the_initial_posture_touches_nothing_and_holds_still():
    WORLD.build(CUBE)
    for _ in range(50):
        angles = WORLD.joint_angles()
        WORLD.act(world.Keyframes([(0, list(world.INITIAL_POSTURE_DEG))])(None), angles)
        WORLD.client.stepSimulation()
        touching, on_object, _ = WORLD.touches()
        assert touching == set() and on_object == set()
    drift = np.degrees(np.abs(np.array(WORLD.joint_angles()) - np.radians(world.INITIAL_POSTURE_DEG)))
    assert drift.max() < 1.0


def link_point(link, local):
    state = WORLD.client.getLinkState(WORLD.robot, link)
    return WORLD.client.multiplyTransforms(state[4], state[5], local, (0, 0, 0, 1))[0]


def poke(link, local):
    """Put a small fixed ball at a point of `link` (in its frame); step once; read sensors."""
    WORLD.build(None)
    shape = WORLD.client.createCollisionShape(pybullet.GEOM_SPHERE, radius=0.01)
    WORLD.object = WORLD.client.createMultiBody(0.0, shape, -1, link_point(link, local))
    WORLD.act([0.5] * 9, WORLD.joint_angles())
    WORLD.client.stepSimulation()
    touching, on_object, points = WORLD.touches(with_points=True)
    contact6 = [1.0 if l in touching else 0.0 for l in world.CONTACT_LINKS_6]
    return touching, on_object, contact6, WORLD.contact_sensors_11(touching, points)


CENTRES = {world.CYLINDER1: (0, 0.25, 0.12), world.CYLINDER2: (0, 0.25, 0.12),
           world.PALM: (0, 0.05, 0.12), world.FINGER1: (0, 0.1, 0.09),
           world.PHALANX: (0, 0.1, 0.115), world.FINGER2: (0, 0.1, 0.09)}


@pytest.mark.parametrize("index,link", list(enumerate(world.CONTACT_LINKS_6)))
def test_each_contact_sensor_fires_for_its_own_body_only(index, link):
    touching, on_object, contact6, _ = poke(link, CENTRES[link])
    assert contact6 == [1.0 if k == index else 0.0 for k in range(6)]
    assert on_object == ({link} if link in world.FINGER_LINKS else set())


# §4.3's 11 sensors: 3 cylinders, (interior, exterior) x (finger1, phalanx, finger2), 2 tips.
@pytest.mark.parametrize("link,local,index", [
    (world.FINGER1, (-0.03, 0.1, 0.0), 3), (world.FINGER1, (0.03, 0.1, 0.0), 4),
    (world.PHALANX, (-0.03, 0.1, 0.0), 5), (world.PHALANX, (0.03, 0.1, 0.0), 6),
    (world.FINGER2, (0.03, 0.1, 0.0), 7), (world.FINGER2, (-0.03, 0.1, 0.0), 8),
    (world.PHALANX, (0.0, 0.205, 0.0), 9), (world.FINGER2, (0.0, 0.205, 0.0), 10),
    (world.PALM, (0.0, 0.05, 0.13), 2)])
def test_eleven_sensors_tell_interior_exterior_and_tips(link, local, index):
    *_, contact11 = poke(link, local)
    assert contact11 == [1.0 if k == index else 0.0 for k in range(11)]


def test_fingers_touch_each_other_and_the_sensors_see_it():
    WORLD.build(None)
    for step in range(300):                  # close both fingers hard, curl the phalanx
        angles = WORLD.joint_angles()
        WORLD.act(WORLD.proprioception(angles)[:6] + [1.0, 1.0, 1.0], angles)
        WORLD.client.stepSimulation()
        touching, _, _ = WORLD.touches()
        if {world.PHALANX, world.FINGER2} <= touching or {world.FINGER1, world.FINGER2} <= touching:
            return
    pytest.fail(f"closed fingers never touched each other (touching: {touching})")


def test_without_a_grasp_the_object_falls_when_the_plane_goes():
    WORLD.build(CUBE)
    out = grasp.run_trial(WORLD, world.Keyframes([(0, list(world.INITIAL_POSTURE_DEG))]),
                          CUBE, steps=400, remove_at=100)
    fall = 0.5 * WORLD.physics.gravity * (300 * world.TIME_STEP) ** 2     # 1.5 s of free fall
    assert out.grasped == 0 and out.touches == 0
    assert out.height == pytest.approx(CUBE.half_height() - fall, abs=0.01)


def test_a_trial_does_not_depend_on_what_ran_before():
    a = world.Trial("sphere", (0.12,), 250.0, 10.0)
    b = world.Trial("cube", (0.17,), 450.0, 60.0, x=0.9, z=0.2)
    ctl = random_controller(5)
    first = grasp.run_trial(WORLD, random_controller(5), a, 300, 250, record_path=True)
    grasp.run_trial(WORLD, random_controller(6), b, 300, 250)
    grasp.run_trial(world.World(), ctl, b, 100, 50)
    again = grasp.run_trial(WORLD, random_controller(5), a, 300, 250, record_path=True)
    assert (first.grasped, first.touches, first.height) == (again.grasped, again.touches, again.height)
    assert first.path == again.path                              # bit-identical, every step
    fresh = grasp.run_trial(world.World(), random_controller(5), a, 300, 250, record_path=True)
    assert fresh.path == first.path


# 300 steps of the shipped §4.1 controller on its first test trial (the palm's path) and
# 200 steps of a random §4.3 network, printed in full.
ON_THIS_CPU = """
import numpy as np
import grasp, network, runs
from world import world_for
genome, saved = runs.load_genome("results/best-4.1.npz")
setup = grasp.setup_from_dict(saved)
trial = grasp.test_trials("4.1", 1)[0]
out = grasp.run_trial(world_for(setup.physics), grasp.controller_for(setup, genome), trial,
                      300, 250, record_path=True)
rng = np.random.default_rng(0)
net = network.Network(network.RECURRENT, [rng.uniform(*r) for r in network.RECURRENT.ranges()])
print(out.path, [net.step(rng.random(20)) for _ in range(200)])
"""


def test_the_numbers_do_not_depend_on_the_simd_code_numpy_picks_for_this_cpu():
    """Same seed, same numbers on any machine: NumPy runs SIMD code chosen by the CPU (with
    AVX-512, an exp that differs from the C library's in the last bit), so a controller and
    a trial must give the same numbers with that code switched off (NPY_DISABLE_CPU_FEATURES)."""
    found = np.show_config(mode="dicts")["SIMD Extensions"]["found"]
    if not found:
        pytest.skip("NumPy runs only its baseline code on this CPU: nothing to switch off")

    def run(disabled):
        env = dict(os.environ, NPY_DISABLE_CPU_FEATURES=disabled)
        return subprocess.run([sys.executable, "-c", ON_THIS_CPU], env=env, text=True, check=True,
                              capture_output=True, cwd=Path(__file__).resolve().parents[1]).stdout
    assert run("") == run(" ".join(found)), f"the numbers change with NumPy's {found} code"


@given(st.integers(0, 1000), st.integers(0, 9999))
def test_fitness_is_grasps_times_10000_plus_touches(gp, nc):
    f = grasp.fitness(gp, nc)
    assert f == gp * 10000 + nc                                  # §3.2
    assert grasp.fitness(gp + 1, 0) > grasp.fitness(gp, 9999)    # one grasp outweighs touches


def test_objects_rest_on_the_plane_with_the_papers_sizes():
    for trial, y in [(CUBE, 0.1), (world.Trial("sphere", (0.125,), 300, 0), 0.125),
                     (world.Trial("bar", (0.15, 0.15, 0.5), 150, 30), 0.075)]:
        WORLD.build(trial)
        pos, _ = WORLD.client.getBasePositionAndOrientation(WORLD.object)
        assert pos[1] == pytest.approx(y)
        assert WORLD.client.getDynamicsInfo(WORLD.object, -1)[0] == pytest.approx(trial.mass())
    with pytest.raises(ValueError, match="unknown object shape 'cone'"):
        WORLD.build(world.Trial("cone", (0.1,), 100, 0))


@settings(max_examples=20, deadline=None)
@given(st.floats(-360.0, 360.0))
def test_object_yaw_reads_back_the_bars_yaw_at_the_start(yaw):
    WORLD.build(world.Trial("bar", (0.15, 0.15, 0.5), 150, yaw))
    read = WORLD.object_yaw()
    assert 0.0 <= read < 180.0
    difference = (read - yaw) % 180.0                  # a bar at yaw and at yaw + 180 is the same
    assert min(difference, 180.0 - difference) == pytest.approx(0.0, abs=1e-6)


def test_axial_mean_treats_orientations_180_deg_apart_as_one():
    assert figures.axial_mean([30.0, 30.0, 210.0]) == pytest.approx((30.0, 1.0))
    mean, r = figures.axial_mean([10.0, 170.0])          # 20 deg apart across 0, not 160
    assert min(mean, 180.0 - mean) == pytest.approx(0.0, abs=1e-9)
    assert r == pytest.approx(math.cos(math.radians(20.0)))
    assert figures.axial_mean([0.0, 45.0, 90.0, 135.0])[1] == pytest.approx(0.0, abs=1e-12)


@functools.cache
def scripted_cube() -> grasp.Outcome:
    """The scripted grasp of CUBE at SCRIPTED_PHYSICS, run once for the tests that read it."""
    return grasp.run_trial(world.World(world.SCRIPTED_PHYSICS), world.Keyframes(world.SCRIPTED_GRASP),
                           CUBE, 800, 700)


def test_nc_onsets_count_each_new_touch_once():
    out = scripted_cube()
    assert out.grasped and 1 <= out.onsets <= 3 * 20 and out.onsets < out.touches / 10   # held for many steps
    ctl = random_controller(2)
    again = grasp.run_trial(WORLD, ctl, CUBE, 300, 250)
    assert again.onsets <= again.touches


def test_gp_held_needs_the_robot_on_the_object_after_the_plane_went():
    """--gp held (A7): the scripted grasp holds the cube at every step after the plane went;
    a cube left alone is never held; "end" is the paper's test and "held" adds to it."""
    out = scripted_cube()
    assert out.held and out.gp("end") == out.gp("held") == 1
    alone = grasp.run_trial(WORLD, random_controller(0), CUBE, 120, 100)
    assert alone.touches == 0 and not alone.held and alone.gp("held") == 0
    tossed = grasp.Outcome(grasped=1, touches=50, height=0.4, held=False)
    assert (tossed.gp("end"), tossed.gp("held")) == (1, 0)


def test_nc_segments_count_each_finger_segment_once_a_trial():
    """--nc segments: the scripted grasp touches the cube with two of the three finger
    segments, again and again (9 onsets) and for hundreds of steps, yet scores 2."""
    out = scripted_cube()
    assert out.grasped and out.segments == 2 < out.onsets < out.touches
    assert [out.nc(c) for c in grasp.NC_READINGS] == [out.onsets, out.touches, out.segments,
                                                      out.collisions]
    assert grasp.run_trial(WORLD, random_controller(0), None, 50, 40).segments == 0


def test_nc_collisions_count_a_touch_only_after_a_tenth_of_a_second_apart():
    """--nc collisions: of the scripted grasp's onsets, those that follow the same segment's
    letting go within APART_STEPS steps are the same collision. Counted again from the steps
    the trial reports: every segment's first touch counts, and each later one only after 20
    steps or more apart."""
    on_object = []
    w, script = world.World(world.SCRIPTED_PHYSICS), world.Keyframes(world.SCRIPTED_GRASP)
    out = grasp.run_trial(w, script, CUBE, 800, 700,
                          on_step=lambda step, w, i, o: on_object.append(w.touches()[1]))
    expected = 0
    for seg in world.FINGER_LINKS:
        touching = [False] + [seg in s for s in on_object[:-1]]   # what step k sensed
        run = None                                                # steps apart so far
        for k in range(1, len(touching)):
            if touching[k] and not touching[k - 1]:
                expected += run is None or run >= grasp.APART_STEPS
                run = 0
            elif not touching[k] and run is not None:
                run += 1
    assert out.collisions == expected
    assert out.segments <= out.collisions < out.onsets


def test_first_touch_is_the_step_a_finger_first_touches_the_object():
    """Figure 11's dots: cut the same trial just before first_touch and nothing has touched
    the cube yet; one step more and a finger has."""
    first = scripted_cube().first_touch
    assert 0 < first < 700
    w, script = world.World(world.SCRIPTED_PHYSICS), world.Keyframes(world.SCRIPTED_GRASP)
    assert grasp.run_trial(w, script, CUBE, first, 700).touches == 0
    script.reset()
    assert grasp.run_trial(w, script, CUBE, first + 1, 700).touches > 0
    assert grasp.run_trial(WORLD, random_controller(0), None, 50, 40).first_touch == -1


def test_holding_torques_hold_the_arm_still():
    """World.holding_torques against the simulator itself: applied as motor torques they
    keep the arm still (no motor, it falls), in the initial posture and above-left of the
    object (the scripted grasp's second pose with the wrist and fingers as at the start, so
    that no joint is at a limit and nothing touches)."""
    w = world.World()
    c, joints = w.client, w.joint_ids
    above_left = world.SCRIPTED_GRASP[1][1][:5] + (30, 0, 0, 0)
    for pose in (world.INITIAL_POSTURE_DEG, above_left):
        moved = {}
        for name, hold in (("held", True), ("free", False)):
            w.build(None)
            q = list(np.radians(pose))
            torques = w.holding_torques(q) if hold else [0.0] * len(joints)
            for j, a in enumerate(q):                # both start at rest in the pose
                c.resetJointState(w.robot, j, a, 0.0)
            c.setJointMotorControlArray(w.robot, joints, pybullet.VELOCITY_CONTROL,
                                        forces=[0.0] * len(joints))      # motors off
            for _ in range(80):
                c.setJointMotorControlArray(w.robot, joints, pybullet.TORQUE_CONTROL,
                                            forces=torques)
                c.stepSimulation()
            moved[name] = np.degrees(np.abs(np.array(w.joint_angles()) - q)).max()
        assert moved["held"] < 0.05 and moved["free"] > 1.0, moved


def test_spec_gravity_overloads_the_shoulder_near_the_object():
    """A1 (README): at SPEC's 0.98 m/s^2 the shoulder (E_Joint1) needs ~18 Nm, far above its
    10 Nm, to hold the arm above-left of the object (the scripted grasp's second pose); at
    the default gravity it needs less than 10 Nm."""
    pose = list(np.radians(world.SCRIPTED_GRASP[1][1]))
    shoulder = world.JOINTS.index("E_Joint1")
    spec = abs(world.World(world.Physics(gravity=0.98)).holding_torques(pose)[shoulder])
    ours = abs(world.World().holding_torques(pose)[shoulder])
    assert spec > 1.7 * world.MAX_TORQUE
    assert ours < world.MAX_TORQUE


@pytest.mark.parametrize("friction", [0.7, 1.0])
def test_every_pair_of_bodies_has_the_physics_friction(friction):
    """§3.1's friction is of a pair; Bullet multiplies the two bodies' coefficients, so
    each body (the object, the plane, every link of the robot) gets its square root."""
    w = world.World(world.Physics(friction=friction))
    w.build(CUBE)
    bodies = [(w.object, -1), (w.plane, -1)]
    bodies += [(w.robot, link) for link in range(-1, len(world.JOINTS))]
    for body, link in bodies:
        assert w.client.getDynamicsInfo(body, link)[1] ** 2 == pytest.approx(friction)


@pytest.mark.parametrize("wrist_collision", [True, False])
def test_a_bent_wrist_drives_the_second_finger_into_its_box_unless_told_not_to(wrist_collision):
    """Hand geometry: with E_Joint3 at 80 deg and the hand closed, the second finger lies in
    the wrist's box; the fingers collide with it by default, and not under
    --no-wrist-collision."""
    w = world.World(world.Physics(gravity=0.0, wrist_collision=wrist_collision))
    w.build(None)
    posture = list(world.INITIAL_POSTURE_DEG[:5]) + [80.0, 30.0, 90.0, 45.0]
    for joint, angle in enumerate(posture):
        w.client.resetJointState(w.robot, joint, math.radians(angle), 0.0)
    w.step()
    pairs = {(r[3], r[4]) for r in w.client.getContactPoints(w.robot, w.robot)}
    assert ((world.WRIST, world.FINGER2) in pairs) == wrist_collision


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 59), st.integers(0, 79)), min_size=1, max_size=8),
       st.integers(0, 20))
def test_the_snapshot_cut_keeps_every_moving_pixel_and_only_a_margin_more(dots, margin):
    """Figures 5 and 8 are cut to what moves in them: every frame gets the same cut, and no
    pixel that is not background, in any frame, is lost."""
    frames = []
    for row, col in dots:                       # one frame per dot, on a grey background
        frame = np.full((60, 80, 3), 150, dtype=np.uint8)
        frame[row, col] = (200, 30, 30)
        frames.append(frame)
    cut = pictures.crop_to_subject(frames, margin)
    assert len({c.shape for c in cut}) == 1
    rows, cols = zip(*dots)
    assert cut[0].shape[:2] == (min(max(rows) + margin + 1, 60) - max(min(rows) - margin, 0),
                                min(max(cols) + margin + 1, 80) - max(min(cols) - margin, 0))
    assert sum(int(np.any(c != 150, axis=2).sum()) for c in cut) == len(dots)


def test_the_contact_sheet_reads_left_to_right_then_down_under_labels():
    frames = [np.full((30, 40, 3), 10 * i, dtype=np.uint8) for i in range(6)]
    sheet = pictures.contact_sheet(frames, [f"step {i}" for i in range(6)], per_row=4, gap=2)
    strip = sheet.shape[0] // 2 - 30 - 1        # two rows of (label strip + frame), a gap of 2
    assert sheet.shape == (2 * (strip + 30) + 2, 4 * 40 + 3 * 2, 3)
    for i in range(6):                          # frame i sits in row i // 4, column i % 4
        top, left = (i // 4) * (strip + 30 + 2) + strip, (i % 4) * 42
        assert np.all(sheet[top:top + 30, left:left + 40] == 10 * i)
    assert np.any(sheet[:strip, :40] < 128)     # the first label is written in its strip
    assert np.all(sheet[-30:, 2 * 42:] == 255)  # the two empty cells stay white


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(*[st.floats(-3.0, 3.0)] * 3), min_size=1, max_size=20))
def test_the_snapshot_camera_has_every_point_in_view(points):
    """Figures 5 and 8: what `framing` is given (the hand's path, the base) is in the picture."""
    view, proj = map(np.array, pictures.camera_matrices(pictures.framing(points), 320, 240))
    clip = np.c_[np.array(points), np.ones(len(points))] @ view.reshape(4, 4) @ proj.reshape(4, 4)
    assert np.all(clip[:, 3] > 0)                                # in front of the camera
    assert np.all(np.abs(clip[:, :2] / clip[:, 3:]) <= 1.0)       # inside the frame
