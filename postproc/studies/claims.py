"""The paper's claims (postproc.paper) checked against a study of shear rates (demo, ensemble, lite, paper).

compute_claims(study) gives one Claim per claim and rate: our value, its
interval and the verdict of postproc.paper.VERDICT_RULE. Every number comes
from postproc.estimates with the figures' default parameters.
"""
import math

import numpy as np

from postproc import estimates
from postproc.paper import DISAGREES, NOT_MEASURED, PAPER, TOLERANCES, Claim, verdict
from postproc.text import fmt, fmt_interval, fmt_range, rate_text, runs_text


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
        estimate = estimates.estimate_over_runs(list(per_scene.values()))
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
        at_paper = estimates.estimate_over_runs([np.interp(paper["value"], m.curve.gamma, k) / k[0]
                                              for k in m.curve.per_run] if end >= paper["value"] else [])
        context = (f"; at gamma = {fmt(paper['value'])} <k>/<k>(0) = {fmt(at_paper.value)} ± "
                   f"{fmt(at_paper.stderr, 2)}" if at_paper.n else "")
        v = verdict(e.value, interval, allowed)
        if not np.isfinite(m.onset):
            # never fell by 10 %: too early to say, unless the data already pass the allowed range
            v = DISAGREES if end > allowed[1] else NOT_MEASURED
        never = int(m.curve.n_runs - e.n)
        rows.append(Claim(
            "onset", f"<k> starts to fall near gamma ~ {fmt(paper['value'])} ({rate_text(log_rate)})",
            f"{fmt(paper['value'])}; near = {fmt_range(allowed)}", allowed, e.value, interval,
            f"ensemble <k> below {fmt(estimates.ONSET_FRACTION * 100)} % of <k>(0) from gamma = {fmt(m.onset)}; "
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
            "beta", f"<k> ~ gamma^-beta in the transient ({rate_text(log_rate)})",
            fmt_range(paper["range"]), paper["range"], e.value, interval,
            f"beta = {fmt(e.value)} ± {fmt(e.stderr, 2)} (SE over {e.n} runs), {fmt_interval(interval)}; "
            f"fit over gamma {fmt(m.window[0])}..{fmt(m.window[1])}",
            runs_text(m.curve.runs), verdict(e.value, interval, paper["range"]), log_rate))
    return rows


def claim_alpha(study, n_boot):
    rows = []
    paper = PAPER["alpha"]
    strain, note = estimates.distribution_strain(study.used, paper["strain"])
    for log_rate, runs in study.by_rate.items():
        fast = log_rate >= paper["fast_log_rate"] - 1e-9
        if fast:
            allowed = (paper["value"], math.inf)
            paper_text = f"steeper than 11/6 at gamma_dot* >~ 10^{fmt(paper['fast_log_rate'])}: {fmt_range(allowed)}"
        else:
            tol = TOLERANCES["well_fitted"]
            allowed = (paper["value"] - tol, paper["value"] + tol)
            paper_text = f"11/6 = {fmt(paper['value'])} at intermediate rates: {fmt_range(allowed)}"
        m = None if strain is None else estimates.measure_alpha(runs, strain, estimates.K_MIN, paper["k_max"], n_boot)
        if m is None:
            rows.append(Claim("alpha", f"P(k) ~ k^-alpha, k <~ 100 ({rate_text(log_rate)})", paper_text,
                              allowed, math.nan, (math.nan, math.nan), "no snapshot", runs_text(runs),
                              NOT_MEASURED, log_rate))
            continue
        b = m.exponent
        interval = m.interval()
        v = verdict(b.alpha, interval, allowed)
        if strain != paper["strain"]:
            v = NOT_MEASURED + f" (gamma = {fmt(paper['strain'])} not reached)"
        rows.append(Claim(
            "alpha", f"P(k) ~ k^-alpha for k <~ 100 at gamma = {fmt(paper['strain'])} ({rate_text(log_rate)})",
            paper_text, allowed, b.alpha, interval,
            f"alpha = {fmt(b.alpha)}, {fmt_interval(interval)} (MLE, k in {estimates.K_MIN}..{paper['k_max']}, "
            f"{b.n_samples} fragments; run bootstrap alone {fmt_interval((b.low, b.high))}) at gamma = {fmt(strain)}",
            runs_text(m.runs), v, log_rate))
    return rows, note


def claim_stress_strain(study):
    rows = []
    start = PAPER["stress_rate"]["strains"][0]
    tol = TOLERANCES["almost"]
    allowed = (-tol, tol)
    for log_rate, runs in study.by_rate.items():
        e, end = estimates.relative_stress_change(runs, start, estimates.STRESS_WINDOW)
        interval = e.interval()
        rows.append(Claim(
            "stress_strain", f"global -Pxy almost independent of gamma ({rate_text(log_rate)})",
            f"relative change {fmt_range(allowed)}", allowed, e.value, interval,
            f"with P = -Pxy: (P(end) - P({fmt(start)})) / P({fmt(start)}) = {fmt(e.value)} ± {fmt(e.stderr, 2)} "
            f"(SE over {e.n} runs), {fmt_interval(interval)}; windows of {fmt(estimates.STRESS_WINDOW)} in gamma, "
            f"end = gamma {fmt(end)}",
            runs_text(runs), verdict(e.value, interval, allowed) if e.n else NOT_MEASURED, log_rate))
    return rows


def claim_stress_rate(study):
    rows = []
    paper = PAPER["stress_rate"]
    limit = TOLERANCES["much_weaker"] * paper["value"]
    allowed = (-limit, limit)
    for strain in paper["strains"]:
        points, fit = estimates.stress_vs_rate(study.by_rate, strain, estimates.STRESS_WINDOW)
        e = fit.estimate()
        interval = e.interval()
        used = [r for lr in points for r in study.by_rate[lr]
                if np.isfinite(estimates.window_mean(r, estimates.shear_stress, strain, estimates.STRESS_WINDOW))]
        if len(points) < 2:
            v = NOT_MEASURED + (f" (gamma = {fmt(strain)} not reached)" if not points else " (one rate)")
        else:
            v = verdict(e.value, interval, allowed)
        values = ", ".join(f"{rate_text(lr)}: {fmt(p.value)} ± {fmt(p.stderr, 2)}" for lr, p in points.items())
        rows.append(Claim(
            "stress_rate", f"rate dependence of -Pxy much weaker than Bagnold (gamma = {fmt(strain)})",
            f"Bagnold slope {fmt(paper['value'])}; much weaker: {fmt_range(allowed)}", allowed, e.value, interval,
            f"log-log slope {fmt(e.value)} ± {fmt(e.stderr, 2)}, {fmt_interval(interval)} over "
            f"{len(points)} rates; -Pxy/kn: {values or 'none'}",
            runs_text(used), v))
    return rows


def compute_claims(study, n_boot=estimates.N_BOOTSTRAP):
    """All rows of the claims table, and notes (e.g. the strain P(k) was measured at)."""
    measurements = {lr: estimates.measure_beta(runs) for lr, runs in study.by_rate.items()}
    alpha_rows, alpha_note = claim_alpha(study, n_boot)
    rows = (claim_initial_size(study) + claim_onset(study, measurements) + claim_beta(study, measurements)
            + alpha_rows + claim_stress_strain(study) + claim_stress_rate(study))
    return rows, [n for n in (alpha_note,) if n]
