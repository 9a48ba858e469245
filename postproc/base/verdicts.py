"""The time-step verdicts (results/dt_verdicts.json, python3 -m postproc.studies.dt_verdicts): which
verdict applies to a run of (preset, rate, dt, variant). Both the sweep's plan (which names a
table line whose dt a verdict finds inadequate) and the reports (which mark such a cell) read it.

A verdict at (preset P, rate r, dt d) says which readings dt d gets wrong at rate r. A run takes
the verdicts of its variant (a compiled twin as its Python one) of the preset nearest in disk
count that has one for it: the verdict of its own rate and dt if there is one, else the nearest
inadequate one at a rate as slow or slower and a dt as small or smaller (a faster rate and a
larger step only make the first collisions harder: reports/impact.md).
"""
import fnmatch
import json
import math

from postproc.base import paths

VERDICTS = paths.RESULTS / "dt_verdicts.json"
# a rate or a dt read from a table against one a run recorded: equal to rounding
SAME = 1e-9
# (study name pattern, the readings its report makes of a table's runs), first match; a study matched
# by none reads them all (the claims do). The pressure study: mu is -Pxy over the servo's -Pyy, and
# <k>/<k>(0) at gamma 5 and against the strain; the onset study: the <k> onset, <k>/<k>(0) at 0.5 and
# the bonds broken by 0.3; the cluster-fraction study: the two onsets.
READINGS_MADE = (("pressure*", ("shear_stress", "ln_k")),
                 ("onset_start", ("k_onset", "ln_k", "bond_onset")),
                 ("cluster_fraction", ("bond_onset", "k_onset")))


def readings_made(study):
    """The readings a study's report makes of its runs (READINGS_MADE); None: every reading."""
    return next((made for pattern, made in READINGS_MADE if fnmatch.fnmatchcase(study, pattern)), None)


def family(variant):
    """A variant and its compiled twin run the same physics."""
    return variant.removesuffix("_compiled")


def read(source=VERDICTS):
    """The verdicts file's content, or None where it does not exist."""
    return json.loads(source.read_text()) if source.exists() else None


def verdict_for(preset, log_rate, dt, variant, verdicts, disks_of):
    """The verdict that applies (see the module's docstring), or None; disks_of(preset): its disk count."""
    mine = [v for v in verdicts if family(v["variant"]) == family(variant)]
    covered = sorted({v["preset"] for v in mine}, key=lambda p: (abs(math.log(disks_of(p) / disks_of(preset))), p))
    for candidate in covered:   # the nearest preset that has a verdict for this run, then the next nearest
        ours = [v for v in mine if v["preset"] == candidate]
        exact = [v for v in ours if abs(v["log_rate"] - log_rate) < SAME and abs(v["dt"] - dt) < SAME]
        if exact:
            return exact[0]
        bounding = [v for v in ours if v["inadequate"] and v["log_rate"] <= log_rate + SAME and v["dt"] <= dt + SAME]
        if bounding:
            return max(bounding, key=lambda v: (v["log_rate"], v["dt"]))
    return None
