"""Build a periodic scene of crushable clusters from a preset of materials/scenes.toml.

Clusters (cached, see cluster_packing) are placed without overlap in a square
periodic cell at the cluster area fraction, each with a random rotation. The
cluster circles are placed by growing them from random centres while
minimising their overlap energy; no bond joins two clusters.
"""
import json
import math
import os
import sys
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import minimize

from materials import params
from postproc.base import paths
from postproc.base.fragments import fragment_stats
from postproc.base.scene_file import Scene, load_scene  # noqa: F401 (callers read scenes through here)
from yade_scripts.lib.scene import cluster_packing

# Bidisperse disks (size ratio ~1.4) jam near 0.84 in 2D; random placement
# with overlap removal cannot go beyond it.
MAX_CLUSTER_FRACTION = 0.84
PRESET_KEYS = ("n_small", "N_small", "n_large", "N_large")
# A preset may also say what becomes of the disks the packing leaves isolated (cluster_packing.ISOLATED_DISKS),
# set its own cluster fraction (the file's top-level one otherwise) and override keys of packing.toml's
# [generator] for its clusters (packing_generator, an inline table).
OPTIONAL_PRESET_KEYS = ("isolated_disks", "cluster_fraction", "packing_generator")
# Circles are grown to this relative excess, so that at their true size they keep a gap.
CIRCLE_MARGIN = 1e-6
GROWTH_STEPS = 12
PLACEMENT_ATTEMPTS = 20


@dataclass(frozen=True)
class SceneSpec:
    preset: str
    n_small: int
    N_small: int
    n_large: int
    N_large: int
    cluster_fraction: float
    seed: int
    isolated_disks: str = "attach"
    packing_generator: tuple = ()   # ((key, value), ...) over packing.toml's [generator], sorted by key

    def as_dict(self):
        """The spec as a scene's metadata and a run's identity record it; an empty packing_generator is
        left out, so that every preset without one keeps the spec (and its runs the identity) it had."""
        out = asdict(self)
        if self.packing_generator:
            out["packing_generator"] = dict(self.packing_generator)
        else:
            del out["packing_generator"]
        return out


def load_spec(preset, seed, overrides=None, path=paths.SCENE_PRESETS):
    """A validated SceneSpec; overrides may replace any of n_small, N_small, n_large, N_large."""
    data = params.read_toml(path)
    fraction = data.get("cluster_fraction")
    presets = {key: value for key, value in data.items() if isinstance(value, dict)}
    if preset not in presets:
        raise params.ParameterError(f"{path}: unknown preset '{preset}' (known: {', '.join(presets)})")
    if not isinstance(fraction, (int, float)) or not 0 < fraction <= MAX_CLUSTER_FRACTION:
        raise params.ParameterError(
            f"{path}: cluster_fraction = {fraction!r} cannot be reached (must be in (0, {MAX_CLUSTER_FRACTION}])")
    table = dict(presets[preset])
    unknown = sorted(set(table) - set(PRESET_KEYS) - set(OPTIONAL_PRESET_KEYS))
    if unknown:
        allowed = ", ".join(PRESET_KEYS + OPTIONAL_PRESET_KEYS)
        raise params.ParameterError(f"{path}: unknown key '{preset}.{unknown[0]}' (allowed: {allowed})")
    if "cluster_fraction" in table:
        fraction = table.pop("cluster_fraction")
        if isinstance(fraction, bool) or not isinstance(fraction, (int, float)) \
                or not 0 < fraction <= MAX_CLUSTER_FRACTION:
            raise params.ParameterError(f"{path}: '{preset}.cluster_fraction' = {fraction!r} cannot be reached "
                                        f"(must be in (0, {MAX_CLUSTER_FRACTION}])")
    isolated = table.pop("isolated_disks", "attach")
    generator = table.pop("packing_generator", {})
    known = params.read_toml(paths.PACKING)["generator"]
    if not isinstance(generator, dict) or any(k not in known for k in generator):
        bad = sorted(generator) if isinstance(generator, dict) else generator
        raise params.ParameterError(f"{path}: '{preset}.packing_generator' = {bad!r} must be a table of keys of "
                                    f"{paths.PACKING.name}'s [generator] ({', '.join(known)})")
    for key, value in generator.items():
        if type(value) is not type(known[key]):
            raise params.ParameterError(f"{path}: '{preset}.packing_generator.{key}' = {value!r} must be a "
                                        f"{type(known[key]).__name__}, as in {paths.PACKING.name}")
    if isolated not in cluster_packing.ISOLATED_DISKS:
        raise params.ParameterError(f"{path}: '{preset}.isolated_disks' = {isolated!r} must be one of "
                                    f"{', '.join(cluster_packing.ISOLATED_DISKS)}")
    for key, value in (overrides or {}).items():
        if key not in PRESET_KEYS:
            raise params.ParameterError(f"override '{key}' is not a scene count (allowed: {', '.join(PRESET_KEYS)})")
        if value is not None:
            table[key] = value
    for key in PRESET_KEYS:
        value = table.get(key)
        if not isinstance(value, int) or isinstance(value, bool):
            raise params.ParameterError(f"{path}: '{preset}.{key}' = {value!r} must be an integer")
    for key in ("n_small", "n_large"):
        if table[key] < 0:
            raise params.ParameterError(f"{path}: '{preset}.{key}' = {table[key]} must be >= 0")
    for count, size in (("n_small", "N_small"), ("n_large", "N_large")):
        if table[count] > 0 and table[size] < 2:
            raise params.ParameterError(f"{path}: '{preset}.{size}' = {table[size]} must be >= 2 disks per cluster")
    if table["n_small"] + table["n_large"] < 1:
        raise params.ParameterError(f"{path}: preset '{preset}' has no cluster (n_small + n_large must be >= 1)")
    if not isinstance(seed, int) or seed < 0:
        raise params.ParameterError(f"seed = {seed!r} must be an integer >= 0")
    return SceneSpec(preset=preset, cluster_fraction=float(fraction), seed=seed, isolated_disks=isolated,
                     packing_generator=tuple(sorted((k, tuple(v) if isinstance(v, list) else v)
                                                    for k, v in generator.items())), **table)


def cluster_sizes(spec):
    return [spec.N_small] * spec.n_small + [spec.N_large] * spec.n_large


def cell_size(diameters, cluster_fraction):
    """L with sum of cluster areas / L^2 = cluster_fraction."""
    return math.sqrt(np.sum(math.pi / 4 * np.asarray(diameters) ** 2) / cluster_fraction)


def check_cell(diameters, L):
    if L <= max(diameters):
        raise params.ParameterError(
            f"the periodic cell (L = {L:.2f} d) would be smaller than a cluster (D = {max(diameters):.2f} d): "
            f"add clusters or lower cluster_fraction")


def _overlap_energy(flat, radii, L):
    x = flat.reshape(-1, 2)
    i, j = np.triu_indices(len(radii), 1)
    delta = x[j] - x[i]
    delta -= L * np.round(delta / L)
    dist = np.sqrt(np.sum(delta ** 2, axis=1))
    overlap = np.maximum(0.0, radii[i] + radii[j] - dist)
    energy = np.sum(overlap ** 2)
    coef = (2 * overlap / np.maximum(dist, 1e-300))[:, None] * delta
    grad = np.zeros_like(x)
    np.add.at(grad, i, coef)
    np.add.at(grad, j, -coef)
    return energy, grad.ravel()


def min_circle_gap(centres, radii, L):
    i, j = np.triu_indices(len(radii), 1)
    if len(i) == 0:
        return math.inf
    delta = centres[j] - centres[i]
    delta -= L * np.round(delta / L)
    return float(np.min(np.sqrt(np.sum(delta ** 2, axis=1)) - radii[i] - radii[j]))


def place_circles(diameters, L, rng):
    """Centres of non-overlapping circles in the periodic square of side L."""
    radii = 0.5 * np.asarray(diameters, dtype=float)
    for _ in range(PLACEMENT_ATTEMPTS):
        x = rng.random((len(radii), 2)) * L
        for scale in np.linspace(0.5, 1.0 + CIRCLE_MARGIN, GROWTH_STEPS):
            result = minimize(_overlap_energy, x.ravel(), args=(radii * scale, L), jac=True, method="L-BFGS-B",
                              options={"maxiter": 5000, "ftol": 1e-30, "gtol": 1e-14})
            x = result.x.reshape(-1, 2)
        if min_circle_gap(x, radii, L) >= 0:
            return wrap(x, L)
    raise params.ParameterError(f"cluster fraction cannot be reached: no overlap-free placement of "
                                f"{len(radii)} clusters in {PLACEMENT_ATTEMPTS} attempts")


def wrap(x, L):
    """Into [0, L): np.mod alone returns L itself for tiny negative x (-1e-17 -> L)."""
    x = np.mod(x, L)
    return np.where(x >= L, x - L, x)


def rotate(points, angle):
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]])


def cluster_seed(spec, size_index, k):
    """Distinct clusters across scene seeds: the k-th cluster of one size in scene seed s."""
    count = spec.n_small if size_index == 0 else spec.n_large
    return spec.seed * max(count, 1) + k


def effective_packing(spec, packing):
    """packing.toml's parameters with the preset's choice for isolated disks (only when it keeps them,
    so that the clusters of every other preset keep their cache entries) and its generator overrides."""
    if spec.isolated_disks != "attach":
        packing = dict(packing, cluster=dict(packing["cluster"], isolated_disks=spec.isolated_disks))
    if spec.packing_generator:
        overrides = {k: list(v) if isinstance(v, tuple) else v for k, v in spec.packing_generator}
        packing = dict(packing, generator=dict(packing["generator"], **overrides))
    return packing


def build_scene(spec, material, packing, progress=print):
    packing = effective_packing(spec, packing)
    sizes = cluster_sizes(spec)
    fraction = packing["cluster"]["packing_fraction"]
    diameters = [material.cluster_diameter(n, fraction) for n in sizes]
    L = cell_size(diameters, spec.cluster_fraction)
    check_cell(diameters, L)
    rng = np.random.default_rng(spec.seed)
    centres = place_circles(diameters, L, rng)
    positions, radii, cluster_id, bonds, reports = [], [], [], [], []
    offset = 0
    for index, n_disks in enumerate(sizes):
        size_index = 0 if index < spec.n_small else 1
        k = index if size_index == 0 else index - spec.n_small
        cluster, cached = cluster_packing.load_or_pack(n_disks, cluster_seed(spec, size_index, k), material, packing)
        progress(f"cluster {index + 1}/{len(sizes)}: N = {n_disks}, seed {cluster.seed}"
                 f"{' (cached)' if cached else ' (packed)'}")
        reports.append(asdict(cluster_packing.cluster_report(cluster, material.u)))
        local = rotate(cluster.positions, rng.uniform(0, 2 * math.pi))
        positions.append(wrap(local + centres[index], L))
        radii.append(cluster.radii)
        cluster_id.append(np.full(n_disks, index))
        bonds.append(cluster_packing.bonded_pairs(local, cluster.radii, material.u) + offset)
        offset += n_disks
    radii = np.concatenate(radii)
    bonds = np.concatenate(bonds) if bonds else np.empty((0, 2), dtype=np.int64)
    bonds = np.sort(bonds, axis=1)
    metadata = {
        "spec": spec.as_dict(), "material": material.as_dict(), "packing": packing,
        "L": L, "cluster_diameters": diameters, "cluster_centres": centres.tolist(), "clusters": reports,
    }
    return Scene(np.concatenate(positions), radii, np.array([material.disk_mass(2 * r) for r in radii]),
                 np.concatenate(cluster_id), bonds[np.lexsort((bonds[:, 1], bonds[:, 0]))], L, metadata)


def build_preset_scene(spec, progress=print):
    """build_scene with the project's material (paper.toml) and packing (packing.toml)."""
    return build_scene(spec, params.load_material(), params.read_toml(paths.PACKING), progress=progress)


def preset_scene_parameters(preset, seed):
    """What a scene built by build_preset_scene records of the parameters that made it
    (its metadata's spec, packing and material), without building it."""
    spec = load_spec(preset, seed)
    return json.loads(json.dumps({"spec": spec.as_dict(), "packing": effective_packing(spec, params.read_toml(paths.PACKING)),
                                  "material": params.load_material().as_dict()}))


def scene_summary(scene):
    stats = fragment_stats(len(scene.radii), scene.bonds)
    degree = np.bincount(scene.bonds.ravel(), minlength=len(scene.radii))
    disk_area = np.sum(math.pi * scene.radii ** 2)
    cluster_area = np.sum(math.pi / 4 * np.asarray(scene.metadata["cluster_diameters"]) ** 2)
    return {
        "disks": len(scene.radii), "clusters": int(scene.cluster_id.max()) + 1, "bonds": len(scene.bonds),
        "bonds_per_disk": 2 * len(scene.bonds) / len(scene.radii), "isolated_disks": int(np.sum(degree == 0)),
        "initial_mean_fragment_size": stats.mean_size, "fragments": stats.n_fragments,
        "largest_fragment": stats.largest, "L": scene.L,
        "cluster_area_fraction": cluster_area / scene.L ** 2, "disk_area_fraction": disk_area / scene.L ** 2,
    }


def save_scene(scene, path):
    """One .npz per scene, written atomically (no partial file on a crash)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + f".tmp{os.getpid()}.npz")
    metadata = dict(scene.metadata, summary=scene_summary(scene))
    np.savez(tmp, positions=scene.positions, radii=scene.radii, masses=scene.masses, cluster_id=scene.cluster_id,
             bonds=scene.bonds, L=scene.L, metadata=json.dumps(metadata))
    tmp.replace(path)


def ensure_scene(preset, seed, progress=lambda message: print(message, file=sys.stderr, flush=True)):
    """The scene file of (preset, seed), built first if it is missing."""
    path = paths.scene_file(preset, seed)
    if path.exists():
        return path
    spec = load_spec(preset, seed)
    scene = build_preset_scene(spec, progress=progress)
    save_scene(scene, path)
    return path
