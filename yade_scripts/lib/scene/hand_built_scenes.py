"""Small scene files for the shear-run tests, built by hand in milliseconds.

They use the scene file format of yade_scripts/scene_builder.py, so that the
shear run loads them exactly as it loads packed scenes.
"""
import math

import numpy as np

from yade_scripts.lib.scene.scene_builder import Scene, save_scene


def _metadata(material, L, centres, seed):
    return {"spec": {"preset": "synthetic", "seed": seed}, "material": material.as_dict(), "L": L,
            "cluster_centres": np.asarray(centres).tolist(), "cluster_diameters": [], "clusters": []}


def gas_scene(path, material, n_disks, L, seed=0):
    """Unbonded disks of both sizes at random, without overlap: each disk its own cluster."""
    rng = np.random.default_rng(seed)
    diameters = np.where(np.arange(n_disks) % 2 == 0, material.diameter_small, material.diameter_large)
    radii = 0.5 * diameters
    positions = np.empty((n_disks, 2))
    for i in range(n_disks):
        while True:
            candidate = rng.random(2) * L
            delta = positions[:i] - candidate
            delta -= L * np.round(delta / L)
            if i == 0 or np.all(np.hypot(*delta.T) > radii[:i] + radii[i] + 0.05):
                positions[i] = candidate
                break
    scene = Scene(positions, radii, np.array([material.disk_mass(d) for d in diameters]), np.arange(n_disks),
                  np.empty((0, 2), dtype=np.int64), L, _metadata(material, L, positions, seed))
    save_scene(scene, path)
    return scene


def lattice_cluster_scene(path, material, clusters_per_side, cluster_radius, spacing, seed=0, y_shift=0.0):
    """Round clusters of small disks on a triangular lattice at contact (every neighbour pair bonded).

    Clusters sit on a square grid of pitch `spacing` (in d); the cell is
    clusters_per_side * spacing wide. y_shift = spacing / 2 puts a row of
    clusters across the periodic boundary y = 0.
    """
    d = material.diameter_small
    L = clusters_per_side * spacing
    n_rows = int(cluster_radius / (d * math.sqrt(3) / 2)) + 1
    local = []
    for row in range(-n_rows, n_rows + 1):
        for col in range(-n_rows - 1, n_rows + 2):
            p = np.array([(col + 0.5 * (row % 2)) * d, row * d * math.sqrt(3) / 2])
            if np.hypot(*p) <= cluster_radius - 0.5 * d:
                local.append(p)
    local = np.array(local)
    positions, cluster_id, bonds, centres = [], [], [], []
    for k in range(clusters_per_side ** 2):
        centre = np.mod((np.array([k % clusters_per_side, k // clusters_per_side]) + 0.5) * spacing
                        + np.array([0.0, y_shift]), L)
        offset = len(local) * k
        delta = local[:, None, :] - local[None, :, :]
        i, j = np.nonzero(np.triu(np.hypot(delta[..., 0], delta[..., 1]) < d * (1 + 0.5 * material.u), 1))
        bonds.append(np.column_stack([i, j]) + offset)
        positions.append(np.mod(local + centre, L))
        cluster_id.append(np.full(len(local), k))
        centres.append(centre)
    n = len(local) * clusters_per_side ** 2
    scene = Scene(np.concatenate(positions), np.full(n, 0.5 * d), np.full(n, material.disk_mass(d)),
                  np.concatenate(cluster_id), np.concatenate(bonds), L, _metadata(material, L, centres, seed))
    save_scene(scene, path)
    return scene
