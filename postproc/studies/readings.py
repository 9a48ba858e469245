"""What explains each disagreement with the paper: python3 -m postproc.studies.readings runs/readings

The study (materials/sweeps/readings.table) runs, per scene (demo, lite), rate
and seed, today's model (the baseline: the frictvisco variant, the
rigid-cluster start, the isolated disks attached) and arms that each change one
reading of the paper: bond dashpots (Eq. 3 on the spring, or on spring +
dashpot), every dashpot of the paper, the isolated disks kept, the affine start.

Per run it measures, at strains every run reaches (the runs go to gamma 1), what
the paper's claims rest on: <k>(0); the onset (the strain where ONSET_BROKEN_FRACTION
of the bonds are broken, a run that never gets there counted at its last strain:
then the mean is a lower bound); <k>/<k>(0) and the fraction of bonds broken at
fixed strains; -Pxy over a window at gamma 0.5 and 1; and, per arm, the log-log
slope of -Pxy at 0.5 against the rate. The effect of an arm on a quantity is its
mean over seeds minus the baseline's at the same scene and rate, with a 95 %
Welch interval and, when every run of the arm starts from a scene a baseline run
starts from (same file, same packing parameters: all arms but the isolated disks),
the paired interval over those pairs, which removes the scene-to-scene spread the
two arms share. The effect matters when its interval excludes 0: the paired one
where the arm pairs, Welch's otherwise.

Writes figures/<study>/readings.json; report_section(output) gives the Markdown.
"""
import json
import math

import numpy as np
from scipy import stats

from postproc import cli, estimates, pairing
from postproc.accuracy import bond_onset as onset, horizon_of
from postproc.base import paths
from postproc.runs import group_by
from postproc.text import fmt, table

STEM = "readings"
STUDY = "readings"
# The baseline's options, as the first arm of materials/sweeps/readings.table gives them.
BASELINE_VARIANT, BASELINE_START = "frictvisco", "rigid_clusters"
ISOLATED_SUFFIX = "_isolated"  # the presets that keep the isolated disks (materials/scenes.toml)
BASELINE = "today's model"
PXY_STRAINS = (0.5, 1.0)


def scene_of(run):
    return run.preset.removesuffix(ISOLATED_SUFFIX)


def arm_of(run):
    """The one reading a run changes against the baseline (or BASELINE)."""
    if run.preset.endswith(ISOLATED_SUFFIX):
        return "isolated disks kept"
    if run.config.get("variant", BASELINE_VARIANT) != BASELINE_VARIANT:
        return run.config["variant"]
    if run.config.get("start", BASELINE_START) != BASELINE_START:
        return f"{run.config['start']} start"
    return BASELINE


def cell_functions(per_run, runs):
    """per_run for one cell (scene and rate): the onset censored at the strain all its runs
    reached, so that a run that went further (shared with a longer study) reads as the others."""
    horizon = horizon_of(runs)
    return dict(per_run, onset=lambda r: onset(r, horizon))


def quantities():
    """{name: (description, per-run function)}, in the order the report lists them."""
    q = {"k0": ("<k>(0), the initial mean fragment size", lambda r: float(estimates.mean_fragment_size(r)[0])),
         "onset": (f"onset: strain where {fmt(100 * estimates.ONSET_BROKEN_FRACTION)} % of the bonds are broken "
                   "(or, censored, the strain every run of the cell reached)", onset)}
    for s in estimates.FIXED_STRAINS:
        q[f"k_ratio_{s:g}"] = (f"<k>/<k>(0) at gamma {fmt(s)}",
                               lambda r, s=s: estimates.at_strain(r, estimates.k_ratio, s))
        q[f"broken_{s:g}"] = (f"fraction of bonds broken by gamma {fmt(s)}",
                              lambda r, s=s: estimates.at_strain(r, estimates.broken_fraction, s))
    for s in PXY_STRAINS:
        q[f"pxy_{s:g}"] = (f"-Pxy over gamma {fmt(s)} +- {fmt(estimates.STRESS_WINDOW / 2)}",
                           lambda r, s=s: estimates.window_mean(r, estimates.shear_stress, s, estimates.STRESS_WINDOW))
    return q


def welch(values, reference, level=estimates.LEVEL):
    """(mean difference, low, high) of values minus reference, Welch's interval (nan without two of each)."""
    a, b = (np.asarray(v, dtype=float) for v in (values, reference))
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if a.size < 2 or b.size < 2:
        return [float("nan")] * 3
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    diff, se = float(a.mean() - b.mean()), math.sqrt(va + vb)
    if se == 0:
        return [diff, diff, diff]
    dof = (va + vb) ** 2 / (va ** 2 / (a.size - 1) + vb ** 2 / (b.size - 1))
    half = float(stats.t.ppf(0.5 + level / 2, dof)) * se
    return [diff, diff - half, diff + half]


def summary(values):
    """[mean, SE, n] over the runs (nan entries left out)."""
    e = estimates.estimate_over_runs(values)
    return [e.value, e.stderr, e.n]


def rate_slope(by_rate, strain):
    """Log-log slope of -Pxy at strain against the rate over the rates of one arm: (slope, stderr)."""
    rates, means, errors = [], [], []
    for log_rate, runs in sorted(by_rate.items()):
        e = estimates.stress_at(runs, strain)
        if e.n >= estimates.MIN_RUNS and e.value > 0:
            rates.append(10.0 ** log_rate)
            means.append(e.value)
            errors.append(e.stderr)
    if len(rates) < 3:
        return [float("nan"), float("nan")]
    fit = estimates.loglog_slope(np.array(rates), np.array(means), np.array(errors))
    return [fit.slope, fit.stderr]


def run_dt(run):
    return float(run.config["dt"])


def mismatched_dt(by_arm):
    """(the one dt every arm of a cell ran at, the baseline's) where they differ, else None."""
    arm_dts = {run_dt(r) for arm, rs in by_arm.items() if arm != BASELINE for r in rs}
    own = {run_dt(r) for r in by_arm.get(BASELINE, [])}
    if len(arm_dts) != 1 or len(own) != 1 or own == arm_dts:
        return None
    return next(iter(arm_dts)), next(iter(own))


def measure(study, alternates=()):
    """The json's content: per scene, rate and arm the per-run values; the effects against the baseline.

    alternates: more runs of the baseline at other time steps (time-step studies on the same scenes).
    Where a cell's arms ran at one dt and its baseline at another, each quantity reads the baseline's
    runs at the arms' dt from these where every one of them gives it (like for like), else the cell's
    own; the json names the baseline's dt per quantity in every such cell (baseline_dt)."""
    per_run = {name: fn for name, (_, fn) in quantities().items()}
    cells, effects, pairs, slopes, baseline_dt = {}, {}, {}, {}, {}
    for scene, scene_runs in sorted(group_by(study.used, scene_of).items()):
        arms = group_by(scene_runs, arm_of)
        slopes[scene] = {arm: rate_slope(group_by(runs, lambda r: r.log_rate), PXY_STRAINS[0])
                         for arm, runs in arms.items()}
        for log_rate, runs in sorted(group_by(scene_runs, lambda r: r.log_rate).items()):
            by_arm = group_by(runs, arm_of)
            mismatch = mismatched_dt(by_arm)
            alt = [] if mismatch is None else [r for r in alternates if arm_of(r) == BASELINE and scene_of(r) == scene
                                               and r.log_rate == log_rate and run_dt(r) == mismatch[0]]
            cell_fns = cell_functions(per_run, runs + alt)
            values = {arm: {name: [fn(r) for r in rs] for name, fn in cell_fns.items()} for arm, rs in by_arm.items()}
            cell_pairs = paired_effects(by_arm, cell_fns) if BASELINE in values else {}
            if mismatch is not None:
                arm_dt, own_dt = mismatch
                alt_pairs = paired_effects(dict(by_arm, **{BASELINE: alt}), cell_fns) if alt else {}
                chosen = {}
                for name, fn in cell_fns.items():
                    v = [fn(r) for r in alt]
                    like = bool(alt) and bool(np.all(np.isfinite(v)))
                    chosen[name] = arm_dt if like else own_dt
                    if like:
                        values[BASELINE][name] = v
                        for arm in cell_pairs:
                            cell_pairs[arm][name] = alt_pairs[arm][name]
                baseline_dt.setdefault(scene, {})[str(log_rate)] = {"arms": arm_dt, "quantities": chosen}
            cells.setdefault(scene, {})[str(log_rate)] = {
                arm: {name: summary(v) for name, v in q.items()}
                for arm, q in values.items()}
            if BASELINE in values:
                effects.setdefault(scene, {})[str(log_rate)] = {
                    arm: {name: welch(v, values[BASELINE][name]) for name, v in q.items()}
                    for arm, q in values.items() if arm != BASELINE}
                pairs.setdefault(scene, {})[str(log_rate)] = cell_pairs
    failed = {cell: len(runs) for cell, runs in group_by(
        [r for r in study.runs if r.failed], lambda r: f"{scene_of(r)} 10^{r.log_rate:g} {arm_of(r)}").items()}
    return {"baseline": BASELINE, "level": estimates.LEVEL, "quantities": {k: d for k, (d, _) in quantities().items()},
            "cells": cells, "effects": effects, "paired_effects": pairs, "pxy_rate_slopes": slopes,
            "baseline_dt": baseline_dt, "failed_runs": failed}


def paired_effects(by_arm, per_run):
    """{arm: {name: pairing.paired(...)}} of each arm against the baseline (nan where it does not pair)."""
    return {arm: pairing.paired_by_scene(runs, by_arm[BASELINE], per_run)
            for arm, runs in by_arm.items() if arm != BASELINE}


def result_file(figures_dir=None):
    """figures/readings/readings.json (or in the given figures folder)."""
    return cli.result_file(STEM, figures_dir, STUDY)


def main(argv=None):
    args, study = cli.start(argv, __doc__.splitlines()[0])
    cli.write_result(result_file(cli.figures_dir(study.path, args.figures)), measure(study))
    return 0


def excludes_zero(low, high):
    return bool(low > 0 or high < 0)


def effect_cell(effect, pair=None):
    """'diff [Welch low, high] p[paired low, high] *', * when the verdict's interval (paired if any) excludes 0."""
    diff, low, high = effect
    if not np.isfinite(diff):
        return "-"
    text = f"{fmt(diff)} [{fmt(low)}, {fmt(high)}]"
    if pair is not None and np.isfinite(pair[0]):
        text += f" p[{fmt(pair[1])}, {fmt(pair[2])}]"
        low, high = pair[1], pair[2]
    return text + (" *" if excludes_zero(low, high) else "")


def effect_tables(data):
    """One Markdown table per quantity: the baseline's value and each arm's effect, per scene and rate."""
    arms = sorted({arm for rates in data["effects"].values() for cell in rates.values() for arm in cell})
    lines = []
    for name, description in data["quantities"].items():
        rows = []
        for scene, rates in data["effects"].items():
            for log_rate, cell in rates.items():
                base = data["cells"][scene][log_rate][data["baseline"]][name]
                pairs = data.get("paired_effects", {}).get(scene, {}).get(log_rate, {})
                rows.append([scene, f"10^{float(log_rate):g}",
                             f"{fmt(base[0])} (n {base[2]}{dt_note(data, scene, log_rate, name)})"]
                            + [effect_cell(cell[arm][name], pairs.get(arm, {}).get(name)) if arm in cell else "-"
                               for arm in arms])
        lines += [f"### {description}", "", table(["scene", "gamma_dot*", "baseline"] + arms, rows), ""]
    return lines


def dt_note(data, scene, log_rate, name):
    """', dt 0.05' where the baseline was read at the arms' dt from other runs, ", dt 0.2 (the arm's 0.05)"
    where it could not be; '' in a cell whose arms and baseline ran at one dt."""
    cell = data.get("baseline_dt", {}).get(scene, {}).get(log_rate)
    if cell is None:
        return ""
    dt = cell["quantities"][name]
    return f", dt {fmt(dt)}" if dt == cell["arms"] else f", dt {fmt(dt)} (the arm's {fmt(cell['arms'])})"


EFFECT_RULE = ("A cell is the arm's mean over seeds minus the baseline's at the same scene and rate, with its "
               f"{fmt(100 * estimates.LEVEL)} % Welch interval and, after p, the paired interval over the seeds "
               "when every run of the arm starts from the scene of a baseline run; * marks an effect whose "
               "interval excludes 0 (the reading matters there): the paired one where there is one, as the "
               "like-for-like comparison, Welch's otherwise.")


def report_section(output, source=None):
    """The section "What explains each disagreement", from the json (default result_file())."""
    source = result_file() if source is None else source
    lines = ["## What explains each disagreement", ""]
    if not source.exists():
        return "\n".join(lines + ["Not measured yet (`make study-readings`).", ""])
    data = json.loads(source.read_text())
    lines += [f"Each arm changes one reading of the paper against {data['baseline']} ({paths.display(source)}). "
              + EFFECT_RULE + " The isolated disks' arm has scenes of its own, so only Welch's. An onset of a "
              "run that never reaches its threshold counts at the run's last strain, so its mean is then a lower "
              "bound.", ""]
    if data["failed_runs"]:
        lines += ["Runs stopped by a numerical failure (counted, not used): "
                  + "; ".join(f"{cell}: {n}" for cell, n in sorted(data["failed_runs"].items())) + ".", ""]
    lines += effect_tables(data)
    rows = []
    for scene, by_arm in data["pxy_rate_slopes"].items():
        base = by_arm.get(data["baseline"], [float("nan")] * 2)
        for arm, (slope, stderr) in sorted(by_arm.items()):
            rows.append([scene, arm, f"{fmt(slope)} +- {fmt(stderr)}",
                         "-" if arm == data["baseline"] else fmt(slope - base[0])])
    lines += [f"### -Pxy at gamma {fmt(PXY_STRAINS[0])} against the rate (log-log slope, Bagnold: 2)", "",
              table(["scene", "arm", "slope +- SE", "minus the baseline's"], rows), "",
              "alpha (the size distribution at gamma 5) and beta over the paper's window (gamma 0.5 to 5) need "
              "runs beyond gamma 1: they are not part of this study.", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
