"""Coarse-grained stress field of a square periodic cell from per-disk contributions.

disk_stress[i] = (xx, yy, xy) is disk i's share of the virial
m v v + 1/2 sum_j r_ij F_ij (force * length), so the cell's stress tensor is
sum(disk_stress) / L^2. Each disk's whole share goes to the grid cell holding
its centre; dividing by the cell area makes the field's cell average equal
that global tensor exactly. Signs follow whatever convention disk_stress uses.

Field layout: field[ix, iy, c], ix along x, iy along y, c in (xx, yy, xy);
transpose the first two axes for imshow(origin="lower").
"""
import numpy as np
from scipy.ndimage import gaussian_filter

COMPONENTS = ("xx", "yy", "xy")


def global_stress(disk_stress, L):
    """The cell's stress tensor (xx, yy, xy): sum of the disk contributions / L^2."""
    return np.asarray(disk_stress, dtype=float).sum(axis=0) / L**2


def wrap_positions(positions, L):
    """Positions folded into [0, L) (disks may have crossed the periodic boundary)."""
    wrapped = np.mod(np.asarray(positions, dtype=float), L)
    # mod of a tiny negative number rounds to exactly L, outside [0, L)
    wrapped[wrapped >= L] = 0.0
    return wrapped


def cell_indices(positions, L, n_cells):
    """(ix, iy) grid cell of each disk centre after wrapping."""
    wrapped = wrap_positions(positions, L)
    index = np.floor(wrapped * (n_cells / L)).astype(np.int64)
    # a centre a rounding error below L can land on n_cells; it belongs to the last cell
    np.clip(index, 0, n_cells - 1, out=index)
    return index[:, 0], index[:, 1]


def coarse_grained_field(positions, disk_stress, L, n_cells):
    """Stress per cell: sum of the contributions of the disks centred in it / cell area.

    Returns (field of shape (n_cells, n_cells, 3), edges of length n_cells + 1),
    the same edges serving x and y.
    """
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    disk_stress = np.asarray(disk_stress, dtype=float).reshape(-1, 3)
    if len(positions) != len(disk_stress):
        raise ValueError(f"{len(positions)} positions for {len(disk_stress)} stress rows")
    ix, iy = cell_indices(positions, L, n_cells)
    flat = ix * n_cells + iy
    cell_area = (L / n_cells) ** 2
    field = np.stack([np.bincount(flat, weights=disk_stress[:, c], minlength=n_cells**2)
                      for c in range(3)], axis=1)
    return field.reshape(n_cells, n_cells, 3) / cell_area, np.linspace(0.0, L, n_cells + 1)


def smooth_field(field, sigma_cells):
    """Gaussian smoothing over the two grid axes, periodic like the cell.

    The normalised kernel with wrap-around neither adds nor loses stress, so the
    mean is preserved (to rounding).
    """
    return gaussian_filter(np.asarray(field, dtype=float),
                           sigma=(sigma_cells, sigma_cells, 0), mode="wrap")


def smoothed_field(positions, disk_stress, L, n_cells, sigma_cells):
    """coarse_grained_field followed by periodic Gaussian smoothing of width sigma_cells."""
    field, edges = coarse_grained_field(positions, disk_stress, L, n_cells)
    return smooth_field(field, sigma_cells), edges
