"""Fig. 5: the local shear stress field -P*xy at gamma = 1 (one run, the rate closest to 10^-3).

Each disk's share of the Eq. 4 virial (snapshot array disk_stress) goes to
the square grid cell holding its centre, divided by the cell area, then a
periodic Gaussian of --sigma cells smooths it (stress_field.py); both steps
keep the field's mean equal to the cell's global tensor sum(disk_stress)/L^2,
which the script prints next to the field mean and the time-series row. The
grid has about --cell-size d per cell. Sign: -Pxy, positive for our shear.
Run: python3 -m postproc.figures.fig5_stress_field runs/demo
"""
import matplotlib.pyplot as plt
import numpy as np

from postproc import estimates, text
from postproc.figures import common
from postproc.stress_field import global_stress, smoothed_field

STEM = "fig5_stress_field"
MISMATCH_TOLERANCE = 0.01


def add_arguments(p):
    p.add_argument("--strain", type=float, default=estimates.FIELD_STRAIN)
    p.add_argument("--rate", type=float, default=estimates.FIELD_RATE,
                   help="log10 of the wanted rate; the closest one is used (default %(default)s)")
    p.add_argument("--cell-size", type=float, default=3.0,
                   help="grid cell side in d, rounded to divide L (default %(default)s)")
    p.add_argument("--sigma", type=float, default=1.0,
                   help="Gaussian smoothing width in cells; 0 for none (default %(default)s)")


def shear_field(snap, cell_size, sigma):
    """(-Pxy field indexed [ix, iy], n_cells, -Pxy global) of one snapshot."""
    L = snap["L"]
    n_cells = max(1, int(round(L / cell_size)))
    field, _ = smoothed_field(snap["positions"], snap["disk_stress"], L, n_cells, sigma)
    return -field[:, :, 2], n_cells, -global_stress(snap["disk_stress"], L)[2]


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0], add_arguments, scene_by_scene=True)
    log_rate = estimates.field_rate(study.by_rate, args.rate)
    runs = study.by_rate[log_rate]
    # the lowest seed whose snapshot holds the fields (an archive keeps them for the lowest seed)
    run = next((r for r in runs if r.has_fields(args.strain)), None)
    if run is None:
        raise SystemExit(f"{STEM}: no run of rate {text.rate_text(log_rate)} has a snapshot with "
                         f"positions and disk_stress at gamma = {args.strain:g}")
    snap = run.snapshot(args.strain, keys=("positions", "disk_stress", "L", "gamma"))
    field, n_cells, global_value = shear_field(snap, args.cell_size, args.sigma)
    row = int(np.argmin(np.abs(run.column("gamma") - snap["gamma"])))
    row_value = estimates.shear_stress(run)[row]
    print(f"{STEM}: {run.name} gamma {snap['gamma']:.4g}: -Pxy field mean {field.mean():.6g}, "
          f"global sum(disk_stress)/L^2 {global_value:.6g}, time series row "
          f"{row_value:.6g} (kn)")
    # the snapshot's per-disk shares and the time series should give one tensor
    mismatch = (None if abs(row_value - global_value) <= MISMATCH_TOLERANCE * abs(row_value) else
                f"the time series row at this strain gives {row_value:.3g} kn")
    if run.disk_stress_without_dashpots:
        without = "the per-disk shares leave out the dashpots' (the compiled laws keep no per-pair forces)"
        mismatch = without if mismatch is None else f"{mismatch}, with them: {without}"
    fig, ax = plt.subplots(figsize=(5.0, 4.6))
    limit = float(np.max(np.abs(field))) or 1.0
    L = snap["L"]
    image = ax.imshow(field.T, origin="lower", extent=(0, L, 0, L), cmap="RdBu_r",
                      vmin=-limit, vmax=limit, interpolation="nearest")
    fig.colorbar(image, ax=ax, label=r"$-P^*_{xy} = -P_{xy}/k_n$")
    ax.set_xlabel(r"$x / d$")
    ax.set_ylabel(r"$y / d$")
    ax.set_title(f"{text.rate_label(log_rate)}, $\\gamma = {snap['gamma']:.2f}$", fontsize=8)
    sigma_text = f", Gaussian smoothing {args.sigma:g} cells" if args.sigma > 0 else ""
    common.add_caption(fig, text.caption(
        study, f"gamma = {snap['gamma']:.3g}; one run ({run.name}); {n_cells} x {n_cells} cells of "
               f"{L / n_cells:.3g} d{sigma_text}; field mean {field.mean():.3g} = global "
               f"{global_value:.3g} kn", by_rate={log_rate: runs}, extra=mismatch))
    fig.tight_layout()
    return common.save(fig, study.path, STEM, args.figures)


if __name__ == "__main__":
    main()
