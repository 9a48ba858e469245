"""The impact study's collision rows (one per case: speed, bonds broken, the floor of bonds a case
breaks at rest): the threshold that both the runner (yade_scripts/lib/cli/impact.py, its summary) and
the report read."""


def threshold(rows):
    """(the largest speed below which no case breaks more bonds than its floor, the smallest speed
    from which every case does); None where the measured speeds do not bracket it."""
    speeds = sorted({r["speed"] for r in rows if r["speed"] > 0})
    above = {v: [r["bonds_broken"] - r["floor"] for r in rows if r["speed"] == v] for v in speeds}
    quiet = [v for v in speeds if max(above[v]) <= 0]
    below = None
    for v in speeds:
        if v not in quiet:
            break
        below = v
    breaking = [v for v in speeds if min(above[v]) > 0]
    return below, min(breaking, default=None)
