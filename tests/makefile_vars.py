"""The Makefile's assignments, read as the tests that hold them against the project's own values do."""
from postproc.base import paths


def assigned(name):
    """The values the Makefile gives name (`NAME := v` or `NAME ?= v` lines), one per such line."""
    values = []
    for line in (paths.ROOT / "Makefile").read_text().splitlines():
        for operator in (":=", "?="):
            if line.startswith(f"{name} {operator}"):
                values.append(line.split(operator, 1)[1].strip())
    return values
