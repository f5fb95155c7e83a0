"""The columns of the CSV files a run writes, as C++ writes them: read from
common/results_columns.txt, the one place they are stated."""

from pathlib import Path

SOURCE = Path(__file__).resolve().parents[3] / "common" / "results_columns.txt"


def read_columns(path=SOURCE):
    """{file name: [column, ...]} from the `FILE: a,b,c` lines of `path`."""
    columns = {}
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, names = line.partition(":")
            columns[name.strip()] = [c.strip() for c in names.split(",")]
    return columns


COLUMNS = read_columns()
