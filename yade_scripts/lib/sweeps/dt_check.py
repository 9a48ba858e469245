"""Each table line's time step against the time-step studies' verdicts (results/dt_verdicts.json,
written by python3 -m postproc.studies.dt_verdicts from the committed time-step studies): a line
whose dt a verdict finds inadequate gets one line naming the table line and the readings it gets
wrong. make plan and make sweep print them before anything runs.

A verdict at (preset P, rate r, dt d) says which readings dt d gets wrong at rate r. A line takes
the verdicts of its variant (a compiled twin as its Python one) of the preset nearest in disk
count that has one for it: the verdict of its own rate and dt if there is one, else the nearest
inadequate one at a rate as slow or slower and a dt as small or smaller (a faster rate and a
larger step only make the first collisions harder: reports/impact.md). The lines of a cell that the
table runs at several dts compare time steps themselves and are not flagged.
"""
import json

from postproc.base import paths
from yade_scripts.lib.sweeps import tables

VERDICTS = paths.RESULTS / "dt_verdicts.json"
# a rate or a dt read from a table against one recorded by a run: equal to rounding
SAME = 1e-9


def family(variant):
    """A variant and its compiled twin run the same physics."""
    return variant.removesuffix("_compiled")


def verdict_for(line, verdicts):
    """The verdict that applies to a line (see the module's docstring), or None."""
    mine = [v for v in verdicts if family(v["variant"]) == family(line.variant)]
    covered = set(v["preset"] for v in mine)
    while covered:      # the nearest preset that has a verdict for this line, then the next nearest
        preset = tables.nearest_by_disks(line.preset, sorted(covered))
        covered.discard(preset)
        ours = [v for v in mine if v["preset"] == preset]
        exact = [v for v in ours if abs(v["log_rate"] - line.log_rate) < SAME and abs(v["dt"] - line.dt) < SAME]
        if exact:
            return exact[0]
        bounding = [v for v in ours if v["inadequate"] and v["log_rate"] <= line.log_rate + SAME
                    and v["dt"] <= line.dt + SAME]
        if bounding:
            return max(bounding, key=lambda v: (v["log_rate"], v["dt"]))
    return None


def flags(table, source=VERDICTS):
    """One line per table line whose dt a verdict finds inadequate; [] without a verdicts file."""
    if not source.exists():
        return []
    data = json.loads(source.read_text())
    lines = tables.parse_table(table)
    dts = {}
    for line in lines:
        dts.setdefault((line.preset, line.log_rate, family(line.variant)), set()).add(line.dt)
    out = []
    for line in lines:
        if len(dts[line.preset, line.log_rate, family(line.variant)]) > 1:
            continue
        v = verdict_for(line, data["verdicts"])
        if v is None or not v["inadequate"]:
            continue
        readings = ", ".join(data["readings"][k] for k in v["inadequate"])
        out.append(f"{tables.relative(table)}:{line.lineno}: dt {line.dt:g} at {line.preset} 10^{line.log_rate:g} "
                   f"({line.variant}) is inadequate for {readings} (time-step study {v['study']}: {v['preset']} "
                   f"10^{v['log_rate']:g}, dt {v['dt']:g} against {v['reference_dt']:g})")
    return out
