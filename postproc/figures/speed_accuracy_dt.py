"""Time step against accuracy: python3 -m postproc.figures.speed_accuracy_dt runs/accuracy_dt [--default-dt DT]

Draws the numbers of postproc/studies/accuracy_dt.py (figures/<study>/
speed_accuracy_dt.json, written first by python3 -m postproc.studies.accuracy_dt):
per observable, each dt's error against the smallest dt over its wall time per
unit strain, with the adequacy bound dotted. --default-dt marks the runs'
default time step with a star (the value of materials/run_defaults.toml,
passed in by the Makefile: postproc does not read materials/).
Writes figures/<study>/speed_accuracy_dt.png|pdf.
"""
from postproc import plotting, text
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM
from postproc.figures import common
from postproc.studies import accuracy_dt
from postproc.studies.accuracy_dt import STEM, result_file

LABELS = {"ln_k": r"$\ln\langle k\rangle$", "shear_stress": r"$-P^*_{xy}$", "alpha": r"$\alpha$ of $P(k)$",
          "bond_onset": r"bond onset $\gamma$", "k_onset": r"$\langle k\rangle$ below 90 %",
          "k_half": r"$\langle k\rangle$ halved"}


def add_arguments(p):
    p.add_argument("--default-dt", type=float, default=None, help="the runs' default dt, starred (default: none)")


def read_result(study, figures):
    """The study's json, keyed by log rate."""
    source = result_file(common.figures_dir(study.path, figures))
    data = common.read_result(source, "postproc.studies.accuracy_dt", study.path)
    return data


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0], add_arguments)
    result = read_result(study, args.figures)
    fig, axes = plotting.plt.subplots(1, len(LABELS), figsize=(4 * len(LABELS), 4))
    for ax, key in zip(axes, LABELS):
        for cell, comparison in result.items():
            rows = [r for r in comparison["rows"] if r["dt"] != comparison["reference_dt"] or "variant" in r]
            wall = [r["wall_s_per_strain"] for r in rows]
            line, = ax.plot(wall, [r[key]["error"] for r in rows], "o-", label=accuracy_dt.cell_text(cell, comparison))
            ax.plot(wall, [ADEQUATE_SIGMAS * r[key]["uncertainty"] for r in rows], ":", color=line.get_color())
            for r in rows:
                ax.annotate(f"dt={r['dt']:g}" + (f" {r['variant']}" if "variant" in r else ""),
                            (r["wall_s_per_strain"], r[key]["error"]), fontsize=7)
                if r["dt"] == args.default_dt:  # the runs' default time step
                    ax.plot(r["wall_s_per_strain"], r[key]["error"], "*", ms=14, color=line.get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time per unit strain / s (one core)")
        ax.set_ylabel(f"|error| of {LABELS[key]} vs smallest dt")
        ax.legend(fontsize=7)
    common.add_caption(fig, text.caption(study, f"transient gamma >= {GAMMA_FROM}", study.by_rate,
                                         extra=f"dotted: {ADEQUATE_SIGMAS:g} x the combined seed-to-seed "
                                               "uncertainty; largest adequate dt per rate: " +
                                               ", ".join(f"{accuracy_dt.cell_text(k, v)}: {v['largest_adequate_dt']:g}"
                                                         for k, v in result.items())))
    written = common.save(fig, args.study, STEM, args.figures)
    for path in written:
        print(f"wrote {path}")
    return written


if __name__ == "__main__":
    main()
