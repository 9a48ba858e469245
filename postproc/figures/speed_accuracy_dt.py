"""Time step against accuracy: python3 -m postproc.figures.speed_accuracy_dt runs/accuracy_dt

Reads a study whose runs differ in dt (materials/sweeps/accuracy_dt.table),
and per rate compares each dt's ensemble with that of the smallest dt (the
reference) on the observables of postproc/accuracy.py; the default dt is the
largest up to which every dt is adequate (its effect below seed-to-seed noise).
Writes figures/<study>/speed_accuracy_dt.png|pdf and .json (the numbers).
"""
import json

from postproc import plotting
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM, compare_row, observables
from postproc.figures import common
from postproc.sweep_table import run_defaults


def compare(by_dt):
    """Errors against the smallest dt, with their uncertainties, and the largest adequate dt."""
    reference_dt = min(by_dt)
    rows = [dict(dt=dt, **compare_row(by_dt[dt], by_dt[reference_dt], dt == reference_dt)) for dt in sorted(by_dt)]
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
