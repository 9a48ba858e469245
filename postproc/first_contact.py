"""When the clusters of a scene first touch under the rigid-cluster start's motion (YADE-free).

A run that starts from rigid clusters (start = "rigid_clusters") gives each cluster the flow's
velocity at its centre, x' = gamma_dot y, and a spin of -gamma_dot / 2; with no force between
clusters each keeps them until it meets another. So from a run's gamma = 0 snapshot the strain at
which each cluster first touches another follows from geometry alone: each cluster's disks are
carried rigidly (centre x += gamma y, turned by -gamma / 2) in the Lees-Edwards cell (lattice
vectors (L, 0) and (gamma L, L)), and a touch is two disks of different clusters within the sum of
their radii. This is where collisions can start, before the flow departs from the affine; a lever on
it (the cluster fraction) tests whether fragmentation follows it. A scene file's summary:
python3 -m postproc.first_contact SCENE.npz [...].
"""
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

STRAIN_STEP = 1e-3      # the strain grid the touches are found on (a touch is dated to within it)
SURFACE_DEPTH = 2.0     # disks within this many of the largest diameter of a cluster's rim can touch first


def rigid_clusters(positions, radii, cluster_id, L):
    """[(centre (2,), offsets (k, 2), radii (k,), ids (k,))] per cluster: the centroid of its disks
    unwrapped about the first, and the disks near its rim (the only ones that can touch first)."""
    positions, radii, ids = np.asarray(positions, float), np.asarray(radii, float), np.asarray(cluster_id)
    depth = SURFACE_DEPTH * 2 * float(radii.max())
    out = []
    for c in np.unique(ids):
        mine = ids == c
        rel = positions[mine] - positions[mine][0]
        rel -= L * np.round(rel / L)
        centre = positions[mine][0] + rel.mean(axis=0)
        offsets = rel - rel.mean(axis=0)
        reach = np.hypot(*offsets.T) + radii[mine]
        rim = reach >= reach.max() - depth
        out.append((centre, offsets[rim], radii[mine][rim], np.full(int(rim.sum()), c)))
    return out


def positions_at(clusters, gamma):
    """The rim disks' positions at strain gamma (centres carried by the flow, turned by -gamma/2)."""
    angle = -gamma / 2
    turn = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    return np.concatenate([np.array([c[0] + gamma * c[1], c[1]]) + offsets @ turn.T
                           for (c, offsets, _, _) in clusters])


def first_touch(positions, radii, cluster_id, L, gamma_max=0.5, step=STRAIN_STEP):
    """{cluster id: the first strain on the grid at which one of its disks touches a disk of another
    cluster (math.inf if none by gamma_max)}."""
    clusters = rigid_clusters(positions, radii, cluster_id, L)
    r = np.concatenate([c[2] for c in clusters])
    ids = np.concatenate([c[3] for c in clusters])
    first = {int(c[3][0]): math.inf for c in clusters}
    reach = 2 * float(r.max())
    for gamma in np.arange(0.0, gamma_max + 0.5 * step, step):
        p = positions_at(clusters, float(gamma))
        # images by the sheared cell's lattice vectors; centres drift by at most gamma L along x
        shifts = [(i * L + j * gamma * L, j * L) for i in range(-2, 3) for j in (-1, 0, 1)]
        images = np.concatenate([p + s for s in shifts])
        close = cKDTree(p).sparse_distance_matrix(cKDTree(images), reach, output_type="ndarray")
        a, b = close["i"], close["j"] % len(p)
        touching = (ids[a] != ids[b]) & (close["v"] <= r[a] + r[b])
        for c in np.unique(ids[a[touching]]):
            if not math.isfinite(first[int(c)]):
                first[int(c)] = float(gamma)
        if all(math.isfinite(v) for v in first.values()):
            break
    return first


def touch_summary(strains, marks=(0.01, 0.02, 0.05, 0.1)):
    """{"median": the strain by which half the clusters have touched another, "by": {strain: fraction}}."""
    s = np.asarray(list(strains), dtype=float)
    return {"median": float(np.median(s)), "by": {str(m): float(np.mean(s <= m)) for m in marks}}


def main(argv=None):
    """python3 -m postproc.first_contact SCENE.npz ...: each scene's first-touch summary (to gamma 0.5)."""
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        print("usage: python3 -m postproc.first_contact SCENE.npz [SCENE.npz ...]", file=sys.stderr)
        return 2
    for path in argv:
        with np.load(path) as z:
            first = first_touch(z["positions"], z["radii"], z["cluster_id"], float(z["L"]), 0.5)
        summary = touch_summary([min(v, 0.5) for v in first.values()])
        by = ", ".join(f"{float(k):g}: {v:.2f}" for k, v in summary["by"].items())
        print(f"{path}: {len(first)} clusters, half touched another by gamma {summary['median']:.3g}; "
              f"share touched by gamma {by}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
