"""Fig. 2: snapshots coloured by initial cluster (the paper's panels a-d).

(a) gamma = 0 and (b) gamma = 1 at the slowest rate; (c) gamma = 1 and (d) the
largest snapshot strain (10 in the paper, else the run's last snapshot) at
the fastest rate. Each panel is one run: the lowest seed having that
snapshot with its positions (an archived study keeps them only for the lowest
seed of each rate and variant: postproc/archive.py). Disks are drawn in the
Lees-Edwards square [0, L)^2.
Run: python3 -m postproc.figures.fig2_snapshots runs/demo
"""
import math

import matplotlib.pyplot as plt

from postproc import text
from postproc.estimates import PANEL_STRAINS
from postproc.figures import common
from postproc.plotting import cluster_colours, draw_disks

STEM = "fig2_snapshots"
PAPER_LAST_STRAIN = 10.0


FIELDS = ("positions",)


def first_with_snapshot(runs, gamma):
    """The first run (lowest seed) with a snapshot near gamma that holds the positions, or None."""
    return next((r for r in runs if r.has_fields(gamma, FIELDS)), None)


def panels(by_rate):
    """[(letter, log_rate, run or None, target strain)] for the four panels."""
    slow, fast = min(by_rate), max(by_rate)
    first, later = PANEL_STRAINS
    chosen = [("a", slow, first), ("b", slow, later), ("c", fast, later)]
    out = [(letter, lr, first_with_snapshot(by_rate[lr], g), g) for letter, lr, g in chosen]
    # panel d: the paper's gamma = 10 if present, else the largest snapshot of a fast run
    run = first_with_snapshot(by_rate[fast], PAPER_LAST_STRAIN)
    if run is None:
        candidates = [r for r in by_rate[fast]
                      if r.snapshot_strains() and r.has_fields(r.snapshot_strains()[-1], FIELDS)]
        run = max(candidates, key=lambda r: r.snapshot_strains()[-1], default=None)
    last = run.snapshot_strains()[-1] if run is not None else PAPER_LAST_STRAIN
    out.append(("d", fast, run, last))
    return out


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0], scene_by_scene=True)
    fig, axes = plt.subplots(2, 2, figsize=(7.0, 7.6))
    shown = []
    panels_list = panels(study.by_rate)
    for ax, (letter, log_rate, run, target) in zip(axes.ravel(), panels_list):
        snap = None if run is None else run.snapshot(
            target, keys=("positions", "radii", "cluster_id", "L", "gamma"), tolerance=math.inf)
        if snap is None:
            ax.set_axis_off()
            ax.set_title(f"({letter}) {text.rate_label(log_rate)}: no snapshot at $\\gamma = {target:g}$",
                         fontsize=8)
            continue
        draw_disks(ax, snap["positions"], snap["radii"], cluster_colours(snap["cluster_id"]), snap["L"],
                   title=f"({letter}) {text.rate_label(log_rate)}, $\\gamma = {snap['gamma']:.2f}$")
        ax.collections[-1].set_rasterized(True)  # tens of thousands of disks: keep the PDF small
        ax.title.set_fontsize(8)
        ax.set_xlabel(r"$x / d$")
        ax.set_ylabel(r"$y / d$")
        shown.append(f"({letter}) {run.name}")
    last = panels_list[-1]
    note = (None if last[2] is None or last[3] == PAPER_LAST_STRAIN else
            f"(d) is the last snapshot: no run of the fastest rate has one at gamma = {PAPER_LAST_STRAIN:g}")
    common.add_caption(fig, text.caption(
        study, "panels: " + ", ".join(shown) + "; colour = initial cluster", extra=note))
    fig.tight_layout()
    return common.save(fig, study.path, STEM, args.figures)


if __name__ == "__main__":
    main()
