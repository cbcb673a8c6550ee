"""How does a §4.3 controller miss the cubes beside its sweep? (RESULTS.md, §4.3)

studies/sweep.py found that §4.3's bests hold cubes mostly within about 0.3 m of their one
path without a cube (their strip; seed 10's is wider), and even there no more than half of
them. For each genome that studies/regions.py has measured, this script replays the same 200
cubes (the 100 test trials and 100 of --test-seed 12345) and says how each trial ended
(§3.2: the plane goes at step 700 of 800; A7: a grasp counts if the cube is at least
GRASP_HEIGHT up and touched at the end, and was touched at every step after the plane went):

    not touched   no finger touched the cube before the plane went
    not grasped   touched, but at the end the cube is below GRASP_HEIGHT or not touched
    not held      grasped at the end, but let go of at some step after the plane went
    held          what the test counts (regions.csv's "held": checked, trial by trial)

beside the cube's distance to the path (in sweep.py's bands), the side of the path it lies
on (beyond: farther from the arm in x than the path's nearest point), and what happened to
it while the plane was there: the first and last steps a finger touched it, where on the
hand it was first met (the §4.3 contact sensors it made fire then, and the palm's distance
across the plane to the cube's centre then: how far from the palm, whose path sweep.py
measures, the fingers reach), whether a finger touched it at the last step, how high its
centre rose above its resting height and how far across the plane it had been moved when the
plane went. Writes results/studies/misses.csv, a row a trial, and prints each genome's
endings inside its strip, by side, and beyond it, and how far its fingers reach; last, for
comparison, where the shipped §4.1 controller first meets its 100 test objects, which always
lie in one place. Run from the repository root after regions.py (about half a minute a
genome on one core):

    python studies/misses.py
"""
import math
import statistics
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import grasp  # noqa: E402
import runs  # noqa: E402
from figures import CONTACT_NAMES  # noqa: E402
from studies import no_arguments, read_counts, write_csv  # noqa: E402
from studies.regions import COLUMNS, CSV as REGIONS  # noqa: E402
from studies.sweep import EDGES, band_names, distance, label, nearest, sweep  # noqa: E402
from world import C_DISTANCE, C_LINK_A, C_POS_A, CONTACT_TOLERANCE, PALM, world_for  # noqa: E402

OUT = ROOT / "results" / "studies" / "misses.csv"
SHIPPED_41 = "results/best-4.1.npz"
ENDINGS = ("not touched", "not grasped", "not held", "held")
STRIP = EDGES[-1]               # m: sweep.py's last band, the strip's half width
OUTSIDE = band_names()[-1]      # that band's name, ">= 0.3 m"
RISES = (0.05, 0.15)            # m, the cube's rise: < 0.05 pushed along the plane (a 20 cm cube
                                # tipped onto its edge rises 0.04), 0.05-0.15 raised a little,
                                # >= 0.15 lifted clear (GRASP_HEIGHT is 0.15 above its rest)


def ending(out: grasp.Outcome, remove_at: int) -> str:
    """Which of ENDINGS a trial's Outcome is."""
    if out.first_touch < 0 or out.first_touch >= remove_at:
        return "not touched"
    if not out.grasped:
        return "not grasped"
    return "held" if out.held else "not held"


def meeting(world) -> str:
    """The §4.3 contact sensors (figures.CONTACT_NAMES, joined by +) that the object alone
    makes fire now: where on the hand it is touched."""
    rows = [r for r in world.client.getContactPoints(bodyA=world.robot, bodyB=world.object)
            if r[C_DISTANCE] <= CONTACT_TOLERANCE]
    fired = world.contact_sensors_11({r[C_LINK_A] for r in rows},
                                     [(r[C_LINK_A], r[C_POS_A]) for r in rows])
    return "+".join(name for name, on in zip(CONTACT_NAMES[11], fired) if on)


def replay(name: str, measured: list) -> list:
    """A row for each of `name`'s trials in regions.csv's rows `measured`: how it ended."""
    genome, saved = runs.load_genome(ROOT / name)
    setup = grasp.setup_from_dict(saved)
    path, world = sweep(setup, genome), world_for(setup.physics)
    last_on_plane = setup.remove_at - 1         # the last step before the plane goes
    rows = []
    for r in measured:
        trials = grasp.test_trials(setup.exp, setup.test_trials, int(r["test_seed"]))
        trial = trials[int(r["trial"])]
        rest = trial.half_height()              # the cube's centre on the plane, m
        seen = dict(rose=0.0, last_touch=-1)    # the cube while the plane is there

        def look(step, world, inputs, outputs):
            if step >= setup.remove_at:
                return
            (x, y, z), _ = world.client.getBasePositionAndOrientation(world.object)
            seen["rose"] = max(seen["rose"], y - rest)
            if world.touches()[1]:
                seen["last_touch"] = step
                if "first_contact" not in seen:
                    seen["first_contact"] = meeting(world)
                    palm = world.client.getLinkState(world.robot, PALM)[4]
                    seen["palm_to_cube"] = math.hypot(palm[0] - x, palm[2] - z)
            if step == last_on_plane:
                seen.update(moved=math.hypot(x - trial.x, z - trial.z))
        out = grasp.run_trial(world, grasp.controller_for(setup, genome), trial, setup.steps,
                              setup.remove_at, setup.experiment.sensors, on_step=look)
        end, d = ending(out, setup.remove_at), distance(path, trial.x, trial.z)
        if (end == "held") != (r["held"] == "1"):
            raise SystemExit(f"{name}, test seed {r['test_seed']} trial {r['trial']}: held "
                             f"{r['held']} in {REGIONS.name} but {end!r} now; run python "
                             f"studies/regions.py {name} again to rewrite its rows")
        rows.append(dict(genome=name, test_seed=r["test_seed"], trial=r["trial"],
                         x=round(trial.x, 4), z=round(trial.z, 4),
                         band=band_names()[int(np.searchsorted(EDGES, d, side="right"))],
                         beyond=int(trial.x > nearest(path, trial.x, trial.z)[0]),
                         first_touch=out.first_touch, last_touch=seen["last_touch"],
                         first_contact=seen.get("first_contact", ""),
                         palm_to_cube=round(seen.get("palm_to_cube", math.nan), 3),
                         touched_when_the_plane_went=int(seen["last_touch"] == last_on_plane),
                         rose=round(seen["rose"], 3), moved=round(seen["moved"], 3),
                         ending=end))
    return rows


def tally(rows) -> str:
    """'n cubes: not touched a, not grasped b, not held c, held d' of `rows`."""
    return f"{len(rows)} cube{'s' * (len(rows) != 1)}: " + ", ".join(
        f"{e} {sum(r['ending'] == e for r in rows)}" for e in ENDINGS)


def summary(name: str, rows: list) -> list:
    """Lines saying how `name`'s trials ended inside its strip (by side of the path) and
    beyond it; the strip's cubes held by distance and side, and by where a finger first met
    them; and what the strip's cubes not grasped and held did while the plane was there."""
    inside = [r for r in rows if r["band"] != OUTSIDE]
    lines = [f"{label(name)}: within {STRIP:.1f} m of its path, {tally(inside)}",
             f"    of these beyond the path, {tally([r for r in inside if r['beyond']])}",
             f"    on the arm's side, {tally([r for r in inside if not r['beyond']])}",
             f"    {OUTSIDE} from it, {tally([r for r in rows if r['band'] == OUTSIDE])}"]
    held_at = lambda band, beyond: [r["ending"] == "held" for r in inside
                                    if r["band"] == band and r["beyond"] == beyond]
    lines.append("    held by distance, beyond the path / on the arm's side: " + ", ".join(
        f"{band} {sum(held_at(band, 1))}/{len(held_at(band, 1))}, {sum(held_at(band, 0))}/"
        f"{len(held_at(band, 0))}" for band in band_names()[:-1]))
    met = {}                            # where the touched cubes of the strip were first met
    for r in inside:
        if r["ending"] != "not touched":
            met.setdefault(r["first_contact"], []).append(r["ending"] == "held")
    lines.append("    held by where a finger first met it: " + ", ".join(
        f"{where} {sum(held)}/{len(held)}" for where, held in
        sorted(met.items(), key=lambda kv: (-len(kv[1]), kv[0]))))
    for e in ("not grasped", "held"):
        mine = [r for r in inside if r["ending"] == e]
        if not mine:
            continue
        median = {k: statistics.median(r[k] for r in mine)
                  for k in ("first_touch", "last_touch", "rose", "moved")}
        lines.append(f"    {e} in the strip ({len(mine)}), medians: touched from step "
                     f"{median['first_touch']:.0f} to {median['last_touch']:.0f}, rose "
                     f"{median['rose']:.2f} m, moved {median['moved']:.2f} m; touched when the "
                     f"plane went: {sum(r['touched_when_the_plane_went'] for r in mine)}")
        if e == "not grasped":
            rises = np.searchsorted(RISES, [r["rose"] for r in mine], side="right")
            lines.append(f"        rose < {RISES[0]} m: {sum(rises == 0)}, {RISES[0]}-"
                         f"{RISES[1]} m: {sum(rises == 1)}, >= {RISES[1]} m: {sum(rises == 2)}")
    touched = [r for r in rows if r["ending"] != "not touched"]
    reach = {band: [r["palm_to_cube"] for r in touched if r["band"] == band]
             for band in band_names()}
    lines.append("    the palm's distance to the cube when a finger first met it, medians: " +
                 ", ".join(f"{band} {statistics.median(d):.2f} m" for band, d in reach.items()
                           if d))
    return lines


def first_met_41() -> str:
    """For comparison, the shipped §4.1 controller on its 100 test trials, its object always in
    one place: held by where a finger first met the object (the same contact sensors)."""
    genome, saved = runs.load_genome(ROOT / SHIPPED_41)
    setup = grasp.setup_from_dict(saved)
    world, met = world_for(setup.physics), {}
    for trial in grasp.test_trials(setup.exp, setup.test_trials):
        seen = {}

        def look(step, world, inputs, outputs):
            if "where" not in seen and step < setup.remove_at and world.touches()[1]:
                seen["where"] = meeting(world)
        out = grasp.run_trial(world, grasp.controller_for(setup, genome), trial, setup.steps,
                              setup.remove_at, setup.experiment.sensors, on_step=look)
        met.setdefault(seen.get("where", "not touched"), []).append(out.gp(setup.gp))
    return f"{SHIPPED_41}, held by where a finger first met the object: " + ", ".join(
        f"{where} {sum(held)}/{len(held)}" for where, held in
        sorted(met.items(), key=lambda kv: (-len(kv[1]), kv[0])))


def main():
    no_arguments(__doc__)
    measured = read_counts(REGIONS, COLUMNS, ["test_seed", "trial", "held"],
                           "python studies/regions.py FILE")
    rows = []
    try:
        for name in dict.fromkeys(r["genome"] for r in measured):
            mine = replay(name, [r for r in measured if r["genome"] == name])
            print("\n".join(summary(name, mine)))
            rows += mine
    except runs.UsageError as e:        # a damaged or missing genome file: named, not traced
        raise SystemExit(str(e)) from None
    write_csv(OUT, rows)
    print(f"wrote {OUT.relative_to(ROOT)}")
    print(first_met_41())


if __name__ == "__main__":
    main()
