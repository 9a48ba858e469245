"""Shear at constant pressure: the plain-disk mu(I) and phi(I), set beside published laws.

    python3 -m postproc.study pressure [--archive]   (make study-pressure; make redraw STUDY=pressure)

Reads the anchor study (runs/pressure_anchor, or its archive results/pressure_anchor): plain disks
(variant plain_disks) sheared at a constant pressure P over a range of rates. Per run, over the
second half of its strain (WINDOW): mu = -<Pxy> / <Pyy>, phi = <phi> and the inertial number
I = gamma_dot t_i(<Pyy>) of the pressure the disks actually carried (t_i = d_mean sqrt(rho / P),
materials.params.Material.inertial_time), with <Pyy> / P, how well the servo held it; and the
window's two halves apart, the steadiness test (a cell is steady where the halves' mean mu and phi
agree: STEADY_LEVEL, STEADY_TOLERANCE). Per rate: mean +- standard
error over seeds. The published forms mu = mu_min + b I and phi = phi_max - a I are fitted to the
cells' means (weighted by their standard errors) over the range the published lines hold
(postproc/published_rheology.py: da Cruz et al. 2005, 10^-2 <= I <= 0.2) and over every cell,
and set beside da Cruz et al. (mu_p = 0.4) and GDR MiDi (phi only). With the clusters' study
(pressure_crushable): each cell's steady reading, its readings along the strain, the verdict on "behaves
as non-crushable" against the plain disks, the uncrushable limit and, where the constant-volume study
(ensemble) ran the same scenes, rate and dt, <k> against constant volume. Writes
figures/pressure/pressure.json and reports/pressure.md; the charts are postproc/figures/pressure.py.
YADE-free.
"""
import argparse
import math
from pathlib import Path

import numpy as np
from scipy import stats

from materials import params
from postproc import cli, estimates
from postproc.base import paths
from postproc.ensemble import mean_and_sem
from postproc.paper import AGREES, DISAGREES, INCONCLUSIVE, PAPER, TOLERANCES
from postproc.published_rheology import DA_CRUZ, GDR_MIDI, PUBLISHED, SOURCES
from postproc.runs import open_study
from postproc.text import fmt, link, rate_text, table

NAME = "pressure"
ANCHOR = "pressure_anchor"
ARMS = "pressure_anchor_arms"
CRUSHABLE_STUDY = "pressure_crushable"
CRUSHABLE = "frictvisco"  # today's model, the crushable clusters the plain disks are set beside
PLAIN = "plain_disks"
UNCRUSHABLE = "unbreakable_clusters"  # bonds that never break: the uncrushable limit
SAME_I = 0.1  # two cells are at the same I where their I differ by less than this fraction of it
WINDOW = 0.5          # the steady window: the last half of each run's strain
# Steady: the window's two halves differ by less than the 95 % two-sided t interval of the difference over
# seeds, or by less than STEADY_TOLERANCE of the value (a drift too small to matter to mu(I) or phi(I)).
STEADY_LEVEL = 0.95
STEADY_TOLERANCE = 0.02
HELD = 0.05           # the servo holds P where the window's <Pyy> is within this fraction of it
# the published parameter sets the report sets ours beside (postproc/published_rheology.py)
MU_REFERENCE = "da_cruz_2005_mu0.4"
PHI_REFERENCES = ("da_cruz_2005_mu0.4", "gdr_midi_2004_plane_shear")
FRICTIONLESS = "da_cruz_2005_mu0"


def result_file(figures_dir=None):
    return cli.result_file(NAME, figures_dir, NAME)


def window_means(run, start, end):
    """<-Pxy>, <Pyy>, <phi> over rows with start <= gamma <= end."""
    gamma = run.column("gamma")
    rows = (gamma >= start - 1e-9) & (gamma <= end + 1e-9)
    return (float(np.mean(-run.column("Pxy")[rows])), float(np.mean(run.column("Pyy")[rows])),
            float(np.mean(run.column("phi")[rows])))


def run_reading(run):
    """One run's steady-window reading (see the module's note)."""
    end = run.gamma_end
    start = (1.0 - WINDOW) * end
    shear, pyy, phi = window_means(run, start, end)
    material = params.material_of(run.info["physics"]["material"])
    target = float(run.config["pressure"])
    middle = 0.5 * (start + end)
    halves = [window_means(run, a, b) for a, b in ((start, middle), (middle, end))]
    return {"seed": run.seed, "mu": shear / pyy, "phi": phi, "pyy_over_p": pyy / target,
            "I": run.rate * material.inertial_time(pyy), "I_target": run.rate * material.inertial_time(target),
            "dmu_halves": halves[1][0] / halves[1][1] - halves[0][0] / halves[0][1],
            "dphi_halves": halves[1][2] - halves[0][2], "window": [start, end]}


def mean_se(values):
    mean, se = mean_and_sem(values)
    return {"mean": float(mean), "se": float(se)}


def cell(log_rate, runs):
    readings = [run_reading(r) for r in runs]
    out = {"log_rate": log_rate, "runs": len(readings), "seeds": sorted(r["seed"] for r in readings),
           "pressure": float(runs[0].config["pressure"]), "gamma_end": min(r.gamma_end for r in runs)}
    for key in ("mu", "phi", "I", "I_target", "pyy_over_p", "dmu_halves", "dphi_halves"):
        out[key] = mean_se([r[key] for r in readings])
    if len(readings) > 1:
        t = float(stats.t.ppf(0.5 + 0.5 * STEADY_LEVEL, len(readings) - 1))
        out["steady"] = all(abs(out[d]["mean"]) <= max(t * out[d]["se"], STEADY_TOLERANCE * out[k]["mean"])
                            for d, k in (("dmu_halves", "mu"), ("dphi_halves", "phi")))
    else:
        out["steady"] = None
    out["held"] = abs(out["pyy_over_p"]["mean"] - 1.0) <= HELD
    return out


def fit_line(cells, key, i_range=None):
    """y = c0 + c1 I over the cells (weights 1/se^2; equal weights where a cell has one run), with the
    two constants' standard errors from the fit's covariance scaled by its reduced chi^2 (at least 1)."""
    chosen = [c for c in cells if i_range is None or i_range[0] <= c["I"]["mean"] <= i_range[1]]
    if len(chosen) < 3:
        return None
    x = np.array([c["I"]["mean"] for c in chosen])
    y = np.array([c[key]["mean"] for c in chosen])
    se = np.array([c[key]["se"] for c in chosen])
    w = 1.0 / se ** 2 if np.all(np.isfinite(se)) and np.all(se > 0) else np.ones_like(x)
    design = np.column_stack([np.ones_like(x), x])
    normal = design.T @ (design * w[:, None])
    coef = np.linalg.solve(normal, design.T @ (w * y))
    residual = y - design @ coef
    dof = len(x) - 2
    scale = max(1.0, float(np.sum(w * residual ** 2)) / dof) if dof > 0 else 1.0
    cov = np.linalg.inv(normal) * scale
    return {"c0": float(coef[0]), "c1": float(coef[1]), "se0": float(math.sqrt(cov[0, 0])),
            "se1": float(math.sqrt(cov[1, 1])), "cov01": float(cov[0, 1]), "cells": len(chosen),
            "I_range": [float(x.min()), float(x.max())]}


def line_at(fit, inertial):
    """The fitted line at I, with its standard error from the constants' covariance."""
    var = fit["se0"] ** 2 + inertial ** 2 * fit["se1"] ** 2 + 2 * inertial * fit["cov01"]
    return {"mean": fit["c0"] + fit["c1"] * inertial, "se": math.sqrt(max(var, 0.0))}


def against_anchor(crushable, fits):
    """Each plain-disk cell of the crushable study (the clusters' scenes, their P and kn / P) against the
    anchor's lines fitted over all its cells, at the cell's I: what the scene and the stiffness do to the
    disks alone."""
    if not crushable or not fits["mu"]["all"] or not fits["phi"]["all"]:
        return []
    out = []
    for c in (c for c in crushable["cells"] if c["variant"] == PLAIN):
        inertial = c["I"]["mean"]
        lines = {key: line_at(fits[key]["all"], inertial) for key in ("mu", "phi")}
        low, high = fits["mu"]["all"]["I_range"]
        out.append({"preset": c["preset"], "pressure": c["pressure"], "stiffness": c["stiffness"], "I": c["I"],
                    "inside": low <= inertial <= high, "mu": c["mu"], "phi": c["phi"], "line": lines,
                    "dmu": difference(c["mu"], lines["mu"]), "dphi": difference(c["phi"], lines["phi"])})
    return out


def published_value(name, key):
    entry = PUBLISHED[name][key]
    return entry["value"]


def measure(anchor_dir, arms_dir=None, crushable_dir=None, volume_dir=None):
    study = open_study(anchor_dir, finished_only=True)
    plain = [r for r in study.used if r.config.get("variant") == PLAIN and float(r.config.get("pressure", 0)) > 0]
    by_rate = {}
    for run in plain:
        by_rate.setdefault(run.log_rate, []).append(run)
    cells = [cell(lr, runs) for lr, runs in sorted(by_rate.items())]
    linear = tuple(published_value(MU_REFERENCE, "I_range"))
    fits = {"mu": {"published_range": fit_line(cells, "mu", linear), "all": fit_line(cells, "mu")},
            "phi": {"published_range": fit_line(cells, "phi", linear), "all": fit_line(cells, "phi")}}
    mu_p = params.material_of(plain[0].info["physics"]["material"]).mu if plain else None
    crushable = measure_crushable(crushable_dir, volume_dir=volume_dir) if crushable_dir is not None else None
    published = {name: {k: PUBLISHED[name][k]["value"] for k in ("mu_min", "b", "nu_max", "a", "I_range")
                        if k in PUBLISHED[name]} for name in (MU_REFERENCE, FRICTIONLESS, *PHI_REFERENCES)}
    return {"study": anchor_dir.name, "cells": cells, "fits": fits, "mu_p": mu_p, "published": published,
            "sources": {k: SOURCES[k]["citation"] for k in (DA_CRUZ, GDR_MIDI)},
            "window": WINDOW, "steady_level": STEADY_LEVEL, "steady_tolerance": STEADY_TOLERANCE, "held": HELD,
            "arms": measure_arms(arms_dir, cells, settings(plain[0])) if arms_dir is not None and plain else None,
            "crushable": crushable, "against_anchor": against_anchor(crushable, fits)}


def settings(run):
    """What an arm may change from the anchor: material file, dt, pressure, scene."""
    return {"material": Path(run.config["material"]).stem, "dt": run.config["dt"],
            "P": run.config["pressure"], "scene": run.preset}


def arm_of(run, anchor):
    """An arm run's label: what its settings change from the anchor's (settings(anchor run))."""
    return ", ".join(f"{key} {fmt(value) if isinstance(value, float) else value}"
                     for key, value in settings(run).items() if value != anchor[key])


def difference(a, b):
    """a - b of two mean_se records, with the combined standard error."""
    return {"mean": a["mean"] - b["mean"], "se": math.hypot(a["se"], b["se"])}


def intercept(cells):
    """mu_min of the line through two cells (mean and SE propagated; the two cells independent)."""
    (x1, m1), (x2, m2) = ((c["I"]["mean"], c["mu"]) for c in cells)
    w1, w2 = x2 / (x2 - x1), -x1 / (x2 - x1)
    return {"mean": w1 * m1["mean"] + w2 * m2["mean"], "se": math.hypot(w1 * m1["se"], w2 * m2["se"])}


def measure_arms(arms_dir, anchor_cells, anchor):
    """Per arm and per cell: mu and phi beside the anchor's cell at the same target I, their
    differences, and each arm's two-cell mu_min beside the anchor's through the same two I.
    anchor: settings() of the anchor's runs."""
    study = open_study(arms_dir, finished_only=True)
    groups = {}
    for run in study.used:
        groups.setdefault(arm_of(run, anchor), {}).setdefault(run.log_rate, []).append(run)
    by_target = {round(math.log10(c["I_target"]["mean"]), 3): c for c in anchor_cells}
    arms = []
    for label, by_rate in sorted(groups.items()):
        cells = [cell(lr, runs) for lr, runs in sorted(by_rate.items())]
        rows = []
        for c in cells:
            base = by_target.get(round(math.log10(c["I_target"]["mean"]), 3))
            rows.append({"cell": c, "anchor": base,
                         "dmu": difference(c["mu"], base["mu"]) if base else None,
                         "dphi": difference(c["phi"], base["phi"]) if base else None})
        two = len(cells) == 2 and all(r["anchor"] for r in rows)
        first = next(iter(by_rate.values()))[0]
        arms.append({"arm": label, "rows": rows, "mu_min": intercept(cells) if two else None,
                     "anchor_mu_min": intercept([r["anchor"] for r in rows]) if two else None,
                     "mu_p": params.material_of(first.info["physics"]["material"]).mu})
    return {"study": arms_dir.name, "arms": arms}


def estimate_text(value, se, digits=3):
    return f"{fmt(value, digits)} +- {fmt(se, 1)}" if math.isfinite(se) else fmt(value, digits)


def cell_row(c):
    return [rate_text(c["log_rate"]), estimate_text(c["I"]["mean"], c["I"]["se"]),
            estimate_text(c["mu"]["mean"], c["mu"]["se"]), estimate_text(c["phi"]["mean"], c["phi"]["se"]),
            estimate_text(c["pyy_over_p"]["mean"], c["pyy_over_p"]["se"]) + ("" if c["held"] else " (not held)"),
            steady_text(c["steady"]), str(c["runs"]), fmt(c["gamma_end"], 2)]


def fit_rows(data):
    rows = []
    for key, names, symbols in (("mu", (MU_REFERENCE,), ("mu_min", "b")), ("phi", PHI_REFERENCES, ("nu_max", "a"))):
        sign = 1.0 if key == "mu" else -1.0
        for label, fit in data["fits"][key].items():
            if fit is None:
                rows.append([key, label, "fewer than 3 cells", "", ""])
                continue
            rows.append([key, f"ours, {label.replace('_', ' ')} (I {fmt(fit['I_range'][0], 2)}..{fmt(fit['I_range'][1], 2)}, "
                              f"{fit['cells']} cells)", estimate_text(fit["c0"], fit["se0"]),
                         estimate_text(sign * fit["c1"], fit["se1"]), ""])
        for name in names:
            p = data["published"][name]
            rows.append([key, name, fmt(p.get(symbols[0])), fmt(p.get(symbols[1])),
                         f"{fmt(p['I_range'][0])}..{fmt(p['I_range'][1])}" if p.get("I_range") else ""])
    return rows


def direction_text(data):
    """What the lower contact friction (ours against da Cruz's 0.4) should do, and whether ours does it."""
    fit_mu, fit_phi = data["fits"]["mu"]["published_range"], data["fits"]["phi"]["published_range"]
    ref = data["published"][MU_REFERENCE]
    frictionless = data["published"][FRICTIONLESS]
    if fit_mu is None or fit_phi is None:
        return "Too few cells in the published range for the comparison yet."
    lower = fit_mu["c0"] < ref["mu_min"]
    above = fit_mu["c0"] > frictionless["mu_min"]
    higher = fit_phi["c0"] > ref["nu_max"]
    return (f"Our contact friction is {fmt(data['mu_p'])} against da Cruz et al.'s 0.4. Lower friction should "
            f"lower mu_min (theirs: {fmt(ref['mu_min'])} at 0.4, {fmt(frictionless['mu_min'])} without friction) and "
            f"raise phi_max (\"nu_max is a decreasing function of mu\"; {fmt(ref['nu_max'])} at 0.4, "
            f"{fmt(frictionless['nu_max'])} at 0). Ours: mu_min {fmt(fit_mu['c0'])} "
            f"({'below' if lower else 'not below'} {fmt(ref['mu_min'])}, {'above' if above else 'not above'} "
            f"{fmt(frictionless['mu_min'])}), phi_max {fmt(fit_phi['c0'])} ({'above' if higher else 'not above'} "
            f"{fmt(ref['nu_max'])}): {'both move the way they should' if lower and above and higher else 'see the table'}. "
            "Their restitution, polydispersity and stiffness are not ours either (docs/mu_of_i_sources.md says "
            "what each should do); a periodic cell compares with their thick-layer values.")


SIGNIFICANT = 2.0  # an arm moves a reading where the change exceeds this many combined standard errors


# ---------------------------------------------------------------- crushable clusters (pressure_crushable)

STRAINS = (0.1, 0.5, 1.0, 5.0)  # where the report reads <k>/<k>(0), mu and phi along the strain
CURVE_BLOCK = 0.1  # the figure's curves: means over strain blocks this wide
# the constant-volume runs set beside the constant-pressure ones: the ensemble study's demo scenes at the
# pressure runs' dt, paired by scene file (VOLUME_KEYS)
VOLUME_STUDY = "ensemble"
VOLUME_KEYS = ("scene", "variant", "dt")  # and the rate (Run.log_rate)


# what the figure's lines and the strain table read of each run: its whole column
CURVE_QUANTITIES = (("k_ratio", estimates.k_ratio), ("mu", lambda r: r.column("mu")),
                    ("phi", lambda r: r.column("phi")))
ALONG_QUANTITIES = (*CURVE_QUANTITIES, ("largest", lambda r: r.column("largest_fragment")))


def curves(runs):
    """<k>/<k>(0), mu and phi against the strain: the runs' mean over blocks of CURVE_BLOCK on the strains
    all of them reach (the figure's lines)."""
    out = {}
    for key, quantity in CURVE_QUANTITIES:
        curve = estimates.ensemble(runs, quantity)
        centres, means = estimates.block_average(curve.gamma, curve.mean, CURVE_BLOCK)
        out[key] = means.tolist()
    out["gamma"] = centres.tolist()
    return out


def consolidation_reading(runs):
    """The consolidation's bonds lost (a fraction of those before), its height strain and final phi,
    mean +- SE over runs (None for runs that did not consolidate)."""
    records = [r.info.get("consolidation") for r in runs]
    if not all(records):
        return None
    bonded = all(c["bonds_before"] for c in records)  # plain disks have none to lose
    return {"bonds_lost": mean_se([1.0 - c["bonds_after"] / c["bonds_before"] for c in records]) if bonded else None,
            "strain_yy": mean_se([c["strain_yy"] for c in records]), "phi": mean_se([c["phi"] for c in records]),
            "time": mean_se([c["time"] for c in records])}


def along_strain(runs):
    """<k>/<k>(0), mu, phi and the largest fragment (disks) at STRAINS (each run's nearest row), mean +- SE;
    a strain some run does not reach is left out."""
    columns = {key: [quantity(r) for r in runs] for key, quantity in ALONG_QUANTITIES}  # once, not per strain
    out = {}
    for strain in STRAINS:
        if not all(reaches(r, strain) for r in runs):
            continue
        rows = [nearest_row(r, strain) for r in runs]
        out[fmt(strain)] = {key: mean_se([c[i] for c, i in zip(values, rows)]) for key, values in columns.items()}
    return out


def reaches(run, strain):
    """The run recorded a row within half a record interval of the strain, or beyond it."""
    return run.gamma_end >= strain - 0.5 * run.record_interval


def nearest_row(run, strain):
    """The index of the run's row nearest the strain."""
    return int(np.argmin(np.abs(run.column("gamma") - strain)))


def volume_key(run):
    return (*(str(run.config[k]) for k in VOLUME_KEYS), run.log_rate)


def against_constant_volume(runs, volume_by_key):
    """<k>(gamma) at constant pressure against constant volume: each run beside the constant-volume run of
    its scene file, model, rate and dt (volume_by_key: those runs by volume_key), both over the scene's <k>
    (the constant-volume run's first row: the pressure run's first row already follows its consolidation,
    which breaks bonds), at 0 and STRAINS where every run of the pairs reached; mean +- SE over the pairs,
    and the paired difference. None where no run has a pair."""
    pairs = [(r, volume_by_key[volume_key(r)]) for r in runs if volume_key(r) in volume_by_key]
    if not pairs:
        return None
    scene = np.array([v.column("mean_fragment_size")[0] for _, v in pairs])
    rows = {}
    for strain in (0.0, *STRAINS):
        if not all(reaches(run, strain) for pair in pairs for run in pair):
            continue
        at = [np.array([run.column("mean_fragment_size")[nearest_row(run, strain)] for run in side]) / scene
              for side in zip(*pairs)]
        rows[fmt(strain)] = {"pressure": mean_se(at[0]), "volume": mean_se(at[1]), "difference": mean_se(at[0] - at[1])}
    return {"seeds": sorted(p.seed for p, _ in pairs), "start": pairs[0][1].config.get("start"),
            "scene_k": mean_se(scene), "rows": rows}


def crushable_cells(study_dir, volume_dir=None):
    """One cell per scene, variant, pressure and rate: the steady reading (run_reading), the consolidation,
    the readings along the strain, the scene's cluster scale (cluster_scale) and, for the crushable model
    where the constant-volume study has its scenes, <k> against constant volume (against_constant_volume)."""
    volume_by_key = {volume_key(v): v for v in open_study(volume_dir, finished_only=True).used} \
        if volume_dir is not None else {}
    study = open_study(study_dir, finished_only=True)
    groups = {}
    for run in study.used:
        groups.setdefault((run.preset, run.config["variant"], float(run.config["pressure"]), run.log_rate),
                          []).append(run)
    cells = []
    for (preset, variant, pressure, log_rate), runs in sorted(groups.items()):
        c = cell(log_rate, runs)
        material = params.material_of(runs[0].info["physics"]["material"])
        c.update(preset=preset, variant=variant, strength=pressure * material.diameter_small / material.Fn0,
                 stiffness=material.kn / pressure, consolidation=consolidation_reading(runs),
                 along=along_strain(runs), curves=curves(runs), cluster_scale=cluster_scale(runs[0]),
                 constant_volume=against_constant_volume(runs, volume_by_key) if variant == CRUSHABLE else None)
        cells.append(c)
    return cells


def non_crushable_verdicts(cells, crushable, reference):
    """Per pressure and rate where both ran: the crushable cell's steady mu and phi against the reference's
    (plain disks), their differences and the verdict on "behaves as non-crushable": agrees where both
    differences' 95 % intervals lie within the tolerances (TOLERANCES behaves_as_*), disagrees where
    either lies wholly outside, else inconclusive."""
    index = {(c["preset"], c["variant"], c["pressure"], c["log_rate"]): c for c in cells}
    out = []
    for (preset, variant, pressure, log_rate), c in sorted(index.items()):
        ref = index.get((preset, reference, pressure, log_rate))
        if variant != crushable or ref is None:
            continue
        dof = min(c["runs"], ref["runs"]) - 1
        q = float(stats.t.ppf(0.975, dof)) if dof >= 1 else math.nan
        verdicts, diffs = [], {}
        for key, tolerance in (("mu", TOLERANCES["behaves_as_mu"] * ref["mu"]["mean"]),
                               ("phi", TOLERANCES["behaves_as_phi"])):
            d = difference(c[key], ref[key])
            low, high = d["mean"] - q * d["se"], d["mean"] + q * d["se"]
            diffs[key] = dict(d, interval=[low, high], tolerance=tolerance)
            verdicts.append(AGREES if -tolerance <= low and high <= tolerance else
                            DISAGREES if high < -tolerance or low > tolerance else INCONCLUSIVE)
        verdict = (AGREES if all(v == AGREES for v in verdicts) else
                   DISAGREES if DISAGREES in verdicts else INCONCLUSIVE)
        out.append({"preset": preset, "pressure": pressure, "log_rate": log_rate, "I": c["I"], "gamma_end": min(c["gamma_end"], ref["gamma_end"]),
                    "k_ratio_end": c["along"].get(fmt(STRAINS[-1]), {}).get("k_ratio"),
                    "diff": diffs, "verdict": verdict})
    return out


def cluster_scale(run):
    """D / d_mean sqrt(phi_c): a cluster grain's inertial number over the disks' (I_D = gamma_dot D
    sqrt(rho phi_c / P), D the scene's mean cluster diameter by number, phi_c the packing's cluster fraction,
    rho phi_c a cluster's mass per area); None for a run without its scene's cluster sizes."""
    scene = run.info.get("physics", {}).get("scene", {})
    spec, fraction = scene.get("spec"), scene.get("packing", {}).get("cluster", {}).get("packing_fraction")
    if not spec or not fraction:
        return None
    material = params.material_of(run.info["physics"]["material"])
    counts = ((spec["n_small"], spec["N_small"]), (spec["n_large"], spec["N_large"]))
    diameter = (sum(n * material.cluster_diameter(size, fraction) for n, size in counts)
                / sum(n for n, _ in counts))
    return diameter / material.mean_diameter * math.sqrt(fraction)


def uncrushable_comparisons(cells):
    """Each unbreakable cell beside every crushable and plain-disk cell at the same I (within SAME_I), on any
    scene and pressure: their steady mu and phi and the differences, with the unbreakable grains' own I_D."""
    out = []
    for c in (c for c in cells if c["variant"] == UNCRUSHABLE):
        scale = c["cluster_scale"]
        for ref in cells:
            if ref["variant"] not in (CRUSHABLE, PLAIN):
                continue
            if abs(ref["I"]["mean"] - c["I"]["mean"]) > SAME_I * c["I"]["mean"]:
                continue
            out.append({"preset": c["preset"], "pressure": c["pressure"], "log_rate": c["log_rate"], "I": c["I"],
                        "I_D": None if scale is None else c["I"]["mean"] * scale, "steady": c["steady"],
                        "mu": c["mu"], "phi": c["phi"], "against": {k: ref[k] for k in
                                                                   ("preset", "variant", "pressure", "log_rate", "I")},
                        "mu_diff": difference(c["mu"], ref["mu"]), "phi_diff": difference(c["phi"], ref["phi"])})
    return out


def measure_crushable(study_dir, crushable=CRUSHABLE, volume_dir=None):
    cells = crushable_cells(study_dir, volume_dir)
    return {"study": study_dir.name, "cells": cells, "volume_study": volume_dir.name if volume_dir else None,
            "verdicts": non_crushable_verdicts(cells, crushable, PLAIN),
            "uncrushable": uncrushable_comparisons(cells), "same_i": SAME_I,
            "quote": PAPER["non_crushable"]["quote"], "tolerances": {k: TOLERANCES[k] for k in
                                                                     ("behaves_as_mu", "behaves_as_phi")}}


def crushable_rows(data):
    rows = []
    for c in data["cells"]:
        cons = c["consolidation"]
        at_end = c["along"].get(fmt(STRAINS[-1]), {})
        rows.append([c["preset"], c["variant"], fmt(c["pressure"]), fmt(c["strength"], 2), fmt(c["stiffness"], 3),
                     rate_text(c["log_rate"]), estimate_text(c["I"]["mean"], c["I"]["se"]),
                     estimate_text(cons["bonds_lost"]["mean"], cons["bonds_lost"]["se"]) if cons and cons["bonds_lost"]
                     else "-",
                     estimate_text(at_end["k_ratio"]["mean"], at_end["k_ratio"]["se"]) if at_end else "-",
                     estimate_text(c["mu"]["mean"], c["mu"]["se"]), estimate_text(c["phi"]["mean"], c["phi"]["se"]),
                     steady_text(c["steady"]), str(c["runs"]), fmt(c["gamma_end"], 2)])
    return rows


def steady_text(steady):
    return {True: "yes", False: "no", None: "one run"}[steady]


def along_rows(data):
    rows = []
    for c in data["cells"]:
        for strain, r in c["along"].items():
            rows.append([c["preset"], c["variant"], fmt(c["pressure"]), rate_text(c["log_rate"]), strain,
                         estimate_text(r["k_ratio"]["mean"], r["k_ratio"]["se"]),
                         *(estimate_text(r[k]["mean"], r[k]["se"]) for k in ("mu", "phi", "largest"))])
    return rows


def verdict_rows(data):
    return [[v["preset"], fmt(v["pressure"]), rate_text(v["log_rate"]), estimate_text(v["I"]["mean"], v["I"]["se"]),
             estimate_text(v["diff"]["mu"]["mean"], v["diff"]["mu"]["se"]) + f" (within +-{fmt(v['diff']['mu']['tolerance'], 2)})",
             estimate_text(v["diff"]["phi"]["mean"], v["diff"]["phi"]["se"]) + f" (within +-{fmt(v['diff']['phi']['tolerance'], 2)})",
             v["verdict"]] for v in data["verdicts"]]


def volume_rows(data):
    rows = []
    for c in data["cells"]:
        cv = c.get("constant_volume")
        for strain, r in (cv or {}).get("rows", {}).items():
            rows.append([c["preset"], fmt(c["pressure"]), rate_text(c["log_rate"]), str(len(cv["seeds"])),
                         estimate_text(cv["scene_k"]["mean"], cv["scene_k"]["se"]), strain,
                         *(estimate_text(r[k]["mean"], r[k]["se"]) for k in ("pressure", "volume", "difference"))])
    return rows


def volume_text(crush):
    rows = volume_rows(crush)
    if not rows:
        return []
    return [f"<k>(gamma) at constant pressure against constant volume: each crushable run beside the run of study "
            f"{crush['volume_study']} on the same scene file, model, rate and dt, sheared at constant volume from "
            "the scene as packed (no consolidation); both read over the scene's <k> (the constant-volume run's "
            "first row), since the constant-pressure run's own first row follows its consolidation. Mean +- SE "
            "over the pairs; the difference is paired.", "",
            table(["scene", "P", "gamma_dot*", "pairs", "<k> of the scene", "gamma", "<k>/<k>_scene, constant P",
                   "constant volume", "difference"], rows), ""]


def uncrushable_rows(data):
    rows = []
    for u in data.get("uncrushable", []):
        a = u["against"]
        rows.append([u["preset"], fmt(u["pressure"]), rate_text(u["log_rate"]), estimate_text(u["I"]["mean"], u["I"]["se"]),
                     "-" if u["I_D"] is None else fmt(u["I_D"], 2), estimate_text(u["mu"]["mean"], u["mu"]["se"]),
                     estimate_text(u["phi"]["mean"], u["phi"]["se"]), steady_text(u["steady"]),
                     f"{a['variant']}, {a['preset']}, P {fmt(a['pressure'])}, {rate_text(a['log_rate'])} "
                     f"(I {fmt(a['I']['mean'], 2)})",
                     estimate_text(u["mu_diff"]["mean"], u["mu_diff"]["se"]),
                     estimate_text(u["phi_diff"]["mean"], u["phi_diff"]["se"])])
    return rows


def uncrushable_text(crush):
    if not crush.get("uncrushable"):
        return []
    return ["The uncrushable limit: clusters whose bonds never break (unbreakable_clusters), each cell beside the "
            f"crushable and plain-disk cells at the same I (within {fmt(100 * crush['same_i'], 2)} %). A cluster is a "
            "grain D across (D: the scene's mean cluster diameter, from its cluster sizes and the packing's cluster "
            "fraction phi_c), so at the disks' I its own inertial number is I_D = gamma_dot D sqrt(rho phi_c / P). "
            "Differences: the unbreakable cell minus the other, +- their combined standard error.", "",
            table(["scene", "P", "gamma_dot*", "I", "I_D", "mu", "phi", "steady", "against", "mu - theirs",
                   "phi - theirs"], uncrushable_rows(crush)), ""]


def against_anchor_text(data):
    rows = [[a["preset"], fmt(a["pressure"]), fmt(a["stiffness"], 3), estimate_text(a["I"]["mean"], a["I"]["se"])
             + ("" if a["inside"] else " (beyond the anchor's I)"),
             estimate_text(a["mu"]["mean"], a["mu"]["se"]), estimate_text(a["line"]["mu"]["mean"], a["line"]["mu"]["se"]),
             estimate_text(a["dmu"]["mean"], a["dmu"]["se"]), estimate_text(a["phi"]["mean"], a["phi"]["se"]),
             estimate_text(a["line"]["phi"]["mean"], a["line"]["phi"]["se"]),
             estimate_text(a["dphi"]["mean"], a["dphi"]["se"])] for a in data.get("against_anchor") or []]
    if not rows:
        return []
    anchor = data["cells"][0]["pressure"] if data["cells"] else float("nan")
    return [f"The plain disks on the clusters' scenes against the anchor's lines (all its cells, kn / P = "
            f"{fmt(1.0 / anchor, 4)}) at their own I: what the scene, its consolidation and a softer or stiffer "
            "contact (kn / P) do to the disks alone, the reference every verdict above reads.", "",
            table(["scene", "P", "kn / P", "I", "mu", "anchor's line", "mu - line", "phi", "anchor's line",
                   "phi - line"], rows), ""]


def crushable_text(data, figures, output):
    crush = data.get("crushable")
    if not crush:
        return []
    tol = crush["tolerances"]
    return ["## Crushable clusters at constant pressure", "",
            f"Study {crush['study']}. Per cell (model, P, rate): P d / Fn0 (the strength number) and kn / P, I at the "
            "pressure carried, the bonds the consolidation broke (a fraction of those before it), <k>/<k>(0) at "
            f"gamma {fmt(STRAINS[-1])} (<k>(0): the first row of the shear, after the consolidation), and mu and phi "
            f"over the last {fmt(100 * WINDOW, 2)} % of the strain (steady: as for the anchor); mean +- standard "
            "error over seeds.", "",
            table(["scene", "model", "P", "P d / Fn0", "kn / P", "gamma_dot*", "I", "bonds lost consolidating",
                   f"<k>/<k>(0) at {fmt(STRAINS[-1])}", "mu", "phi", "steady", "runs", "to gamma"], crushable_rows(crush)), "",
            "Along the strain (each run's nearest row):", "",
            table(["scene", "model", "P", "gamma_dot*", "gamma", "<k>/<k>(0)", "mu", "phi", "largest fragment"],
                  along_rows(crush)), "",
            *volume_text(crush),
            f"The paper: \"{crush['quote']}\" Read as: the crushable system's steady mu within "
            f"{fmt(100 * tol['behaves_as_mu'], 2)} % of the plain disks' at the same P and rate, and its phi within "
            f"{fmt(tol['behaves_as_phi'])} (postproc/paper.py), both differences' 95 % intervals inside (agrees), "
            "either wholly outside (disagrees), else inconclusive.", "",
            table(["scene", "P", "gamma_dot*", "I", "mu - plain disks'", "phi - plain disks'", "verdict"], verdict_rows(crush)), "",
            *uncrushable_text(crush), *against_anchor_text(data),
            f"![<k>, mu and phi against the strain]({link(figures / 'pressure_crushable.png', output)})", ""]


def arm_rows(arms):
    rows = []
    for arm in arms["arms"]:
        for r in arm["rows"]:
            c = r["cell"]
            change = [estimate_text(r[k]["mean"], r[k]["se"]) if r[k] else "no anchor cell" for k in ("dmu", "dphi")]
            rows.append([arm["arm"], estimate_text(c["I"]["mean"], c["I"]["se"]), estimate_text(c["mu"]["mean"], c["mu"]["se"]),
                         change[0], estimate_text(c["phi"]["mean"], c["phi"]["se"]), change[1], str(c["runs"])])
    return rows


def arm_verdicts(data):
    """Each arm's two-cell mu_min against the anchor's through the same two I, and what it does to the gap
    between the anchor's mu_min and da Cruz et al.'s."""
    published = data["published"][MU_REFERENCE]["mu_min"]
    lines = []
    for arm in data["arms"]["arms"]:
        if arm["mu_min"] is None:
            lines.append(f"- {arm['arm']}: not both cells, no mu_min.")
            continue
        change = difference(arm["mu_min"], arm["anchor_mu_min"])
        moved = abs(change["mean"]) > SIGNIFICANT * change["se"]
        gap = arm["anchor_mu_min"]["mean"] - published
        # da Cruz et al.'s mu*_min at the arm's own friction: 0.11 without, 0.22 for any other
        own = data["published"][FRICTIONLESS if arm.get("mu_p") == 0 else MU_REFERENCE]["mu_min"]
        lines.append(f"- {arm['arm']}: mu_min {estimate_text(arm['mu_min']['mean'], arm['mu_min']['se'])} against the "
                     f"anchor's {estimate_text(arm['anchor_mu_min']['mean'], arm['anchor_mu_min']['se'])} through the same "
                     f"two I: {'moves it by' if moved else 'no change beyond ' + fmt(SIGNIFICANT) + ' SE:'} "
                     f"{estimate_text(change['mean'], change['se'])}, "
                     f"{fmt(100 * change['mean'] / gap, 2) if gap else '-'} % of the anchor's gap to da Cruz et al.'s "
                     f"{fmt(published)} ({fmt(gap)}); against da Cruz et al.'s {fmt(own)} at its friction "
                     f"{fmt(arm.get('mu_p'))}: {fmt(arm['mu_min']['mean'] - own)} above.")
    return lines


def arms_text(data):
    arms = data.get("arms")
    if not arms:
        return []
    return ["## What sets mu_min: one change at a time", "",
            f"Study {arms['study']}: the anchor's plain disks at two of its cells inside da Cruz et al.'s range, "
            "with one setting changed per arm (a material file, dt, the pressure at the same I, the scene). "
            "Each cell beside the anchor's at the same target I; changes are arm minus anchor, +- their combined "
            "standard error. mu_min: the line through the arm's two cells, beside the anchor's line through "
            "the same two I.", "",
            table(["arm", "I", "mu", "mu - anchor", "phi", "phi - anchor", "runs"], arm_rows(arms)), "",
            *arm_verdicts(data), ""]


def report_text(data, figures, output):
    png = figures / f"{NAME}.png"
    cells = data["cells"]
    pressure = cells[0]["pressure"] if cells else float("nan")
    return "\n".join([
        "# Shear at constant pressure", "",
        "## The anchor: plain disks against a published mu(I)", "",
        f"Plain disks (the scene's disks without bonds: variant {PLAIN}) sheared at constant pressure "
        f"P = {fmt(pressure)} kn (kn / P = {fmt(1.0 / pressure, 4) if cells else '-'}), study {data['study']}. Per run, "
        f"over the last {fmt(100 * data['window'], 2)} % of its strain: mu = -<Pxy> / <Pyy>, phi = <phi>, and "
        "I = gamma_dot d_mean sqrt(rho / <Pyy>) at the pressure the disks carried. Mean +- standard error over "
        f"seeds. <Pyy>/P: how well the servo held P (not held: off by more than {fmt(100 * data['held'], 2)} %). "
        f"Steady: the window's two halves agree in mu and phi (their difference within its "
        f"{fmt(100 * data['steady_level'], 2)} % t interval over seeds, or below {fmt(100 * data['steady_tolerance'], 2)} % "
        "of the value).", "",
        table(["gamma_dot*", "I", "mu", "phi", "<Pyy>/P", "steady", "runs", "to gamma"], [cell_row(c) for c in cells]),
        "", "The published linear laws beside ours (mu = mu_min + b I, phi = phi_max - a I), fitted to the cells' "
        "means weighted by their standard errors (errors scaled by the fit's reduced chi^2 where it exceeds 1): "
        f"{data['sources'][DA_CRUZ]}; {data['sources'][GDR_MIDI]} (phi only: it gives no number for mu). The "
        "published values are quoted with their places in postproc/published_rheology.py.", "",
        table(["law", "set", "mu_min or phi_max", "b or a", "published I range"], fit_rows(data)), "",
        direction_text(data), "",
        f"![mu(I) and phi(I)]({link(png, output)})", "", *arms_text(data), *crushable_text(data, figures, output)])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("folders", nargs="*", type=Path,
                   help=f"the study folders (default: runs/{ANCHOR}); the anchor is the one named {ANCHOR}, "
                        f"its arms (optional) {ARMS}, the clusters' cells {CRUSHABLE_STUDY} and the "
                        f"constant-volume runs {VOLUME_STUDY}")
    p.add_argument("--figures", default=None, help=f"where the json goes (default figures/{NAME})")
    p.add_argument("--output", default=None, help=f"the report (default reports/{NAME}.md)")
    args = p.parse_args(argv)
    folders = args.folders or [paths.RUNS / ANCHOR]
    anchor = next((f for f in folders if f.name == ANCHOR), None)
    if anchor is None or not anchor.is_dir():
        raise SystemExit(f"{NAME}: no {ANCHOR} folder among {', '.join(map(str, folders))} (make study-pressure)")
    arms = next((f for f in folders if f.name == ARMS and f.is_dir()), None)
    crushable = next((f for f in folders if f.name == CRUSHABLE_STUDY and f.is_dir()), None)
    volume = next((f for f in folders if f.name == VOLUME_STUDY and f.is_dir()), None)
    cli.write_result_and_report(NAME, measure(anchor, arms, crushable, volume), args.figures, args.output,
                                report_text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
