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


def read_table(path, columns: list, shown: str, fix: str) -> list:
    """The rows (dicts) of the CSV file `path`, none if it is missing. A table whose columns
    are not `columns` (edited out of shape) is refused, named `shown`, saying `fix`."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames != columns:
            raise SystemExit(f"{shown}: columns {reader.fieldnames}, expected {columns}; {fix}")
        return list(reader)


def read_counts(path, columns: list, counts: list, run: str) -> list:
    """The rows of a study's CSV file `path`, which must exist with `columns`, the columns of
    `counts` whole numbers; a missing or edited table is refused, saying to `run` again."""
    shown = path.name
    if not path.exists():
        raise SystemExit(f"{shown} is missing: run {run}")
    rows = read_table(path, columns, shown, f"run {run} again to rewrite it")
    for line, row in enumerate(rows, start=2):
        for column in counts:
            if not (row[column] or "").lstrip("-").isdigit():
                raise SystemExit(f"{shown}, line {line}: {column} is {row[column]!r}, not a whole "
                                 f"number; run {run} again to rewrite it")
    return rows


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
