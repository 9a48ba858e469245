"""The impact study's report: what one collision of two clusters breaks against its speed, the
speed below which it breaks nothing, and the rate at which the sheared scenes' first contacts cross it.

    python3 -m postproc.studies.impact [ARCHIVE]     (make study-impact, make redraw STUDY=impact)

reads ARCHIVE/impact.json (yade_scripts/lib/cli/impact.py) and ARCHIVE/approach.json
(yade_scripts/lib/cli/approach.py), default results/impact/, and writes reports/impact.md and
figures/impact/bonds_against_speed.png. YADE-free.
"""
import json
import math
import sys
from pathlib import Path

import numpy as np

from postproc.base import paths
from postproc.base.collisions import threshold

ARCHIVE = paths.RESULTS / "impact"
REPORT = paths.report_file("impact")
FIGURES = paths.FIGURES / "impact"
# The scaling estimate the study tests (issue text): the speed that breaks one bond is of order
# Fn0 / sqrt(m kn); its constants are the material's.
ESTIMATE = "Fn0 / sqrt(m kn)"


def crossover_speed(below, breaking):
    """The threshold speed, as the geometric mean of the bracket; None if either side is missing."""
    if below is None or breaking is None:
        return None
    return math.sqrt(below * breaking)


def table_rows(rows, model, impact_parameter):
    """Per speed: bonds broken above the floor and fragments made (mean, min, max over seeds)."""
    mine = [r for r in rows if r["model"] == model and r["impact_parameter"] == impact_parameter]
    out = []
    for speed in sorted({r["speed"] for r in mine}):
        these = [r for r in mine if r["speed"] == speed]
        broken = np.array([r["bonds_broken"] - (r["floor"] if speed > 0 else 0) for r in these], dtype=float)
        share = np.array([r["bonds_broken"] / r["bonds"] for r in these])
        made = np.array([r["fragments_made"] for r in these], dtype=float)
        largest = np.array([r["largest_fragment"] / r["disks"] for r in these])
        out.append((speed, broken, share, made, largest, len(these)))
    return out


def approach_summary(approach):
    """Per rate: first contacts, the share of them closing (positive normal approach speed), and the
    median and quartiles of the closing ones' speed in d gamma_dot (a contact made while the two
    clusters slide past or part is no impact)."""
    out = {}
    for log_rate in sorted({r["log_rate"] for r in approach["rows"]}):
        units = np.array([r["speed_over_d_rate"] for r in approach["rows"] if r["log_rate"] == log_rate])
        closing = units[units > 0]
        strains = [r["gamma"] for r in approach["rows"] if r["log_rate"] == log_rate]
        out[log_rate] = {"contacts": len(units), "closing": float(np.mean(units > 0)),
                         "median_strain": float(np.median(strains)),
                         "median": float(np.median(closing)),
                         "quartiles": [float(np.percentile(closing, 25)), float(np.percentile(closing, 75))]}
    return out


def closing_median(approach):
    """The median approach speed of the closing first contacts over every rate, in d gamma_dot."""
    units = np.array([r["speed_over_d_rate"] for r in approach["rows"]])
    return float(np.median(units[units > 0]))


def predicted_crossovers(archive=ARCHIVE):
    """{variant: log10 of the rate below which first contacts stop breaking bonds}: each model's impact
    threshold over the closing first contacts' median approach speed (d gamma_dot); {} without the
    archive's two files, None for a model whose speeds do not bracket its threshold."""
    if not (archive / "impact.json").exists() or not (archive / "approach.json").exists():
        return {}
    data = json.loads((archive / "impact.json").read_text())
    median = closing_median(json.loads((archive / "approach.json").read_text()))
    out = {}
    for model, spec in data["spec"]["models"].items():
        v = crossover_speed(*threshold([r for r in data["rows"] if r["model"] == model]))
        out[spec["variant"]] = None if v is None else math.log10(v / median)
    return out


def figure(rows, models, target):
    from postproc.plotting import plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for model in models:
        for b in sorted({r["impact_parameter"] for r in rows if r["model"] == model}):
            data = [(s, share.mean()) for s, _, share, _, _, _ in table_rows(rows, model, b) if s > 0]
            if data:
                x, y = zip(*data)
                ax.plot(x, np.maximum(y, 1e-5), marker="o", label=f"{model}, impact parameter {b:g} R")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("relative impact speed V (d / t0)")
    ax.set_ylabel("share of the bonds broken (floor 1e-5 = none)")
    ax.legend(fontsize=7)
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target)
    plt.close(fig)


def time_step_lines(archive, spec, rows):
    """The collisions around the threshold again at a smaller dt (ARCHIVE/impact_dt.json, from
    materials/impact_dt.toml), beside the same cases of the study: is its dt adequate for them?"""
    path = archive / "impact_dt.json"
    if not path.exists():
        return []
    check = json.loads(path.read_text())
    lines = [f"## The time step ({paths.display(path)})", "",
             f"The same collisions at dt {check['spec']['dt']:g} against the study's {spec['dt']:g}: bonds broken "
             "above the floor (fragments made).", "",
             f"| model | cluster seed | impact parameter | V (d/t0) | dt {check['spec']['dt']:g} | dt {spec['dt']:g} |",
             "|---|---|---|---|---|---|"]
    for r in (r for r in check["rows"] if r["speed"] > 0):
        same = [q for q in rows if (q["model"], q["seed"], q["impact_parameter"], q["speed"]) ==
                (r["model"], r["seed"], r["impact_parameter"], r["speed"])]
        study = (f"{same[0]['bonds_broken'] - same[0]['floor']} ({same[0]['fragments_made']})" if same else "not run")
        lines.append(f"| {r['model']} | {r['seed']} | {r['impact_parameter']:g} | {r['speed']:.3g} | "
                     f"{r['bonds_broken'] - r['floor']} ({r['fragments_made']}) | {study} |")
    below, breaking = threshold(check["rows"])
    models = {r["model"] for r in check["rows"]}
    same = all(threshold([q for q in rows if q["model"] == m]) == (below, breaking) for m in models)
    lines += ["", f"At dt {check['spec']['dt']:g} no bond breaks below {fmt(below)} d/t0 and bonds break from "
              f"{fmt(breaking)}: {'the same bracket as' if same else 'another bracket than'} at the study's dt.", ""]
    return lines


def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}g}"


def build(archive=ARCHIVE):
    data = json.loads((archive / "impact.json").read_text())
    approach_path = archive / "approach.json"
    approach = json.loads(approach_path.read_text()) if approach_path.exists() else None
    spec, rows = data["spec"], data["rows"]
    models = list(spec["models"])
    lines = ["# Impact study: what one collision of two clusters breaks", "",
             "`make study-impact` (yade_scripts/lib/cli/impact.py, yade_scripts/lib/cli/approach.py; parameters in "
             "materials/impact.toml); this report: `python3 -m postproc.studies.impact` from results/impact/. "
             f"Two library clusters of {spec['cluster_disks']} disks, a closest gap of {spec['gap']:g} d, at rest "
             f"{spec['settle_time']:g} t0, then thrown at each other at relative speed V and followed for "
             f"gap / V + {spec['contact_time']:g} t0, dt {spec['dt']:g}; bonds broken and fragments made are "
             "counted from the end of the rest, and the bonds broken at V = 0 over the longest window (the floor: "
             "bonds that break without an impact) are taken off. Impact parameter 0 is head-on, 1 is half the sum "
             "of the clusters' radii. Measured " + data.get("measured", "?") + ", commit "
             + str(data.get("project_commit")) + ".", ""]
    crossings = {}
    for model in models:
        variant = spec["models"][model]["variant"]
        mine = [r for r in rows if r["model"] == model]
        below, breaking = threshold(mine)
        crossings[model] = crossover_speed(below, breaking)
        seeds = sorted({r["seed"] for r in mine})
        lines += [f"## {model} (variant {variant}; cluster seeds {', '.join(map(str, seeds))})", "",
                  f"No impact breaks a bond below V = {fmt(below)} d/t0 (the largest measured speed up to which "
                  f"none does); every impact breaks bonds from V = {fmt(breaking)}; threshold (geometric mean of "
                  f"the two) {fmt(crossings[model])} d/t0.", ""]
        for b in sorted({r["impact_parameter"] for r in mine}):
            lines += [f"Impact parameter {b:g}:", "",
                      "| V (d/t0) | runs | bonds broken above the floor: mean (min-max) | share of the bonds | "
                      "fragments made: mean | largest fragment / disks (0.5: a whole cluster) |", "|---|---|---|---|---|---|"]
            for speed, broken, share, made, largest, n in table_rows(rows, model, b):
                label = "0 (floor)" if speed == 0 else f"{speed:.3g}"
                lines.append(f"| {label} | {n} | {broken.mean():.1f} ({broken.min():.0f}-{broken.max():.0f}) | "
                             f"{share.mean():.2%} | {made.mean():.1f} | {largest.mean():.2f} |")
            lines.append("")
    lines += ["![bonds against speed](../figures/impact/bonds_against_speed.png)", ""]
    lines += time_step_lines(archive, spec, rows)
    if approach:
        summary = approach_summary(approach)
        aspec = approach["spec"]
        lines += ["## The first cluster contacts of the sheared scenes", "",
                  f"{aspec['preset']} scene, seeds {', '.join(map(str, aspec['seeds']))}, default run to gamma "
                  f"{aspec['gamma_max']:g}, scanned every {aspec['check_steps']} steps; the normal approach speed "
                  "of the two clusters' centres at each pair's first contact, in units of d gamma_dot, over the "
                  "contacts that close (the others are made while the clusters slide past or part):", "",
                  "| gamma_dot* | first contacts | their median strain | share closing | median of the closing | "
                  "their quartiles |", "|---|---|---|---|---|---|"]
        for log_rate, s in summary.items():
            lines.append(f"| 10^{log_rate:g} | {s['contacts']} | {s['median_strain']:.2g} | {s['closing']:.0%} | "
                         f"{s['median']:.3g} | "
                         f"[{s['quartiles'][0]:.3g}, {s['quartiles'][1]:.3g}] |")
        median = closing_median(approach)
        lines += ["", f"Over both rates the closing contacts' median is {median:.3g} d gamma_dot (the speeds scale "
                  "with the rate, as the flow's do). A first contact at that speed crosses an impact's threshold "
                  "V* at gamma_dot* = V* / (median x d):", ""]
        for model in models:
            v = crossings[model]
            if v is None:
                lines.append(f"- {model}: the measured speeds do not bracket the threshold.")
                continue
            rate = v / median
            lines.append(f"- {model}: V* = {v:.3g} d/t0, so first contacts break bonds at rates above "
                         f"gamma_dot* = {rate:.2g} (10^{math.log10(rate):.2f}) and mostly not below it.")
        known = [math.log10(v / median) for v in crossings.values() if v is not None]
        if known:
            low, high = min(known), max(known)
            where = f"10^{low:.1f}" if abs(high - low) < 0.05 else f"10^{low:.1f} to 10^{high:.1f}"
            lines += ["", f"So the crossover lies at {where}, inside the paper's range of rates (10^-5 to 10^-2.5): "
                      "faster, most first contacts are impacts that chip their clusters; slower, most are not. That "
                      "is where the onset of the sheared scenes moves from the first records towards gamma ~0.5 "
                      "(docs/findings.md, \"Fragmentation starts early\"); the slow-rate runs at scale are to check "
                      "it there."]
    figure(rows, models, FIGURES / "bonds_against_speed.png")
    return "\n".join(lines) + "\n"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    archive = Path(argv[0]) if argv else ARCHIVE
    if not (archive / "impact.json").exists():
        print(f"impact: {archive}/impact.json is missing (make study-impact writes it)", file=sys.stderr)
        return 2
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text(build(archive))
    print(f"wrote {REPORT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
