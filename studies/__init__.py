"""The studies behind RESULTS.md. Each is a script (`python studies/NAME.py`); this file
lets the tests import them as `from studies import NAME`, and holds what they share."""
import csv


def write_csv(path, rows) -> None:
    """`rows` (dicts with the same keys) to the CSV file `path`, a header line first."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
