"""Text of figures and reports: numbers, rates, run lists, captions and Markdown tables.

No measurement here: only how measured things are written, so that a figure
caption and every report spell a rate, an interval or a run list alike.
"""
import os

import numpy as np


def fmt(x, digits=3):
    """A number for a report ('n/a' for nan)."""
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def fmt_interval(interval, digits=3):
    """'[0.5, 0.7]'; an interval open on one side as '[0.5, inf)' or '(-inf, 0.7]'; 'n/a' with a nan end."""
    low, high = interval
    if np.isnan(low) or np.isnan(high):
        return "n/a"
    left = "(-inf" if np.isinf(low) else f"[{fmt(low, digits)}"
    right = "inf)" if np.isinf(high) else f"{fmt(high, digits)}]"
    return f"{left}, {right}"


def fmt_range(allowed, digits=3):
    a, b = allowed
    if not np.isfinite(b):
        return f"> {fmt(a, digits)}"
    if not np.isfinite(a):
        return f"< {fmt(b, digits)}"
    return f"[{fmt(a, digits)}, {fmt(b, digits)}]"


def fmt_estimate(entry, digits=2):
    """A [value, stderr, n] entry of a study's json as 'value +- stderr' ('-' with no run)."""
    value, stderr, n = entry
    return "-" if n == 0 else f"{fmt(value)} +- {fmt(stderr, digits)}"


def table(header, rows):
    """A Markdown table ('|' inside a cell escaped); a row of another width than the header is a
    bug of its caller (Markdown would shift its cells under the wrong columns): ValueError."""
    rows = [list(row) for row in rows]
    for row in rows:
        if len(row) != len(header):
            raise ValueError(f"table row of {len(row)} cells under {len(header)} columns: {row}")
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def link(path, output):
    """path relative to the folder of the Markdown file output (how a report embeds a figure)."""
    return os.path.relpath(path, os.path.dirname(os.path.abspath(output)))


def rate_exponent_text(log_rate):
    """-2.5 -> '-2.5', -3.0 -> '-3'."""
    return f"{log_rate:g}"


def rate_label(log_rate):
    r"""'$\dot\gamma^* = 10^{-2.5}$'."""
    return rf"$\dot\gamma^* = 10^{{{rate_exponent_text(log_rate)}}}$"


def rate_text(log_rate):
    """Plain text for tables: '10^-2.5'."""
    return f"10^{rate_exponent_text(log_rate)}"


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


def n_runs(n):
    """'1 run', '5 runs'."""
    return f"{n} run" + ("" if n == 1 else "s")


def runs_text(runs):
    """'10^-3: seeds 0, 1 (2 runs, 1 partial)'."""
    by_rate = {}
    for r in runs:
        by_rate.setdefault(r.log_rate, []).append(r)
    parts = []
    for log_rate, rs in sorted(by_rate.items()):
        partial = sum(r.partial for r in rs)
        parts.append(f"{rate_text(log_rate)}: seeds {seeds_text(r.seed for r in rs)} "
                     f"({n_runs(len(rs))}" + (f", {partial} partial" if partial else "") + ")")
    return "; ".join(parts)


def scene_text(runs):
    """'scene demo (4 clusters, 1500 disks)', from the runs' scene files and cluster ids."""
    parts = []
    for preset in sorted({r.preset for r in runs}):
        of_preset = [r for r in runs if r.preset == preset]
        sizes = sorted({(r.n_clusters, r.n_disks) for r in of_preset if r.n_disks is not None})
        detail = ", ".join(f"{c} clusters, {n} disks" for c, n in sizes)
        parts.append(f"scene {preset}" + (f" ({detail})" if detail else ""))
    return "; ".join(parts) if parts else "scene unknown"


def runs_per_rate_text(by_rate):
    """'runs per rate: 10^-3.5: 2 (1 partial), 10^-3: 2'; where the rates come from different scenes,
    each names its scene, dt and strain reached: '10^-4.5: 3 (lite, dt 0.1, to gamma 1)'."""
    every = [r for runs in by_rate.values() for r in runs]
    mixed = len({r.preset for r in every}) > 1
    items = []
    for log_rate, runs in by_rate.items():
        partial = sum(r.partial for r in runs)
        notes = [f"{partial} partial"] if partial else []
        if mixed:
            dts = ", ".join(fmt(dt) for dt in sorted({float(r.config["dt"]) for r in runs}))
            notes = [f"{'/'.join(sorted({r.preset for r in runs}))}, dt {dts}, to gamma "
                     f"{fmt(min(r.gamma_reached for r in runs), 2)}"] + notes
        items.append(f"{rate_text(log_rate)}: {len(runs)}" + (f" ({'; '.join(notes)})" if notes else ""))
    return "runs per rate: " + ", ".join(items)


def caption(study, strain_text, by_rate=None, extra=None):
    """A figure caption: study, scene, runs per rate, strain, and any note."""
    by_rate = study.by_rate if by_rate is None else by_rate
    runs = [r for rs in by_rate.values() for r in rs]
    text = f"study {study.name}: {scene_text(runs)}; {runs_per_rate_text(by_rate)}; {strain_text}"
    return text + (f". {extra}" if extra else "")
