"""Each table line's time step against the time-step studies' verdicts (postproc/base/verdicts.py
over results/dt_verdicts.json): a line whose dt a verdict finds inadequate gets one line naming
the table line and the readings it gets wrong, of those its study's report makes (the table's name
is its study's: verdicts.READINGS_MADE). make plan and make sweep print them
before anything runs. The lines of a cell that the table runs at several dts compare time steps
themselves and are not flagged.
"""
from pathlib import Path

from postproc.base import verdicts
from yade_scripts.lib.sweeps import tables

VERDICTS = verdicts.VERDICTS


def flags(table, source=None):
    """One line per table line whose dt a verdict finds inadequate; [] without a verdicts file."""
    data = verdicts.read(VERDICTS if source is None else source)
    if data is None:
        return []
    lines = tables.parse_table(table)
    made = verdicts.readings_made(Path(table).stem)
    dts = {}
    for line in lines:
        dts.setdefault((line.preset, line.log_rate, verdicts.family(line.variant)), set()).add(line.dt)
    out = []
    for line in lines:
        if len(dts[line.preset, line.log_rate, verdicts.family(line.variant)]) > 1:
            continue
        v = verdicts.verdict_for(line.preset, line.log_rate, line.dt, line.variant, data["verdicts"], tables.disks_of)
        wrong = [k for k in (v or {}).get("inadequate", ()) if made is None or k in made]
        if not wrong:
            continue
        readings = ", ".join(data["readings"][k] for k in wrong)
        out.append(f"{tables.relative(table)}:{line.lineno}: dt {line.dt:g} at {line.preset} 10^{line.log_rate:g} "
                   f"({line.variant}) is inadequate for {readings} (time-step study {v['study']}: {v['preset']} "
                   f"10^{v['log_rate']:g}, dt {v['dt']:g} against {v['reference_dt']:g})")
    return out
