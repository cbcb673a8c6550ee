"""The study scripts that re-measure old records do it in the world those records were made in."""
import dataclasses

from studies import probe
from world import Physics


def test_the_probe_changes_one_setting_at_a_time_in_the_engine_of_its_csv():
    """probe.csv was made before 2026-12-17, with 50 solver iterations for every setting; a
    setting left on today's engine would differ from "defaults" in two things, not one."""
    then = Physics(**probe.ENGINE_THEN)
    for name, physics in probe.SETTINGS.items():
        changed = {f.name for f in dataclasses.fields(Physics)
                   if getattr(physics, f.name) != getattr(then, f.name)}
        assert len(changed) == (0 if name == "defaults" else 1), f"{name!r} changes {sorted(changed)}"
