"""The cluster fraction as a lever on the first contacts: python3 -m postproc.study cluster_fraction
(make study-cluster-fraction; --archive from results/cluster_fraction/) -> reports/cluster_fraction.md

The lite scene's clusters (the same ones) placed at cluster fraction 0.80, 0.75 and 0.70, sheared at
two rates from the rigid-cluster start (materials/sweeps/cluster_fraction.table). Per run: the strain
by which half of its scene's clusters have touched another (postproc.first_contact, from the run's
gamma-0 snapshot: the start's own motion, so no run is needed for it) and the run's two onsets, 5 %
of the bonds broken and <k> below 90 % of <k>(0) (onset_rate.run_reading, as the onset table reads them).
Does the onset follow the first touches? Per rate, the least-squares slope of the onset against the
touch strain over the runs, with its Student-t interval: a slope of 1 is an onset that comes a fixed
strain after the touches (it follows them), 0 one that does not move with them (TOUCH_VERDICT).
Writes figures/cluster_fraction/cluster_fraction.json and the report; YADE-free.
"""
import math

import numpy as np
from scipy import stats

from postproc import cli, first_contact
from postproc.base import paths
from postproc.ensemble import mean_and_sem
from postproc.estimates import LEVEL, LEVEL_TEXT
from postproc.runs import group_by, open_study
from postproc.studies import onset_rate
from postproc.text import fmt, fmt_interval, link, rate_text, table

NAME = "cluster_fraction"
TOUCH_HORIZON = 0.5       # first touches are looked for up to this strain (a later one counts as at it)
READINGS = {"bond_onset": "5 % of the bonds broken", "k_onset": "<k> below 90 % of <k>(0)"}
TOUCH_VERDICT = ("follows the first touches: slope interval holds 1, not 0",
                 "does not follow them: slope interval holds 0, not 1", "inconclusive: the interval holds both or neither")


def result_file(figures_dir=None):
    return cli.result_file(NAME, figures_dir, NAME)


def fraction_of(run):
    return float(run.info["physics"]["scene"]["spec"]["cluster_fraction"])


def touch_strain(run, cache):
    """The strain by which half of the run's clusters have touched another (its gamma-0 snapshot's
    geometry; one computation per scene file)."""
    scene = run.config["scene"]
    if scene not in cache:
        snap = run.snapshot(0.0, keys=("positions", "radii", "cluster_id", "L"))
        if snap is None or "positions" not in snap:
            raise SystemExit(f"{NAME}: {run.name} has no gamma-0 positions (an archive keeps them for this study: "
                             "postproc/archive.py EVERY_RUN_FIELDS)")
        first = first_contact.first_touch(snap["positions"], snap["radii"], snap["cluster_id"], float(snap["L"]),
                                          TOUCH_HORIZON)
        cache[scene] = first_contact.touch_summary([min(v, TOUCH_HORIZON) for v in first.values()])
    return cache[scene]


def slope(x, y):
    """Least-squares slope of y on x, its standard error and Student-t interval (n - 2 dof)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.ptp(x) == 0:
        return {"value": math.nan, "se": math.nan, "interval": [math.nan, math.nan], "n": len(x)}
    fit = stats.linregress(x, y)
    half = stats.t.ppf(0.5 + LEVEL / 2, len(x) - 2) * fit.stderr
    return {"value": float(fit.slope), "se": float(fit.stderr), "interval": [float(fit.slope - half),
                                                                           float(fit.slope + half)],
            "intercept": float(fit.intercept), "n": len(x)}


def verdict(fit):
    low, high = fit["interval"]
    if not (math.isfinite(low) and math.isfinite(high)):
        return TOUCH_VERDICT[2]
    holds_one, holds_zero = low <= 1 <= high, low <= 0 <= high
    return TOUCH_VERDICT[0] if holds_one and not holds_zero else TOUCH_VERDICT[1] if holds_zero and not holds_one \
        else TOUCH_VERDICT[2]


def measure(study):
    cache, per_run = {}, []
    for run in study.used:
        touch = touch_strain(run, cache)
        row = {"run": run.name, "log_rate": run.log_rate, "fraction": fraction_of(run), "seed": run.seed,
               "dt": float(run.config["dt"]), "gamma_reached": run.gamma_reached,
               "touch_median": touch["median"], "touched_by": touch["by"]}
        for key in READINGS:
            row[key], row[f"{key}_censored"], row[f"{key}_first_row"] = onset_rate.run_reading(run, key)
        per_run.append(row)
    cells, fits = [], {}
    for log_rate, rows in sorted(group_by(per_run, lambda r: r["log_rate"]).items()):
        for fraction, rs in sorted(group_by(rows, lambda r: r["fraction"]).items(), reverse=True):
            cell = {"log_rate": log_rate, "fraction": fraction, "runs": len(rs), "seeds": sorted(r["seed"] for r in rs),
                    "dt": sorted({r["dt"] for r in rs})}
            for key in ("touch_median",) + tuple(READINGS):
                mean, se = mean_and_sem([r[key] for r in rs])
                cell[key] = {"mean": float(mean), "se": float(se)}
            for key in READINGS:
                cell[key]["censored"] = sum(r[f"{key}_censored"] for r in rs)
                cell[key]["first_row"] = sum(r[f"{key}_first_row"] for r in rs)
            cells.append(cell)
        fits[str(log_rate)] = {k: slope([r["touch_median"] for r in rows], [r[k] for r in rows]) for k in READINGS}
        for k in READINGS:
            fits[str(log_rate)][k]["verdict"] = verdict(fits[str(log_rate)][k])
    return {"study": str(paths.display(study.path)), "touch_horizon": TOUCH_HORIZON, "runs": per_run,
            "cells": cells, "fits": fits}


def cell_text(entry):
    text = f"{fmt(entry['mean'], 2)} +- {fmt(entry['se'], 1)}"
    notes = ([f"{entry['censored']} not reached: a lower bound"] if entry.get("censored") else []) + \
        ([f"{entry['first_row']} by their first record: an upper bound"] if entry.get("first_row") else [])
    return text + (f" ({'; '.join(notes)})" if notes else "")


def report_text(data, figures, output):
    rows = [[rate_text(c["log_rate"]), fmt(c["fraction"]), ", ".join(fmt(d) for d in c["dt"]), c["runs"],
             cell_text(c["touch_median"]), *(cell_text(c[k]) for k in READINGS)] for c in data["cells"]]
    fit_rows = [[rate_text(float(lr)), READINGS[k], f"{fmt(f['value'])} +- {fmt(f['se'], 2)}",
                 fmt_interval(f["interval"]), f["n"], f["verdict"]]
                for lr, by_key in data["fits"].items() for k, f in by_key.items()]
    png = figures / f"{NAME}.png"
    return "\n".join([
        "# The cluster fraction as a lever on the first contacts", "",
        f"`python3 -m postproc.study {NAME}` from `{data['study']}` (materials/sweeps/cluster_fraction.table: the "
        f"lite scene's clusters at cluster fraction "
        f"{', '.join(fmt(f) for f in sorted({c['fraction'] for c in data['cells']}, reverse=True))}, today's model, "
        "rigid-cluster start, to gamma 1). First touch: the strain by which half of a scene's clusters have touched another, from the "
        "run's gamma-0 snapshot under the start's own motion (postproc/first_contact.py: each cluster carried "
        "with the flow at its centre and turned at -gamma_dot/2, disks of two clusters within the sum of their "
        f"radii; looked for up to gamma {fmt(data['touch_horizon'])}). Onsets as the onset table reads them "
        "(a run that never got there counts at its last strain, one there by its first record at that record). "
        "Mean +- SE over the seeds.", "",
        table(["gamma_dot*", "cluster fraction", "dt", "runs", "first touch (median cluster)", *READINGS.values()],
              rows), "",
        f"Does the onset follow the first touches? Per rate, the least-squares slope of each run's onset against its "
        f"scene's first-touch strain, {LEVEL_TEXT} Student-t interval: 1 is an onset a fixed strain after the "
        "touches, 0 one that does not move with them.", "",
        table(["gamma_dot*", "onset", "slope", LEVEL_TEXT + " interval", "runs", "verdict"], fit_rows), "",
        f"![onset against first touch]({link(png, output)})", ""])


def main(argv=None):
    p = cli.parser(__doc__.splitlines()[0])
    p.add_argument("--output", default=None, help=f"the report (default reports/{NAME}.md)")
    args = p.parse_args(argv)
    study = open_study(args.study, finished_only=True)
    if not study.used:
        raise SystemExit(f"{NAME}: no finished run in {args.study}")
    cli.write_result_and_report(NAME, measure(study), args.figures, args.output, report_text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
