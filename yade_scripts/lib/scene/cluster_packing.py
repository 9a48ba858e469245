"""Pack one crushable cluster: N bidisperse disks inside a circle of diameter D(N).

YADE does the packing (frictionless disks grown inside a rigid ring, then
pressed by a central gravity stepped down); numpy finishes it geometrically:
a dilation far below u removes the residual overlaps, then rattlers are moved
onto their nearest neighbour, so that none is left without a bond.
Clusters are cached in library/clusters/ and rebuilt when the generator's
parameters change.
"""
import json
import math
import os
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from postproc.base import paths
from postproc.base.fragments import fragment_labels, fragment_stats

PACKING_MATERIAL_LABEL = "packing"


@dataclass
class Cluster:
    """Disk centres (relative to the cluster centre) and radii."""

    positions: np.ndarray
    radii: np.ndarray
    diameter: float       # D(N), the circle the disks were packed in
    seed: int


def disk_diameters(n_disks, material, rng):
    """Diameters d and 1.4 d in number ratio 1:1 (one more small disk if N is odd), shuffled."""
    n_large = n_disks // 2
    diameters = np.concatenate([np.full(n_disks - n_large, material.diameter_small),
                                np.full(n_large, material.diameter_large)])
    rng.shuffle(diameters)
    return diameters


def place_without_overlap(radii, container_radius, rng, attempts):
    """Random sequential placement of disks inside a circle."""
    positions = np.empty((len(radii), 2))
    for i, radius in enumerate(radii):
        for _ in range(attempts):
            rr = (container_radius - radius) * math.sqrt(rng.random())
            angle = 2 * math.pi * rng.random()
            candidate = np.array([rr * math.cos(angle), rr * math.sin(angle)])
            if i == 0 or np.all(np.hypot(*(positions[:i] - candidate).T) >= radii[:i] + radius):
                positions[i] = candidate
                break
        else:
            raise RuntimeError(f"could not place disk {i} of {len(radii)} without overlap in {attempts} attempts")
    return positions


def compact_in_ring(positions, radii, container_radius, gen, observe=None):
    """Grow the disks inside a ring and press them with a central gravity (YADE).

    Optional generator keys, whose absence is the packer as it was (the cache is keyed by them):
    release_ring_before_stage = k erases the ring before gravity stage k (0-based), or widens it
    by the fraction ring_release_widening if that is given. observe(stage, positions), if given,
    sees the disks after the growth (stage -1) and after every gravity stage.
    """
    from yade import CentralConstantAccelerationEngine, Omega, geom, utils
    from yade.wrapper import (Bo1_Facet_Aabb, Bo1_Sphere_Aabb, ForceResetter, FrictMat,
                              Ig2_Facet_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider,
                              InteractionLoop, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                              NewtonIntegrator)
    O = Omega()
    O.reset()
    O.periodic = False
    # young = 1/(2 r) would give kn = 1 for equal disks; any stiffness of order kn works for packing
    O.materials.append(FrictMat(young=1.0, poisson=1.0, frictionAngle=0.0, density=1.0, label=PACKING_MATERIAL_LABEL))
    ring_height = 4.0 * float(radii.max())

    def add_ring(radius):
        return O.bodies.append(geom.facetCylinder((0, 0, 0), radius=radius, height=ring_height,
                                                  segmentsNumber=gen["wall_segments"], wallMask=4,
                                                  material=PACKING_MATERIAL_LABEL,
                                                  fixed=True))  # wallMask 4: the side wall only, no caps

    ring_ids = add_ring(container_radius)
    scale = gen["initial_scale"]
    ids = []
    for (x, y), radius in zip(positions, radii):
        body = utils.sphere((x, y, 0.0), scale * radius, material=PACKING_MATERIAL_LABEL)
        body.state.blockedDOFs = "zXY"
        ids.append(O.bodies.append(body))
    centre = O.bodies.append(utils.sphere((0, 0, 0), 0.01 * float(radii.min()), fixed=True, mask=0))
    gravity = CentralConstantAccelerationEngine(centralBody=centre, accel=gen["gravity_stages"][0], reciprocal=False)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb()], verletDist=0.2 * float(radii.min())),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
        gravity,
        NewtonIntegrator(damping=gen["newton_damping"]),
    ]
    O.dt = gen["dt"]

    def set_scale(s):
        for body_id, radius in zip(ids, radii):
            body = O.bodies[body_id]
            body.shape.radius = s * radius
            mass = (2 * s * radius) ** 2  # disk mass ~ area; only the packing's dynamics sees it
            body.state.mass = mass
            inertia = 0.5 * mass * (s * radius) ** 2
            body.state.inertia = (inertia, inertia, inertia)

    def positions_now():
        return np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in ids])

    def release_ring():
        for facet_id in ring_ids:
            O.bodies.erase(facet_id)
        if "ring_release_widening" in gen:  # a new ring: moving the fixed facets would not re-bound them
            add_ring(container_radius * (1.0 + gen["ring_release_widening"]))

    stages = gen["growth_stages"]
    for k in range(1, stages + 1):
        set_scale(scale + (1.0 - scale) * k / stages)
        O.run(gen["steps_per_growth_stage"], True)
    if observe is not None:
        observe(-1, positions_now())
    for stage, accel in enumerate(gen["gravity_stages"]):
        if stage == gen.get("release_ring_before_stage"):
            release_ring()
        gravity.accel = accel
        O.run(gen["steps_per_gravity_stage"], True)
        if observe is not None:
            observe(stage, positions_now())
    packed = positions_now()
    O.reset()
    return packed


def neighbour_gaps(positions, radii, search):
    tree = cKDTree(positions)
    pairs = tree.query_pairs(search, output_type="ndarray")
    if len(pairs) == 0:
        return pairs, np.empty(0)
    dist = np.linalg.norm(positions[pairs[:, 0]] - positions[pairs[:, 1]], axis=1)
    return pairs, dist - radii[pairs[:, 0]] - radii[pairs[:, 1]]


def bonded_pairs(positions, radii, u):
    """Pairs with gap < u d_ij, d_ij the sum of radii (paper's bond rule)."""
    pairs, gaps = neighbour_gaps(positions, radii, 2 * radii.max() * (1 + u))
    d_ij = radii[pairs[:, 0]] + radii[pairs[:, 1]] if len(pairs) else np.empty(0)
    return pairs[gaps < u * d_ij] if len(pairs) else pairs.reshape(0, 2)


def attach_loose_groups(positions, radii, u):
    """Join every bonded group that is not the largest to the rest of the cluster.

    Rattlers (and the odd pair of them) sit in cages without a bond. Each such
    group is translated, as a rigid body, toward the nearest disk outside it
    until that gap is u d_ij / 2. No other gap shrinks below that: the move is
    shorter than the group's smallest gap to the rest.
    """
    positions = positions.copy()
    for _ in range(len(radii)):
        labels = fragment_labels(len(radii), bonded_pairs(positions, radii, u))
        sizes = np.bincount(labels)
        if len(sizes) == 1:
            return positions
        group = np.flatnonzero(labels == np.argmin(sizes))
        others = np.flatnonzero(labels != labels[group[0]])
        tree = cKDTree(positions[others])
        best = (np.inf, None, None)
        for i in group:
            for j in tree.query_ball_point(positions[i], radii[i] + radii.max() + 4 * radii.max()):
                k = others[j]
                gap = np.linalg.norm(positions[k] - positions[i]) - radii[i] - radii[k]
                if gap < best[0]:
                    best = (gap, i, k)
        gap, i, k = best
        if i is None:
            raise RuntimeError("a loose group of disks has no neighbour within two diameters")
        direction = (positions[k] - positions[i]) / np.linalg.norm(positions[k] - positions[i])
        positions[group] += direction * (gap - 0.5 * u * (radii[i] + radii[k]))
    return positions


def remove_overlaps(positions, radii):
    """Dilate about the centre just enough that no pair overlaps (a relative change ~1e-6)."""
    pairs, gaps = neighbour_gaps(positions, radii, 2 * radii.max())
    if len(pairs) == 0 or gaps.min() >= 0:
        return positions
    dist = gaps + radii[pairs[:, 0]] + radii[pairs[:, 1]]
    factor = np.max((dist - gaps) / dist) * (1 + 1e-12)
    return positions * factor


ISOLATED_DISKS = ("attach", "keep")


def isolated_disks_mode(packing):
    """'attach' (default: loose groups are joined to the cluster) or 'keep' (left as the packing
    leaves them, as in the paper, whose clusters start with isolated disks)."""
    return packing["cluster"].get("isolated_disks", "attach")


def finish_cluster(packed, radii, u, isolated_disks="attach"):
    """Remove the compaction's residual overlaps, then bond every loose group to the cluster
    (unless isolated_disks is 'keep').

    The dilation comes first: it widens every gap by up to (factor - 1) * distance
    (a few 1e-6 d), which would break a bond sitting just below u d_ij (and leave
    a disk isolated) if the loose groups had already been attached. Attaching
    afterwards keeps every gap >= 0 (see attach_loose_groups) and checks the
    bonds on the final positions.
    """
    packed = remove_overlaps(packed, radii)
    return packed if isolated_disks == "keep" else attach_loose_groups(packed, radii, u)


def pack_cluster(n_disks, seed, material, packing):
    """Pack one cluster of n_disks; deterministic in (n_disks, seed, parameters)."""
    packed, radii, diameter = compact_cluster(n_disks, seed, material, packing)
    return Cluster(finish_cluster(packed, radii, material.u, isolated_disks_mode(packing)), radii, diameter, seed)


def compact_cluster(n_disks, seed, material, packing, observe=None):
    """The compacted disks (positions, radii) and D(N), before finish_cluster.

    A compaction that jams with overlaps above the bound is retried from
    another random start (a fixed sequence per seed), up to compaction_attempts.
    """
    if n_disks < 2:
        raise ValueError(f"a cluster needs at least 2 disks, got N = {n_disks}")
    cl, gen = packing["cluster"], packing["generator"]
    diameter = material.cluster_diameter(n_disks, cl["packing_fraction"])
    worst = 0.0
    for attempt in range(gen["compaction_attempts"]):
        rng = np.random.default_rng([seed, attempt])
        radii = 0.5 * disk_diameters(n_disks, material, rng)
        start = place_without_overlap(gen["initial_scale"] * radii, 0.5 * diameter, rng, gen["placement_attempts"])
        packed = compact_in_ring(start, radii, 0.5 * diameter, gen, observe)
        _, gaps = neighbour_gaps(packed, radii, 2 * radii.max())
        overlap = -gaps.min()
        if overlap <= cl["max_overlap_after_compaction"]:
            return packed, radii, diameter
        worst = max(worst, overlap)
    raise ValueError(
        f"packing fraction {cl['packing_fraction']} cannot be reached for N = {n_disks}: every one of "
        f"{gen['compaction_attempts']} compactions jammed with overlaps up to {worst:.2g} d "
        f"(> {cl['max_overlap_after_compaction']:g} d); clusters of N >= 250 reach it")


@dataclass
class ClusterReport:
    disks: int
    bonds: int
    bonds_per_disk: float
    isolated: int
    largest_component: int
    max_overlap: float
    packing_fraction: float
    outer_radius_over_half_D: float


def cluster_report(cluster, u):
    bonds = bonded_pairs(cluster.positions, cluster.radii, u)
    stats = fragment_stats(len(cluster.radii), bonds)
    _, gaps = neighbour_gaps(cluster.positions, cluster.radii, 2 * cluster.radii.max())
    degree = np.bincount(bonds.ravel(), minlength=len(cluster.radii))
    outer = np.max(np.hypot(*cluster.positions.T) + cluster.radii)
    return ClusterReport(
        disks=len(cluster.radii), bonds=len(bonds), bonds_per_disk=2 * len(bonds) / len(cluster.radii),
        isolated=int(np.sum(degree == 0)), largest_component=int(stats.largest),
        max_overlap=float(max(0.0, -gaps.min())) if len(gaps) else 0.0,
        packing_fraction=float(np.sum(np.pi * cluster.radii ** 2) / (np.pi * (cluster.diameter / 2) ** 2)),
        outer_radius_over_half_D=float(outer / (cluster.diameter / 2)),
    )


def generator_signature(n_disks, seed, material, packing):
    """Everything that decides a cluster's geometry; a cache entry is valid only for it."""
    return {
        "n_disks": n_disks, "seed": seed,
        "diameter_small": material.diameter_small, "diameter_ratio": material.diameter_ratio, "u": material.u,
        "packing": packing,
        # 2: overlaps removed before loose groups are attached (version 1 could leave a disk isolated)
        "generator_version": 2,
    }


def load_or_pack(n_disks, seed, material, packing, library=paths.CLUSTER_LIBRARY):
    """The cached cluster for (n_disks, seed) if its parameters match; else pack and cache it."""
    signature = generator_signature(n_disks, seed, material, packing)
    keep = "_keep" if isolated_disks_mode(packing) == "keep" else ""  # both kinds cached side by side
    path = library / f"N{n_disks}_seed{seed}{keep}.npz"
    if path.exists():
        with np.load(path) as data:
            if json.loads(str(data["signature"])) == signature:
                return Cluster(data["positions"], data["radii"], float(data["diameter"]), seed), True
    cluster = pack_cluster(n_disks, seed, material, packing)
    library.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + f".tmp{os.getpid()}.npz")
    np.savez(tmp, positions=cluster.positions, radii=cluster.radii, diameter=cluster.diameter,
             signature=json.dumps(signature))
    tmp.replace(path)
    return cluster, False
