"""Paired comparisons of two ensembles of runs: each run against the run of the other ensemble that
starts from the same scene, which removes the scene-to-scene spread the two share (the readings
study's arms against the baseline, the time-step study's dts against the reference)."""
import json
import math

import numpy as np
from scipy import stats

from postproc import estimates
from postproc.accuracy import same_to_round_off


def pair_key(run):
    """Two runs pair when they start from the same scene: its file and the parameters that made it."""
    return run.scene, json.dumps(run.info.get("physics", {}).get("scene"), sort_keys=True)


def paired(values, reference, level=estimates.LEVEL):
    """(mean difference, low, high, pairs) of values minus reference, both {pair key: value}, over the keys
    of values (Student's t on the differences); nan unless every key of values has its reference and two
    pairs are finite. A difference within round-off of the values counts as none: round-off of one sign in
    every pair (the onset on the same record row at two time steps) would give an interval without 0."""
    if not values or set(values) - set(reference):
        return [float("nan")] * 3 + [0]
    d = np.array([0.0 if same_to_round_off(values[k], reference[k]) else values[k] - reference[k]
                  for k in values], dtype=float)
    d = d[np.isfinite(d)]
    if d.size < 2:
        return [float("nan")] * 3 + [int(d.size)]
    diff, se = float(d.mean()), float(d.std(ddof=1) / math.sqrt(d.size))
    half = float(stats.t.ppf(0.5 + level / 2, d.size - 1)) * se
    return [diff, diff - half, diff + half, int(d.size)]


def keyed_values(runs, fn):
    """{pair key: fn(run)}, or None when two runs share a key (no unique pairing)."""
    keys = [pair_key(r) for r in runs]
    return dict(zip(keys, (fn(r) for r in runs))) if len(set(keys)) == len(keys) else None


def paired_by_scene(runs, reference, per_run):
    """{name: paired(...)} of fn(run) over runs against the reference runs, per name, fn of per_run;
    nan where the runs of either side do not pair uniquely."""
    out = {}
    for name, fn in per_run.items():
        values, ref = keyed_values(runs, fn), keyed_values(reference, fn)
        out[name] = paired(values, ref) if values is not None and ref is not None else [math.nan] * 3 + [0]
    return out
