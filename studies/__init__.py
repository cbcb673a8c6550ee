"""The studies behind RESULTS.md. Each is a script (`python studies/NAME.py`); this file
lets the tests import them as `from studies import NAME`, and holds what they share."""
import csv
import sys


def write_csv(path, rows) -> None:
    """`rows` (dicts with the same keys) to the CSV file `path`, a header line first."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def no_arguments(doc: str) -> None:
    """For a study that takes no arguments: print its docstring for -h or --help, and refuse
    anything else before it starts work (some run for many minutes and rewrite their CSV)."""
    args = sys.argv[1:]
    if args and args[0] in ("-h", "--help"):
        print(doc)
        sys.exit(0)
    if args:
        sys.exit(f"{sys.argv[0]} takes no arguments (got {' '.join(args)}); --help says what "
                 f"it measures and what it writes")
