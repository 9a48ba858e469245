"""Time-step stability: (a) critical dt measured against theory per case; (b) en, et
error against dt; (c) breaking-force error against dt; (d) wall time per t0.

Reads results/stability.json and results/pair_time_step.json, written by
yade -n -x yade_scripts/stability_scan.py. Panel (a): filled markers are the
bisections (error bar: the final bracket), open ones the theory of each case
(yade_scripts/stability.py); crosses mark where the shear run stops with
RunError. Panels (b)-(d) mark the measured binary-collision limit, the shear
run's refusal limit and its default dt.
Run: python3 -m postproc.figures.stability [--figures DIR]
"""
import argparse
import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from postproc.base import paths
from postproc.plotting import save

# Written by yade_scripts/stability_scan.py (which imports these: this module needs no YADE).
STABILITY_RESULTS = paths.STABILITY_RESULTS
PAIR_TIME_STEP_RESULTS = paths.PAIR_TIME_STEP_RESULTS
STEM = "stability"
# breaking-force errors are rounding-small when a load step lands on the threshold
ERROR_FLOOR = 1e-6


def parser():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stability", default=str(STABILITY_RESULTS), help="stability.json (default %(default)s)")
    p.add_argument("--pair", default=str(PAIR_TIME_STEP_RESULTS), help="pair_time_step.json (default %(default)s)")
    p.add_argument("--figures", default=str(paths.FIGURES), help="output folder (default %(default)s)")
    return p


def read_json(path):
    try:
        with open(path) as handle:
            return json.load(handle)
    except FileNotFoundError:
        raise SystemExit(f"{path}: not found (run: yade -n -x yade_scripts/stability_scan.py)") from None


def critical_rows(stability):
    """(label, measured, low, high, theory) per case, the phase extremes and RunError limits included."""
    rows = []
    for case in stability["cases"]:
        label = case.get("label", case["case"])
        rows.append((label, case["measured_critical_dt"], *case["bracket"], case["theory_critical_dt"]))
        for extreme in case.get("phase_extremes", []):
            rows.append((f"binary collision (phase {extreme['contact_phase']:g})", extreme["measured_critical_dt"],
                         *extreme["bracket"], extreme["theory_critical_dt"]))
        if "run_error" in case:
            error = case["run_error"]
            rows.append((f"{label}: run stops (RunError)", error["measured_dt"], *error["bracket"], np.nan))
    return rows


def mark_limits(ax, stability):
    collision = next(c for c in stability["cases"] if c["case"] == "binary_collision")
    ax.axvline(collision["measured_critical_dt"], color="C3", lw=0.8, ls="--", label="binary collision $dt_c$")
    ax.axvline(stability["run_refusal_dt"], color="0.3", lw=0.8, ls=":", label="shear run refuses above")
    ax.axvline(stability["run_default_dt"], color="0.6", lw=0.8, ls="-.", label="runs' dt")


def panel_critical(ax, stability):
    rows = critical_rows(stability)
    y = np.arange(len(rows))[::-1]
    for yi, (label, measured, low, high, theory) in zip(y, rows):
        run_error = "RunError" in label
        ax.errorbar([measured], [yi], xerr=[[measured - low], [high - measured]], fmt="x" if run_error else "o",
                    color="C3" if run_error else "C0", ms=5, capsize=2)
        if np.isfinite(theory):
            ax.plot([theory], [yi], "s", mfc="none", color="k", ms=7)
            ax.annotate(f"{measured:.4f} / {theory:.4f}", (max(measured, theory), yi), xytext=(6, -3),
                        textcoords="offset points", fontsize=6)
        else:
            ax.annotate(f"{measured:.3f}", (measured, yi), xytext=(6, -3), textcoords="offset points", fontsize=6)
    ax.set_yticks(y)
    ax.set_yticklabels([row[0] for row in rows], fontsize=6)
    ax.axvline(stability["run_refusal_dt"], color="0.3", lw=0.8, ls=":")
    ax.plot([], [], "o", color="C0", label="measured (bisection)")
    ax.plot([], [], "s", mfc="none", color="k", label="theory")
    ax.plot([], [], "x", color="C3", label="shear run stops")
    ax.plot([], [], ":", color="0.3", label="shear run refuses above")
    ax.set_xlabel(r"critical time step $dt_c / t_0$")
    ax.set_xlim(0, 1.9)
    ax.legend(fontsize=6, loc="lower right")
    ax.set_title("(a) critical dt: measured / theory", fontsize=8)


def positive(values):
    values = np.abs(np.asarray(values, dtype=float))
    return np.where(values > 0, values, np.nan)


def panel_restitution(ax, rows, stability):
    dt = [r["dt"] for r in rows]
    ax.loglog(dt, positive([r["en_relative_error"] for r in rows]), "o-", ms=3,
              label=r"$|e_n / e_n^{ref} - 1|$" + f" ($e_n^{{ref}}$ = {rows[0]['en_reference']:.4f})")
    ax.loglog(dt, positive([r["et_absolute_error"] for r in rows]), "s-", ms=3,
              label=r"$|e_t - e_t^{ref}|$" + f" ($e_t^{{ref}}$ = {rows[0]['et_reference']:.3f})")
    mark_limits(ax, stability)
    ax.set_xlabel(r"$dt / t_0$")
    ax.set_ylabel("error")
    ax.legend(fontsize=6)
    ax.set_title("(b) restitution (collisions started touching)", fontsize=8)


def panel_breakage(ax, rows, stability):
    dt = [r["dt"] for r in rows]
    for key, bound, marker, colour, label in (
            ("tension_relative_error", "tension_load_step", "o", "C0", r"tension $|F/F_{n0} - 1|$"),
            ("shear_relative_error", "shear_load_step", "s", "C1", r"shear at $F_n = 0$: $|F/F_{t0} - 1|$")):
        error = np.maximum(np.abs([r[key] for r in rows]), ERROR_FLOOR)
        ax.loglog(dt, error, marker + "-", ms=3, color=colour, label=label)
        ax.loglog(dt, [r[bound] for r in rows], ":", color=colour, lw=0.8, label="one load step")
    mark_limits(ax, stability)
    ax.set_ylim(0.5 * ERROR_FLOOR, None)
    ax.set_xlabel(r"$dt / t_0$")
    ax.set_ylabel("relative error")
    ax.legend(fontsize=6)
    ax.set_title(f"(c) breaking force, kinematic loading (errors < {ERROR_FLOOR:g} drawn at it)", fontsize=8)


def panel_wall(ax, rows, stability):
    dt = np.array([r["dt"] for r in rows])
    wall = np.array([r["wall_s_per_t0"] for r in rows])
    ax.loglog(dt, wall, "o-", ms=3, label="two-disk bonded pair, O.run")
    ax.loglog(dt, wall[0] * dt[0] / dt, "k:", lw=0.8, label=r"$\propto 1/dt$")
    mark_limits(ax, stability)
    ax.set_xlabel(r"$dt / t_0$")
    ax.set_ylabel(r"wall seconds per $t_0$")
    ax.legend(fontsize=6)
    ax.set_title("(d) wall time", fontsize=8)


def main(argv=None):
    args = parser().parse_args(argv)
    stability = read_json(args.stability)
    rows = read_json(args.pair)["rows"]
    fig, axes = plt.subplots(2, 2, figsize=(10.0, 7.5))
    panel_critical(axes[0, 0], stability)
    panel_restitution(axes[0, 1], rows, stability)
    panel_breakage(axes[1, 0], rows, stability)
    panel_wall(axes[1, 1], rows, stability)
    variant = stability["variant"]["name"]
    fig.suptitle(f"Time-step stability, variant {variant}: reduced units (d = m = kn = 1); "
                 f"YADE {stability['yade_version']}", fontsize=8)
    fig.tight_layout()
    written = save(fig, Path(args.figures) / STEM)
    for path in written:
        print(f"wrote {path}")
    return written


if __name__ == "__main__":
    main()
