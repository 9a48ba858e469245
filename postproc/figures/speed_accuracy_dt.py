"""Time step against accuracy: python3 -m postproc.figures.speed_accuracy_dt runs/accuracy_dt

Reads a study whose runs differ in dt (materials/sweeps/accuracy_dt.table),
and per rate compares each dt's ensemble with that of the smallest dt (the
reference) on three observables, each averaged over the transient
gamma in [GAMMA_FROM, gamma_max]: ln <k>, the shear stress -Pxy, and the
exponent alpha of P(k) at the last snapshot. Error = |value - reference|;
the statistical uncertainty of that difference is the SE of the two
ensembles combined (sqrt(SE^2 + SE_ref^2); for alpha, the bootstrap half-widths).
A dt is adequate when every error is at most ADEQUATE_SIGMAS times its
uncertainty, i.e. the dt effect cannot be told from seed-to-seed noise.
Writes figures/<study>/speed_accuracy_dt.png|pdf and .json (the numbers).
"""
import json
import math

import numpy as np

from postproc import plotting
from postproc.figures import common
from postproc.sweep_table import run_defaults
from postproc.fragments import fragment_stats
from postproc.powerlaw import bootstrap_exponent

GAMMA_FROM = 0.5
ADEQUATE_SIGMAS = 2.0


def transient_mean(run, values, gamma_from=GAMMA_FROM):
    gamma = run.column("gamma")
    inside = gamma >= gamma_from - 1e-9
    return float(np.mean(values[inside])) if inside.any() else math.nan


def alpha_at_last_snapshot(runs):
    strain = min(max(r.snapshot_strains()) for r in runs)
    sizes = []
    for run in runs:
        snap = run.snapshot(strain, keys=("radii", "bonds"))
        sizes.append(fragment_stats(len(snap["radii"]), snap["bonds"]).sizes())
    fit = bootstrap_exponent(sizes, common.K_MIN, common.K_MAX, n_boot=common.N_BOOTSTRAP)
    return fit.alpha, 0.5 * (fit.high - fit.low) / 1.96, strain


def observables(runs):
    """Per observable: (mean, SE) over the runs of one (rate, dt)."""
    log_k = common.estimate_over_runs([transient_mean(r, np.log(common.mean_fragment_size(r))) for r in runs])
    stress = common.estimate_over_runs([transient_mean(r, common.shear_stress(r)) for r in runs])
    alpha, alpha_se, strain = alpha_at_last_snapshot(runs)
    wall = float(np.mean([r.wall_time_s / r.gamma_reached for r in runs]))
    return {"ln_k": (log_k.value, log_k.stderr), "shear_stress": (stress.value, stress.stderr),
            "alpha": (alpha, alpha_se), "wall_s_per_strain": wall, "runs": len(runs), "alpha_strain": strain}


def compare(by_dt):
    """Errors against the smallest dt, with their uncertainties, and the largest adequate dt."""
    reference_dt = min(by_dt)
    ref = by_dt[reference_dt]
    rows, adequate = [], []
    for dt in sorted(by_dt):
        obs = by_dt[dt]
        row = {"dt": dt, "wall_s_per_strain": obs["wall_s_per_strain"], "runs": obs["runs"]}
        ok = True
        for key in ("ln_k", "shear_stress", "alpha"):
            (value, se), (ref_value, ref_se) = obs[key], ref[key]
            error = abs(value - ref_value)
            sigma = math.hypot(se, ref_se)
            row[key] = {"value": value, "reference": ref_value, "error": error, "uncertainty": sigma}
            if dt != reference_dt and not error <= ADEQUATE_SIGMAS * sigma:
                ok = False
        row["adequate"] = ok
        rows.append(row)
        if ok:
            adequate.append(dt)
    chosen = max(d for d in sorted(by_dt) if all(r["adequate"] for r in rows if r["dt"] <= d))
    return {"reference_dt": reference_dt, "rows": rows, "largest_adequate_dt": chosen}


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0])
    result = {}
    for log_rate, runs in sorted(study.by_rate.items()):
        by_dt = {}
        for dt in sorted({r.config["dt"] for r in runs}):
            by_dt[dt] = observables([r for r in runs if r.config["dt"] == dt])
        result[log_rate] = compare(by_dt)
    labels = {"ln_k": r"$\ln\langle k\rangle$", "shear_stress": r"$-P^*_{xy}$", "alpha": r"$\alpha$ of $P(k)$"}
    fig, axes = plotting.plt.subplots(1, 3, figsize=(12, 4))
    for ax, key in zip(axes, labels):
        for log_rate, comparison in result.items():
            rows = [r for r in comparison["rows"] if r["dt"] != comparison["reference_dt"]]
            wall = [r["wall_s_per_strain"] for r in rows]
            line, = ax.plot(wall, [r[key]["error"] for r in rows], "o-", label=common.rate_label(log_rate))
            ax.plot(wall, [ADEQUATE_SIGMAS * r[key]["uncertainty"] for r in rows], ":", color=line.get_color())
            for r in rows:
                ax.annotate(f"dt={r['dt']:g}", (r["wall_s_per_strain"], r[key]["error"]), fontsize=7)
                if r["dt"] == run_defaults()["dt"]:  # the study's default time step
                    ax.plot(r["wall_s_per_strain"], r[key]["error"], "*", ms=14, color=line.get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time per unit strain / s (one core)")
        ax.set_ylabel(f"|error| of {labels[key]} vs smallest dt")
        ax.legend(fontsize=7)
    common.add_caption(fig, common.caption(study, f"transient gamma >= {GAMMA_FROM}", study.by_rate,
                                           extra=f"dotted: {ADEQUATE_SIGMAS:g} x the combined seed-to-seed "
                                                 "uncertainty; largest adequate dt per rate: " +
                                                 ", ".join(f"{common.rate_text(k)}: {v['largest_adequate_dt']:g}"
                                                           for k, v in result.items())))
    written = common.save(fig, args.study, "speed_accuracy_dt", args.figures)
    target = written[0].with_suffix(".json")
    target.write_text(json.dumps({str(k): v for k, v in result.items()}, indent=1))
    for path in written + [target]:
        print(f"wrote {path}")
    for log_rate, comparison in result.items():
        print(f"{common.rate_text(log_rate)}: reference dt {comparison['reference_dt']:g}, "
              f"largest adequate dt {comparison['largest_adequate_dt']:g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
