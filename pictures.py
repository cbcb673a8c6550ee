"""Pictures of the arm, rendered by PyBullet: the counterpart of Figure 3 (`picture`) and
Figures 5 and 8, eight frames of one trial (`snapshots`, `film`).

`python grasp.py --picture FILE` and `--snapshots GENOME` call these (figures.main). Like
figures.py, nothing here changes a run's numbers: a filmed trial is the same trial.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet

import grasp
from runs import UsageError, load_genome
from world import BASE_POSITION, Physics, Trial, World


CAMERA = dict(eye=(1.9, 1.3, -1.9), target=(0.75, 0.25, -0.1), up=(0.0, 1.0, 0.0))  # m: render's
                                        # default, from in front, right and above, at the object
FOV_DEG = 50.0                          # vertical field of view of every picture
NEAR, FAR = 0.1, 10.0                   # m, what a picture shows lies between these
FRAME_PIXELS = (640, 480)               # width, height each frame of Figures 5 and 8 is rendered
                                        # at, before crop_to_subject cuts it down


def camera_matrices(camera: dict, width: int, height: int) -> tuple:
    """PyBullet's view and projection matrices (flat, column-major) of `camera`."""
    view = pybullet.computeViewMatrix(camera["eye"], camera["target"], camera["up"])
    proj = pybullet.computeProjectionMatrixFOV(FOV_DEG, width / height, NEAR, FAR)
    return view, proj


def render(world: World, width=320, height=240, camera=CAMERA) -> np.ndarray:
    """The world as `camera` sees it: height x width x 3 RGB bytes (PyBullet's software
    renderer, so that no display is needed)."""
    view, proj = camera_matrices(camera, width, height)
    img = world.client.getCameraImage(width, height, view, proj,
                                      renderer=pybullet.ER_TINY_RENDERER)[2]
    return np.reshape(img, (height, width, 4))[:, :, :3].astype(np.uint8)


def picture(out_png: Path, trial: Trial = Trial("cube", (0.2,), 300.0, 0.0),
            physics: Physics = grasp.EXPERIMENTS["4.1"].physics()) -> Path:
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


def check_trial_index(k: int, n: int) -> None:
    """--trial-index K picks one of n test trials: refuse any other K, saying which exist."""
    if not 0 <= k < n:
        raise UsageError(f"--trial-index {k}: there are {n} test trials, 0 to {n - 1}")


def snapshots(path, out_png: Path, trial_index: int = 0, frames: int = 8) -> Path:
    """Figures 5 and 8: eight frames of one of a saved genome's test trials."""
    genome, saved = load_genome(path)
    setup = grasp.setup_from_dict(saved)
    check_trial_index(trial_index, setup.test_trials)
    trial = grasp.test_trials(setup.exp, setup.test_trials)[trial_index]
    return film(setup.physics, grasp.controller_for(setup, genome), trial, setup.steps,
                setup.remove_at, setup.experiment.sensors, out_png, frames)


def film(physics: Physics, net, trial: Trial, steps: int, remove_at: int, sensors: int,
         out_png: Path, frames: int = 8) -> Path:
    """`frames` frames of one trial of `net`, left to right, top to bottom. The camera is
    fixed for the whole trial and frames the arm's base and everywhere the hand goes (a
    first, unfilmed run of the same trial finds where that is); the frames are then cut to
    what moves in them and labelled with their step."""
    from PIL import Image
    world = World(physics, visuals=True)
    net.reset()
    scouting = grasp.run_trial(world, net, trial, steps, remove_at, sensors, record_path=True)
    camera = framing(scouting.path + [BASE_POSITION, (trial.x, 0.0, trial.z)])
    net.reset()
    when = set(np.linspace(0, steps - 1, frames).astype(int).tolist())
    images = []

    class Filming:                      # the trial's controller, plus a camera after each step
        step = 0

        def __call__(self, sensors):
            if Filming.step in when:
                images.append(render(world, *FRAME_PIXELS, camera=camera))
            Filming.step += 1
            return net(sensors)

    grasp.run_trial(world, Filming(), trial, steps, remove_at, sensors)
    labels = [f"step {step}" + (" (no plane)" if step >= remove_at else "")
              for step in sorted(when)]
    Image.fromarray(contact_sheet(crop_to_subject(images), labels)).save(out_png)
    return out_png


def crop_to_subject(images: list, margin: int = 16) -> list:
    """`images` (same-sized frames from one fixed camera) all cut to one box: the smallest
    that holds every pixel, in any frame, that is not the background (the first frame's
    commonest colour), plus `margin` pixels round it. The camera frames the arm's whole swing,
    so in any one frame the arm fills little of the picture; the cut keeps what moves."""
    stack = np.stack(images)
    packed = stack[0].astype(np.int64) @ (1 << 16, 1 << 8, 1)     # one integer per colour
    colours, counts = np.unique(packed, return_counts=True)
    commonest = colours[counts.argmax()]
    background = np.array([commonest >> 16, (commonest >> 8) & 255, commonest & 255])
    subject = np.any(stack != background, axis=3).any(axis=0)
    rows, cols = np.nonzero(subject)
    if rows.size == 0:                  # nothing but background: keep the frames whole
        return list(images)
    height, width = subject.shape
    top, bottom = max(rows.min() - margin, 0), min(rows.max() + margin + 1, height)
    left, right = max(cols.min() - margin, 0), min(cols.max() + margin + 1, width)
    return [image[top:bottom, left:right] for image in images]


def contact_sheet(images: list, labels: list, per_row: int = 4, gap: int = 4) -> np.ndarray:
    """Same-sized `images`, `per_row` to a row (left to right, top to bottom, as the paper's
    Figures 5 and 8 are read), each under its label on a white strip, `gap` white pixels
    between them."""
    from PIL import Image, ImageDraw, ImageFont
    height, width = images[0].shape[:2]
    font = ImageFont.load_default(size=max(12, min(24, width // 16)))
    strip = getattr(font, "size", 11) + 8       # the white band above a frame with its label
                                                # (11: the bitmap font, where Pillow lacks FreeType)
    cell = strip + height
    n_rows = -(-len(images) // per_row)
    sheet = Image.new("RGB", (per_row * width + (per_row - 1) * gap,
                              n_rows * cell + (n_rows - 1) * gap), "white")
    draw = ImageDraw.Draw(sheet)
    for i, (image, label) in enumerate(zip(images, labels)):
        left, top = (i % per_row) * (width + gap), (i // per_row) * (cell + gap)
        draw.text((left + 4, top + 3), label, fill="black", font=font)
        sheet.paste(Image.fromarray(image), (left, top + strip))
    return np.asarray(sheet)
