"""Drawing helpers shared by the figure scripts (headless, Agg)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from postproc.base import paths  # noqa: E402

plt.rcParams.update({key: value for key, value in matplotlib.rc_params_from_file(
    str(paths.ROOT / "matplotlibrc"), use_default_template=False).items() if key != "backend"})


def cluster_colours(cluster_id, seed=1):
    """One distinct colour per initial cluster, shuffled so that neighbours differ."""
    n = int(cluster_id.max()) + 1
    order = np.random.default_rng(seed).permutation(n)
    return plt.get_cmap("tab20")(order[cluster_id] % 20)


def draw_disks(ax, positions, radii, colours, L, title=None):
    """Disks as true circles in a square periodic cell of side L (positions wrapped)."""
    xy = np.mod(positions, L)
    diameters = 2 * radii
    ax.add_collection(EllipseCollection(diameters, diameters, np.zeros_like(radii), units="xy", offsets=xy,
                                        offset_transform=ax.transData, facecolors=colours, edgecolors="none"))
    ax.set_xlim(0, L)
    ax.set_ylim(0, L)
    ax.set_aspect("equal")
    ax.set_xlabel("x / d")
    ax.set_ylabel("y / d")
    if title:
        ax.set_title(title)


def save(fig, path_without_suffix, formats=("png", "pdf")):
    """Write the figure as PNG and PDF; return the written paths."""
    path_without_suffix.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in formats:
        target = path_without_suffix.with_suffix("." + fmt)
        fig.savefig(target)
        written.append(target)
    plt.close(fig)
    return written
