"""Shear at constant pressure, the anchor: python3 -m postproc.figures.pressure

Draws figures/pressure/pressure.json (python3 -m postproc.studies.pressure writes it): mu(I) and
phi(I) of the plain disks, mean +- standard error over seeds per rate (open: a cell whose window is
not steady), with the crushable study's cells (crushable, plain disks and unbreakable clusters on the
clusters' scenes), beside the published linear laws drawn from their constants
(postproc/published_rheology.py): solid over the I range they are stated for, dotted beyond it.
Writes figures/pressure/pressure.png|pdf; with the crushable cells, pressure_crushable.png|pdf
(<k>/<k>(0), mu and phi against the strain).
"""
import numpy as np

from postproc import plotting
from postproc.figures import common
from postproc.published_rheology import PUBLISHED, mu_linear, phi_linear
from postproc.studies.pressure import (CRUSHABLE, CURVE_BLOCK, MU_REFERENCE, NAME, PHI_REFERENCES, PLAIN,
                                       UNCRUSHABLE, result_file)

LINE_STYLES = dict(zip(PHI_REFERENCES, ("tab:red", "tab:purple")))
# the crushable study's cells on the mu(I) and phi(I) axes, and their curves against the strain
CELL_STYLES = {CRUSHABLE: ("^", "tab:orange", "-"), PLAIN: ("s", "tab:green", ":"),
               UNCRUSHABLE: ("D", "tab:brown", "--")}


def published_line(ax, name, draw, colour):
    consts = PUBLISHED[name]
    low, high = consts["I_range"]["value"]
    inside = np.linspace(max(low, 1e-4), high, 50)
    ax.plot(inside, draw(inside, consts), color=colour, lw=1.2, label=name.replace("_", " "))
    beyond = np.logspace(-3.2, np.log10(max(low, 1e-4)), 30)
    ax.plot(beyond, draw(beyond, consts), color=colour, lw=0.8, ls=":")


def draw(data, figures):
    fig, axes = plotting.plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, label in ((axes[0], "mu", "mu = -Pxy / Pyy"), (axes[1], "phi", "phi (disk area fraction)")):
        for c in data["cells"]:
            face = "tab:blue" if c["steady"] is not False else "none"
            ax.errorbar(c["I"]["mean"], c[key]["mean"], xerr=c["I"]["se"], yerr=c[key]["se"], color="tab:blue",
                        marker="o", mfc=face, ls="none", capsize=2)
        ax.plot([], [], color="tab:blue", marker="o", ls="none", label=f"plain disks, mu_p = {data['mu_p']}")
        for variant, (marker, colour, _) in CELL_STYLES.items():
            found = [c for c in (data.get("crushable") or {}).get("cells", []) if c["variant"] == variant]
            for c in found:
                ax.errorbar(c["I"]["mean"], c[key]["mean"], xerr=c["I"]["se"], yerr=c[key]["se"], color=colour,
                            marker=marker, mfc=colour if c["steady"] is not False else "none", ls="none", capsize=2)
            if found:
                ax.plot([], [], color=colour, marker=marker, ls="none", label=f"{variant} (the clusters' scenes)")
        ax.set_xscale("log")
        ax.set_xlabel("inertial number I")
        ax.set_ylabel(label)
    published_line(axes[0], MU_REFERENCE, mu_linear, "tab:red")
    for name in PHI_REFERENCES:
        published_line(axes[1], name, phi_linear, LINE_STYLES[name])
    for ax in axes:
        ax.legend(fontsize=7)
    common.add_caption(fig, "Plain disks at constant pressure: mu(I) and phi(I) over the last half of each run, "
                            "mean +- SE over seeds (open: not steady), with the crushable study's cells where it "
                            "ran; published linear laws solid over their stated I range, dotted beyond")
    return plotting.save(fig, figures / NAME)


def draw_crushable(data, figures):
    """<k>/<k>(0), mu and phi against the strain per crushable-study cell (pressure_crushable)."""
    cells = data["crushable"]["cells"]
    fig, axes = plotting.plt.subplots(1, 3, figsize=(14, 4.2))
    for c in cells:
        label = f"{c['preset']} {c['variant']}, P d/Fn0 {c['strength']:.2g}, I {c['I']['mean']:.2g}"
        style = CELL_STYLES.get(c["variant"], (None, None, "-"))[2]
        for ax, key in zip(axes, ("k_ratio", "mu", "phi")):
            ax.plot(c["curves"]["gamma"], c["curves"][key], ls=style, lw=1.2, label=label)
    for ax, label in zip(axes, ("<k> / <k>(0)", "mu = -Pxy / Pyy", "phi")):
        ax.set_xlabel("gamma")
        ax.set_ylabel(label)
    axes[0].set_yscale("log")
    axes[0].legend(fontsize=6)
    common.add_caption(fig, "Crushable clusters at constant pressure (solid), plain disks on the same cells "
                            "(dotted), unbreakable clusters (dashed): means over seeds in blocks of "
                            f"{CURVE_BLOCK:g} in gamma")
    return plotting.save(fig, figures / "pressure_crushable")


def draw_all(data, figures):
    paths = draw(data, figures)
    if data.get("crushable"):
        draw_crushable(data, figures)
    return paths


def main(argv=None):
    return common.json_figure_main(argv, __doc__.splitlines()[0], NAME, result_file, "postproc.studies.pressure",
                                   draw_all)


if __name__ == "__main__":
    main()
