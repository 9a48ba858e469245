"""REPORT.md for a study: its runs, its figures and the paper's claims checked against the run outputs.

Run: python3 -m postproc.report runs/<study> [--output REPORT.md] [--figures DIR] [--finished-only]

Every number in the report is computed here from the run folders, through
the same functions (postproc.figures.common) and default parameters the
figures use; the only typed-in numbers are the paper's own values, quoted in
PAPER, and the tolerances that turn its words ("approximately", "near",
"almost") into ranges, in TOLERANCES. The verdict rule is written into the
report (VERDICT_RULE).
"""
import argparse
import json
import math
import os
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from postproc import paths
from postproc.fragments import fragment_stats
from postproc.figures import common, onset_by_start, speed_accuracy_scene, speed_accuracy_variants

# The paper's claims (section 3), quoted. Numbers here are the paper's, not ours.
PAPER = {
    "initial_size": {
        "value": 500.0,
        "quote": "the initial value is approximately given by 500, because there exist isolated "
                 "particles even in the initial condition",
        # its scene: 20 clusters of 500 and 20 of 1000 disks (section 2)
        "disks": 20 * 500 + 20 * 1000, "clusters": 40,
    },
    "onset": {"value": 0.5, "quote": "the mean size starts decreasing by around gamma = 0.5"},
    "beta": {"range": (0.0, 2.0),
             "quote": "<k>(gamma) ~ gamma^-beta with 0 <~ beta <~ 2 depending on the magnitude of "
                      "the shear rate in the range 10^-5.0 <= gamma_dot* <= 10^-2.5"},
    "alpha": {"value": 11.0 / 6.0, "strain": 5.0, "k_max": 100, "fast_log_rate": -2.5,
              "quote": "The distribution for k <~ 10^2 is well fitted by a power law ... For the larger "
                       "shear rate (gamma_dot* >~ 10^-2.5), the exponent of the distribution becomes "
                       "larger ... the exponent in the wide shear rate regime is well fitted by -11/6"},
    "stress_strain": {"value": 0.0,
                      "quote": "the global shear stress is almost independent of the shear strain"},
    "stress_rate": {"value": 2.0, "strains": (0.5, 5.0),
                    "quote": "When the applied shear strain is small, the shear stress shows a weak "
                             "dependence on the shear rate ..., whose shear rate dependence is much "
                             "weaker than the Bagnold scaling"},
}

# How the paper's words become ranges (our reading; change them here, the report follows).
TOLERANCES = {
    "approximately": 0.10,   # "approximately 500": within 10 %
    "near_factor": 2.0,      # "by around gamma = 0.5": within a factor 2
    "well_fitted": 0.10,     # "well fitted by 11/6": alpha within 0.1 (11/6 and 2 differ by 0.17)
    "almost": 0.20,          # "almost independent": relative change within 20 %
    "much_weaker": 0.5,      # "much weaker than Bagnold": |slope| at most half of 2
}

AGREES, DISAGREES, INCONCLUSIVE, NOT_MEASURED = "agrees", "disagrees", "inconclusive", "not yet measured"
VERDICT_RULE = (
    "Each claim is turned into an allowed range (column *paper*; the tolerances that turn the paper's words "
    "into numbers are listed below). Our value comes with a " + common.LEVEL_TEXT + " interval: Student-t on the standard error "
    "over runs (n - 1 degrees of freedom) for run averages and fits; for the size-distribution exponent the "
    "union of the percentile interval of a bootstrap over whole runs and the asymptotic (Fisher) interval of "
    "the maximum-likelihood estimate (with few runs the bootstrap alone is too narrow). **agrees**: the whole interval lies inside the "
    "allowed range; **disagrees**: the interval lies entirely outside it; **inconclusive**: it straddles a "
    "boundary, or there is no interval (a single run); **not yet measured**: the study does not reach the "
    "strain the claim needs, or has no data for it.")


@dataclass
class Claim:
    """One row of the claims table."""
    key: str
    claim: str
    paper: str
    allowed: tuple
    value: float
    interval: tuple
    ours: str
    runs: str
    verdict: str
    log_rate: float = None


def verdict(value, interval, allowed):
    """The verdict of VERDICT_RULE for a value, its interval and the allowed range."""
    low, high = interval
    a, b = allowed
    if not np.isfinite(value):
        return NOT_MEASURED
    if not (np.isfinite(low) and np.isfinite(high)):
        return INCONCLUSIVE + " (no interval)"
    if low >= a and high <= b:
        return AGREES
    if high < a or low > b:
        return DISAGREES
    return INCONCLUSIVE


def fmt(x, digits=3):
    """A number for the report ('n/a' for nan)."""
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def fmt_interval(interval, digits=3):
    low, high = interval
    return "n/a" if not (np.isfinite(low) and np.isfinite(high)) else f"[{fmt(low, digits)}, {fmt(high, digits)}]"


def fmt_range(allowed, digits=3):
    a, b = allowed
    if not np.isfinite(b):
        return f"> {fmt(a, digits)}"
    if not np.isfinite(a):
        return f"< {fmt(b, digits)}"
    return f"[{fmt(a, digits)}, {fmt(b, digits)}]"


def seeds_text(seeds):
    """[0, 1, 2, 5] -> '0-2, 5' (runs of consecutive seeds as ranges)."""
    seeds = sorted(set(seeds))
    groups, start = [], None
    for i, seed in enumerate(seeds):
        if start is None:
            start = seed
        if i + 1 == len(seeds) or seeds[i + 1] != seed + 1:
            groups.append(str(start) if seed == start else f"{start}-{seed}")
            start = None
    return ", ".join(groups)


def runs_text(runs):
    """'10^-3: seeds 0, 1 (2 runs, 1 partial)'."""
    by_rate = {}
    for r in runs:
        by_rate.setdefault(r.log_rate, []).append(r)
    parts = []
    for log_rate, rs in sorted(by_rate.items()):
        partial = sum(r.partial for r in rs)
        parts.append(f"{common.rate_text(log_rate)}: seeds {seeds_text(r.seed for r in rs)} "
                     f"({len(rs)} runs" + (f", {partial} partial" if partial else "") + ")")
    return "; ".join(parts)


# ---------------------------------------------------------------- the claims

def claim_initial_size(study):
    """<k> of the first row, one value per scene (runs of one scene share their gamma = 0 state)."""
    rows = []
    paper = PAPER["initial_size"]
    paper_per_cluster = paper["disks"] / paper["clusters"]
    for preset in sorted({r.preset for r in study.used}):
        runs = [r for r in study.used if r.preset == preset]
        per_scene = {}
        for r in runs:
            per_scene.setdefault(r.scene, float(r.column("mean_fragment_size")[0]))
        estimate = common.estimate_over_runs(list(per_scene.values()))
        per_cluster = np.mean([r.n_disks / r.n_clusters for r in runs if r.n_disks])
        # the paper's value scaled to our clusters: its 500 is 2/3 of its 750 disks per cluster
        expected = paper["value"] * per_cluster / paper_per_cluster
        tol = TOLERANCES["approximately"]
        allowed = (expected * (1 - tol), expected * (1 + tol))
        interval = estimate.interval()
        rows.append(Claim(
            "initial_size", "initial mean fragment size <k>(0)",
            f"~ {fmt(paper['value'])} with {fmt(paper_per_cluster)} disks per cluster; scaled to our "
            f"{fmt(per_cluster)} disks per cluster: {fmt_range(allowed)}",
            allowed, estimate.value, interval,
            f"{fmt(estimate.value, 4)} ± {fmt(estimate.stderr, 2)} (SE over {estimate.n} scenes), "
            f"{fmt_interval(interval, 4)}; ratio to disks per cluster "
            f"{fmt(estimate.value / per_cluster)} (paper {fmt(paper['value'] / paper_per_cluster)}); "
            f"scene {preset}: our cluster sizes set this value",
            runs_text(runs), verdict(estimate.value, interval, allowed)))
    return rows


def claim_onset(study, measurements):
    rows = []
    paper = PAPER["onset"]
    factor = TOLERANCES["near_factor"]
    allowed = (paper["value"] / factor, paper["value"] * factor)
    for log_rate, m in measurements.items():
        e = m.onset_runs
        interval = e.interval()
        end = float(m.curve.gamma[-1])
        # how far <k> has fallen where the paper sees it start: the 10 % criterion alone
        # fires on one chipped disk when a scene has few clusters (each is a fragment of size 1)
        at_paper = common.estimate_over_runs([np.interp(paper["value"], m.curve.gamma, k) / k[0]
                                              for k in m.curve.per_run] if end >= paper["value"] else [])
        context = (f"; at gamma = {fmt(paper['value'])} <k>/<k>(0) = {fmt(at_paper.value)} ± "
                   f"{fmt(at_paper.stderr, 2)}" if at_paper.n else "")
        v = verdict(e.value, interval, allowed)
        if not np.isfinite(m.onset):
            # never fell by 10 %: too early to say, unless the data already pass the allowed range
            v = DISAGREES if end > allowed[1] else NOT_MEASURED
        never = int(m.curve.n_runs - e.n)
        rows.append(Claim(
            "onset", f"<k> starts to fall near gamma ~ {fmt(paper['value'])} ({common.rate_text(log_rate)})",
            f"{fmt(paper['value'])}; near = {fmt_range(allowed)}", allowed, e.value, interval,
            f"ensemble <k> below {fmt(common.ONSET_FRACTION * 100)} % of <k>(0) from gamma = {fmt(m.onset)}; "
            f"per run {fmt(e.value)} ± {fmt(e.stderr, 2)}, {fmt_interval(interval)}" + context
            + (f"; {never} run(s) never fell by that much up to gamma = {fmt(end)}" if never else ""),
            runs_text(m.curve.runs), v, log_rate))
    return rows


def claim_beta(study, measurements):
    rows = []
    paper = PAPER["beta"]
    for log_rate, m in measurements.items():
        e = m.estimate
        interval = e.interval()
        rows.append(Claim(
            "beta", f"<k> ~ gamma^-beta in the transient ({common.rate_text(log_rate)})",
            fmt_range(paper["range"]), paper["range"], e.value, interval,
            f"beta = {fmt(e.value)} ± {fmt(e.stderr, 2)} (SE over {e.n} runs), {fmt_interval(interval)}; "
            f"fit over gamma {fmt(m.window[0])}..{fmt(m.window[1])}",
            runs_text(m.curve.runs), verdict(e.value, interval, paper["range"]), log_rate))
    return rows


def claim_alpha(study, n_boot):
    rows = []
    paper = PAPER["alpha"]
    strain, note = common.distribution_strain(study.used, paper["strain"])
    for log_rate, runs in study.by_rate.items():
        fast = log_rate >= paper["fast_log_rate"] - 1e-9
        if fast:
            allowed = (paper["value"], math.inf)
            paper_text = f"steeper than 11/6 at gamma_dot* >~ 10^{fmt(paper['fast_log_rate'])}: {fmt_range(allowed)}"
        else:
            tol = TOLERANCES["well_fitted"]
            allowed = (paper["value"] - tol, paper["value"] + tol)
            paper_text = f"11/6 = {fmt(paper['value'])} at intermediate rates: {fmt_range(allowed)}"
        m = None if strain is None else common.measure_alpha(runs, strain, common.K_MIN, paper["k_max"], n_boot)
        if m is None:
            rows.append(Claim("alpha", f"P(k) ~ k^-alpha, k <~ 100 ({common.rate_text(log_rate)})", paper_text,
                              allowed, math.nan, (math.nan, math.nan), "no snapshot", runs_text(runs),
                              NOT_MEASURED, log_rate))
            continue
        b = m.exponent
        interval = m.interval()
        v = verdict(b.alpha, interval, allowed)
        if strain != paper["strain"]:
            v = NOT_MEASURED + f" (gamma = {fmt(paper['strain'])} not reached)"
        rows.append(Claim(
            "alpha", f"P(k) ~ k^-alpha for k <~ 100 at gamma = {fmt(paper['strain'])} ({common.rate_text(log_rate)})",
            paper_text, allowed, b.alpha, interval,
            f"alpha = {fmt(b.alpha)}, {fmt_interval(interval)} (MLE, k in {common.K_MIN}..{paper['k_max']}, "
            f"{b.n_samples} fragments; run bootstrap alone {fmt_interval((b.low, b.high))}) at gamma = {fmt(strain)}",
            runs_text(m.runs), v, log_rate))
    return rows, note


def claim_stress_strain(study):
    rows = []
    start = PAPER["stress_rate"]["strains"][0]
    tol = TOLERANCES["almost"]
    allowed = (-tol, tol)
    for log_rate, runs in study.by_rate.items():
        e, end = common.relative_stress_change(runs, start, common.STRESS_WINDOW)
        interval = e.interval()
        rows.append(Claim(
            "stress_strain", f"global -Pxy almost independent of gamma ({common.rate_text(log_rate)})",
            f"relative change {fmt_range(allowed)}", allowed, e.value, interval,
            f"with P = -Pxy: (P(end) - P({fmt(start)})) / P({fmt(start)}) = {fmt(e.value)} ± {fmt(e.stderr, 2)} "
            f"(SE over {e.n} runs), {fmt_interval(interval)}; windows of {fmt(common.STRESS_WINDOW)} in gamma, "
            f"end = gamma {fmt(end)}",
            runs_text(runs), verdict(e.value, interval, allowed) if e.n else NOT_MEASURED, log_rate))
    return rows


def claim_stress_rate(study):
    rows = []
    paper = PAPER["stress_rate"]
    limit = TOLERANCES["much_weaker"] * paper["value"]
    allowed = (-limit, limit)
    for strain in paper["strains"]:
        points, fit = common.stress_vs_rate(study.by_rate, strain, common.STRESS_WINDOW)
        e = fit.estimate()
        interval = e.interval()
        used = [r for lr in points for r in study.by_rate[lr]
                if np.isfinite(common.window_mean(r, common.shear_stress, strain, common.STRESS_WINDOW))]
        if len(points) < 2:
            v = NOT_MEASURED + (f" (gamma = {fmt(strain)} not reached)" if not points else " (one rate)")
        else:
            v = verdict(e.value, interval, allowed)
        values = ", ".join(f"{common.rate_text(lr)}: {fmt(p.value)} ± {fmt(p.stderr, 2)}" for lr, p in points.items())
        rows.append(Claim(
            "stress_rate", f"rate dependence of -Pxy much weaker than Bagnold (gamma = {fmt(strain)})",
            f"Bagnold slope {fmt(paper['value'])}; much weaker: {fmt_range(allowed)}", allowed, e.value, interval,
            f"log-log slope {fmt(e.value)} ± {fmt(e.stderr, 2)}, {fmt_interval(interval)} over "
            f"{len(points)} rates; -Pxy/kn: {values or 'none'}",
            runs_text(used), v))
    return rows


def compute_claims(study, n_boot=common.N_BOOTSTRAP):
    """All rows of the claims table, and notes (e.g. the strain P(k) was measured at)."""
    measurements = {lr: common.measure_beta(runs) for lr, runs in study.by_rate.items()}
    alpha_rows, alpha_note = claim_alpha(study, n_boot)
    rows = (claim_initial_size(study) + claim_onset(study, measurements) + claim_beta(study, measurements)
            + alpha_rows + claim_stress_strain(study) + claim_stress_rate(study))
    return rows, [n for n in (alpha_note,) if n]


# ---------------------------------------------------------------- the document

def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def scene_rows(study):
    rows = []
    for preset in sorted({r.preset for r in study.runs}):
        runs = [r for r in study.runs if r.preset == preset]
        lengths = set()
        for r in runs[:1]:
            strains = r.snapshot_strains()
            if strains:
                lengths.add(fmt(r.snapshot(strains[0], keys=("L",))["L"], 4))
        rows.append([preset, ", ".join(sorted({r.scene for r in runs})),
                     ", ".join(sorted({str(r.n_disks) for r in runs})),
                     ", ".join(sorted({str(r.n_clusters) for r in runs})), ", ".join(sorted(lengths)) or "n/a"])
    return rows


def rate_rows(study):
    rows = []
    for log_rate, runs in study.by_rate.items():
        reached = [r.gamma_end for r in runs]
        wall = [r.wall_time_s for r in runs if np.isfinite(r.wall_time_s)]
        rows.append([common.rate_text(log_rate), len(runs), sum(r.partial for r in runs),
                     seeds_text(r.seed for r in runs), f"{fmt(min(reached))}..{fmt(max(reached))}",
                     fmt(sum(wall) / 3600.0), fmt(np.mean(wall) / 60.0) if wall else "n/a"])
    return rows


def run_rows(study):
    used = {id(r) for r in study.used}
    rows = []
    for r in study.runs:
        use = ("partial" if r.partial else "yes") if id(r) in used else "no"
        rows.append([r.name, common.rate_text(r.log_rate), r.seed, r.scene, r.status, len(r.timeseries),
                     fmt(r.gamma_end, 4), fmt(r.gamma_max), fmt(r.wall_time_s / 60.0), use,
                     "; ".join(r.timeseries_notes)])
    for s in study.skipped:
        rows.append([s.path.name, "", "", "", "not a run", "", "", "", "", "no", s.reason])
    return rows


def consistency_rows(study):
    """Snapshots against the time-series row of the same strain, over all used runs.

    For xx, yy, xy of sum(disk_stress)/L^2 against Pxx, Pyy, Pxy, and for
    <k> from the snapshot's bonds against mean_fragment_size: the largest
    relative difference and where it occurs. They should agree to rounding.
    """
    worst = {}
    for run in study.used:
        gamma = run.column("gamma")
        for target in run.snapshot_strains():
            snap = run.snapshot(target, keys=("disk_stress", "L", "gamma", "radii", "bonds"))
            row = int(np.argmin(np.abs(gamma - snap["gamma"])))
            if abs(gamma[row] - snap["gamma"]) > 1e-9 * max(1.0, gamma[row]):
                continue  # no row at the snapshot's strain
            tensor = snap["disk_stress"].sum(axis=0) / snap["L"] ** 2
            sizes = fragment_stats(len(snap["radii"]), snap["bonds"])
            pairs = {"Pxx": tensor[0], "Pyy": tensor[1], "Pxy": tensor[2], "mean_fragment_size": sizes.mean_size}
            for column, value in pairs.items():
                reference = float(run.column(column)[row])
                diff = abs(value - reference) / max(abs(reference), 1e-300)
                if column not in worst or diff > worst[column][0]:
                    worst[column] = (diff, f"{run.name}, gamma {fmt(target)}: {fmt(value, 6)} vs {fmt(reference, 6)}")
    labels = {"Pxx": "sum(disk_stress[:, xx]) / L^2 vs Pxx", "Pyy": "sum(disk_stress[:, yy]) / L^2 vs Pyy",
              "Pxy": "sum(disk_stress[:, xy]) / L^2 vs Pxy", "mean_fragment_size": "<k> from snapshot bonds vs mean_fragment_size"}
    return [[labels[c], fmt(d, 2), where] for c, (d, where) in worst.items()]


FIGURE_STEMS = (
    ("fig2_snapshots", "Fig. 2: snapshots coloured by initial cluster"),
    ("fig3_mean_fragment_size", "Fig. 3: mean fragment size against strain"),
    ("fig4_fragment_distribution", "Fig. 4: fragment size distribution"),
    ("fig5_stress_field", "Fig. 5: local shear stress field"),
    ("fig6_shear_stress", "Fig. 6: shear stress against strain and rate"),
)


def figure_section(study, figures, output):
    lines = []
    for stem, title in FIGURE_STEMS:
        png = figures / f"{stem}.png"
        if png.exists():
            lines.append(f"### {title}\n\n![{title}]({os.path.relpath(png, output.parent)})\n")
        else:
            lines.append(f"### {title}\n\nnot made yet: `python3 -m postproc.figures.all {study.path}`\n")
    return "\n".join(lines)


ACCURACY_STUDIES = ("accuracy_dt", "accuracy_dt_lite")  # time-step studies (make study-accuracy)


def dt_study_lines(accuracy, output):
    """One time-step study's table from its speed_accuracy_dt.json."""
    if not accuracy.exists():
        return [f"Time step against accuracy ({accuracy.parent.name}): not measured yet (`make study-accuracy`).", ""]
    data = json.loads(accuracy.read_text())
    rows = []
    for log_rate, comparison in data.items():
        for r in comparison["rows"]:
            rows.append([f"10^{log_rate}", fmt(r["dt"]), r["runs"], fmt(r["wall_s_per_strain"]),
                         *(f"{fmt(r[k]['error'], 2)} (2 SE {fmt(2 * r[k]['uncertainty'], 2)})"
                           for k in ("ln_k", "shear_stress", "alpha")),
                         "yes" if r["adequate"] else "no"])
    chosen = ", ".join(f"10^{k}: {fmt(v['largest_adequate_dt'])}" for k, v in data.items())
    png = accuracy.with_suffix(".png")
    return [f"Time step against accuracy ({accuracy.relative_to(paths.ROOT)}): errors against the smallest "
            f"dt of each rate, with twice the combined seed-to-seed standard error; largest dt whose "
            f"errors all stay within it (and all smaller dts too): {chosen}.", "",
            table(["gamma_dot*", "dt", "runs", "wall s per unit strain", "error of ln<k>", "error of -Pxy",
                   "error of alpha", "adequate"], rows), "",
            f"![speed against accuracy]({os.path.relpath(png, output.parent)})", ""]


def speed_accuracy_section(output):
    """Critical time steps (make stability) and the dt study (make study-accuracy), from their output files."""
    lines = ["## Speed and accuracy", ""]
    if paths.STABILITY_RESULTS.exists():
        data = json.loads(paths.STABILITY_RESULTS.read_text())
        rows = [[c["label"], fmt(c["measured_critical_dt"], 4), fmt(c["theory_critical_dt"], 4),
                 fmt(c["relative_difference"], 2), c["criterion"]] for c in data["cases"]]
        lines += [f"Critical time steps ({paths.STABILITY_RESULTS.relative_to(paths.ROOT)}); the runs use "
                  f"dt = {fmt(data['run_default_dt'])} and, on the demo scene, refuse dt > "
                  f"{fmt(data['run_refusal_dt'], 3)} (stability_fraction x the smaller of the one-contact and the "
                  f"bond-network critical steps).", "",
                  table(["case", "measured dt_c / t0", "theory", "relative difference", "criterion"], rows), ""]
    else:
        lines += ["Critical time steps: not measured yet (`make stability`).", ""]
    for study in ACCURACY_STUDIES:
        lines += dt_study_lines(paths.FIGURES / study / "speed_accuracy_dt.json", output)
    return "\n".join(lines)


def build(study, figures, output, n_boot=common.N_BOOTSTRAP):
    """The report's text and its claims."""
    claims, notes = compute_claims(study, n_boot)
    partial = sum(r.partial for r in study.used)
    header = [
        f"# Study `{study.name}`: crushable clusters under constant-volume shear",
        "",
        f"Generated {datetime.now(timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} by "
        f"`python3 -m postproc.report {study.path}` from the run folders in `{study.path}`; "
        "every number below is computed from them.",
        "",
        f"{len(study.runs)} runs read, {len(study.used)} used ({partial} partial: still running), "
        f"{len(study.runs) - len(study.used)} not used, {len(study.skipped)} folders skipped as not runs.",
        "",
        "## Scenes",
        "",
        table(["preset", "scene files", "disks", "clusters", "L / d"], scene_rows(study)),
        "",
        "## Runs per rate (used runs)",
        "",
        table(["gamma_dot*", "runs", "partial", "seeds", "gamma reached", "wall time, total h",
               "wall time per run, min"], rate_rows(study)),
        "",
        "## Claims of the paper against this study",
        "",
        table(["claim", "paper (allowed range)", "ours", "runs", "verdict"],
              [[c.claim, c.paper, c.ours, c.runs, c.verdict] for c in claims]),
        "",
    ]
    header += [f"Note: {n}." for n in notes] + ([""] if notes else [])
    header += [
        "### Verdict rule",
        "",
        VERDICT_RULE,
        "",
        "Tolerances: " + "; ".join(f"{k} = {fmt(v)}" for k, v in TOLERANCES.items()) + ". "
        f"Fit windows and averages use the figures' defaults: beta from gamma = {fmt(common.BETA_FIT_START)} "
        f"to the plateau (tolerance {fmt(common.PLATEAU_TOLERANCE)}), stress windows of "
        f"{fmt(common.STRESS_WINDOW)} in gamma, {n_boot} bootstrap resamples.",
        "",
        "Paper quotes: " + " ".join(f"({i + 1}) \"{p['quote']}\"" for i, p in enumerate(PAPER.values())),
        "",
        "## Consistency of the run outputs",
        "",
        "Snapshots and time-series rows at the same strain should give the same numbers (to rounding, ~1e-12).",
        "",
        table(["quantity", "largest relative difference", "where"], consistency_rows(study)),
        "",
        "## Figures",
        "",
        figure_section(study, figures, output),
        speed_accuracy_section(output),
        speed_accuracy_scene.report_section(output),
        speed_accuracy_variants.report_section(output),
        onset_by_start.report_section(output),
        "## Every run",
        "",
        table(["run", "gamma_dot*", "seed", "scene", "status", "rows", "gamma reached", "gamma_max",
               "wall time, min", "used", "notes"], run_rows(study)),
        "",
    ]
    return "\n".join(header), claims


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", nargs="?", default=str(common.DEFAULT_STUDY))
    p.add_argument("--output", default=str(paths.REPORT), help="the report file (default REPORT.md)")
    p.add_argument("--figures", default=None, help="where the figures are (default figures/<study>)")
    p.add_argument("--finished-only", action="store_true")
    p.add_argument("--n-boot", type=int, default=common.N_BOOTSTRAP)
    args = p.parse_args(argv)
    study = common.load(args.study, args.finished_only)
    if not study.used:
        raise SystemExit(f"{args.study}: no usable run (of {len(study.runs)} read)")
    output = Path(args.output).resolve()
    text, claims = build(study, common.figures_dir(args.study, args.figures).resolve(), output, args.n_boot)
    output.write_text(text)
    for c in claims:
        print(f"{c.claim}: {c.verdict}")
    print(f"wrote {output}")
    return output, claims


if __name__ == "__main__":
    main()
