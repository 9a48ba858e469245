"""Cluster packing (yade_scripts/cluster_packing.py), with real YADE compactions.

Small clusters (N = 250, about 4 s each on one core) are packed once per module;
the paper's cluster sizes (500, 1000) are only checked through D(N). Every bound
comes from materials/packing.toml or the paper, and the geometry is re-measured
here by brute force (all pairs), not through the packing module's own helpers.
"""
import copy
import math

import numpy as np
import pytest

from materials import params
from postproc.base import paths
from postproc.base.fragments import fragment_stats
from yade_scripts.lib.scene import cluster_packing

pytestmark = [pytest.mark.yade]

N_TEST = 250


@pytest.fixture(scope="module")
def packing():
    return params.read_toml(paths.PACKING)


@pytest.fixture(scope="module")
def cluster(material, packing):
    return cluster_packing.pack_cluster(N_TEST, 0, material, packing)


@pytest.fixture(scope="module")
def cluster_again(material, packing):
    return cluster_packing.pack_cluster(N_TEST, 0, material, packing)


@pytest.fixture(scope="module")
def cluster_other_seed(material, packing):
    return cluster_packing.pack_cluster(N_TEST, 1, material, packing)


def all_pair_gaps(positions, radii):
    """Gap and d_ij (sum of radii = mean diameter) of every pair i < j."""
    i, j = np.triu_indices(len(radii), 1)
    dist = np.hypot(*(positions[i] - positions[j]).T)
    d_ij = radii[i] + radii[j]
    return i, j, dist - d_ij, d_ij


# --- D(N): the paper's 30.4 d and 43.0 d (3 significant figures: +-0.05 d) ----------

@pytest.mark.parametrize("n_disks, paper_diameter", [(500, 30.4), (1000, 43.0)])
def test_cluster_diameter_matches_paper(material, packing, n_disks, paper_diameter):
    D = material.cluster_diameter(n_disks, packing["cluster"]["packing_fraction"])
    assert abs(D - paper_diameter) < 0.05, D
    # and it is the formula of the issue, with <a> the 1:1 mean of the two disk areas
    mean_area = 0.5 * (math.pi / 4) * (1.0 ** 2 + 1.4 ** 2)
    assert D == pytest.approx(math.sqrt(n_disks * mean_area / 0.80 / (math.pi / 4)), rel=1e-12)


# --- one packed cluster -------------------------------------------------------------

def test_disk_sizes_one_to_one(material, cluster):
    small = np.sum(np.isclose(2 * cluster.radii, material.diameter_small))
    large = np.sum(np.isclose(2 * cluster.radii, material.diameter_large))
    assert (small, large) == (N_TEST // 2, N_TEST // 2)


def test_area_fraction(material, packing, cluster):
    target = packing["cluster"]["packing_fraction"]
    disk_area = np.sum(np.pi * cluster.radii ** 2)
    # nominal: disk area over the circle of diameter D(N)
    assert abs(disk_area / (np.pi * cluster.diameter ** 2 / 4) - target) <= 0.005
    # measured: over the circle the disks actually reach (a loose cluster would be < 0.80)
    outer = np.max(np.hypot(*cluster.positions.T) + cluster.radii)
    assert abs(disk_area / (np.pi * outer ** 2) - target) <= 0.005, outer / (cluster.diameter / 2)
    report = cluster_packing.cluster_report(cluster, material.u)
    assert abs(report.packing_fraction - target) <= 0.005


def test_max_overlap_below_bound(packing, cluster):
    _, _, gaps, _ = all_pair_gaps(cluster.positions, cluster.radii)
    assert -gaps.min() < packing["cluster"]["max_overlap"], gaps.min()


def test_every_disk_inside_half_D(packing, cluster):
    """Outer edge of every disk within D/2 + tol.

    The ring is a facet polygon inscribed in D/2 (its faces lie inside the
    circle); a disk may press into it by at most the compaction's overlap bound
    (max_overlap_after_compaction, since wall and disks share a stiffness), and the
    final dilation scales every position by at most 1 + that bound / d, which moves
    a disk at D/2 outward by (D/2) times it. So tol = bound (1 + D/2) in units of d.
    """
    bound = packing["cluster"]["max_overlap_after_compaction"]
    tol = bound * (1 + cluster.diameter / 2)
    outer = np.hypot(*cluster.positions.T) + cluster.radii
    assert outer.max() <= cluster.diameter / 2 + tol, (outer.max() - cluster.diameter / 2, tol)


def test_no_isolated_disk_and_one_component(material, cluster):
    bonds = cluster_packing.bonded_pairs(cluster.positions, cluster.radii, material.u)
    degree = np.bincount(bonds.ravel(), minlength=N_TEST)
    assert np.sum(degree == 0) == 0
    stats = fragment_stats(N_TEST, bonds)
    assert stats.n_fragments == 1 and stats.largest == N_TEST
    report = cluster_packing.cluster_report(cluster, material.u)
    assert (report.disks, report.isolated, report.largest_component) == (N_TEST, 0, N_TEST)
    assert report.bonds == len(bonds) and report.bonds_per_disk == pytest.approx(2 * len(bonds) / N_TEST)
    assert report.bonds_per_disk > 3.0, report.bonds_per_disk  # a packed cluster, not a chain


def test_bonds_are_exactly_the_pairs_with_gap_below_u_dij(material, cluster):
    """bonded_pairs (k-d tree) equals the brute-force set {gap < u d_ij}, and never more."""
    i, j, gaps, d_ij = all_pair_gaps(cluster.positions, cluster.radii)
    expected = {(a, b) for a, b, near in zip(i, j, gaps < material.u * d_ij) if near}
    bonds = cluster_packing.bonded_pairs(cluster.positions, cluster.radii, material.u)
    got = {tuple(sorted(map(int, pair))) for pair in bonds}
    assert len(got) == len(bonds), "duplicate bonds"
    assert got == expected


def test_finishing_keeps_a_bond_just_below_u():
    """The dilation that removes overlaps must not break a disk's only bond (YADE-free).

    Disks 0 and 1 overlap by 1e-4 d; disk 2's only bond is to disk 1 at a gap
    just below u d_ij. Dilating after attaching loose groups (generator version 1)
    widened that gap past u d_ij and left disk 2 isolated; finish_cluster dilates
    first and then attaches.
    """
    u = 5e-3
    radii = np.full(3, 0.5)
    x1 = 1 - 1e-4
    positions = np.array([[-x1 / 2, 0.0], [x1 / 2, 0.0], [x1 / 2 + 1 + 0.999 * u, 0.0]])
    assert len(cluster_packing.bonded_pairs(positions, radii, u)) == 2
    old_order = cluster_packing.remove_overlaps(cluster_packing.attach_loose_groups(positions, radii, u), radii)
    assert len(cluster_packing.bonded_pairs(old_order, radii, u)) == 1  # the defect this guards against
    finished = cluster_packing.finish_cluster(positions, radii, u)
    bonds = cluster_packing.bonded_pairs(finished, radii, u)
    assert fragment_stats(3, bonds).n_fragments == 1
    _, _, gaps, _ = all_pair_gaps(finished, radii)
    assert gaps.min() >= 0


def test_seed_that_left_an_isolated_disk(material, packing):
    """N = 500, seed 46: generator version 1 left one disk isolated (found by scene_survey, paper seed 2)."""
    cluster = cluster_packing.pack_cluster(500, 46, material, packing)
    report = cluster_packing.cluster_report(cluster, material.u)
    assert (report.isolated, report.largest_component) == (0, 500), report
    assert report.max_overlap < packing["cluster"]["max_overlap"]


# --- determinism ---------------------------------------------------------------------

def test_same_seed_is_bit_for_bit_identical(cluster, cluster_again):
    assert cluster.positions.tobytes() == cluster_again.positions.tobytes()
    assert cluster.radii.tobytes() == cluster_again.radii.tobytes()
    assert cluster.diameter == cluster_again.diameter


def test_other_seed_differs(cluster, cluster_other_seed):
    assert cluster_other_seed.positions.shape == cluster.positions.shape
    assert not np.array_equal(cluster.positions, cluster_other_seed.positions)
    assert not np.array_equal(cluster.radii, cluster_other_seed.radii)  # another shuffle of the sizes
    assert np.array_equal(np.sort(cluster.radii), np.sort(cluster_other_seed.radii))


# --- the cache -----------------------------------------------------------------------

def test_cache_returns_identical_cluster_and_rebuilds_on_change(material, packing, cluster, tmp_path_factory):
    library = tmp_path_factory.mktemp("library")
    first, cached = cluster_packing.load_or_pack(N_TEST, 0, material, packing, library=library)
    assert cached is False
    assert [p.name for p in library.iterdir()] == [f"N{N_TEST}_seed0.npz"]  # no temporary file left
    assert first.positions.tobytes() == cluster.positions.tobytes()

    second, cached = cluster_packing.load_or_pack(N_TEST, 0, material, packing, library=library)
    assert cached is True
    assert second.positions.tobytes() == first.positions.tobytes()
    assert second.radii.tobytes() == first.radii.tobytes()
    assert (second.diameter, second.seed) == (first.diameter, first.seed)

    changed = copy.deepcopy(packing)
    changed["generator"]["steps_per_gravity_stage"] = 1500  # also a shorter (cheaper) compaction
    rebuilt, cached = cluster_packing.load_or_pack(N_TEST, 0, material, changed, library=library)
    assert cached is False
    assert not np.array_equal(rebuilt.positions, first.positions)
    again, cached = cluster_packing.load_or_pack(N_TEST, 0, material, changed, library=library)
    assert cached is True and again.positions.tobytes() == rebuilt.positions.tobytes()
    assert [p.name for p in library.iterdir()] == [f"N{N_TEST}_seed0.npz"]


# --- refused input -------------------------------------------------------------------

@pytest.mark.parametrize("n_disks", [1, 0])
def test_fewer_than_two_disks_refused(material, packing, tmp_path, n_disks):
    with pytest.raises(ValueError, match="at least 2 disks"):
        cluster_packing.pack_cluster(n_disks, 0, material, packing)
    with pytest.raises(ValueError, match="at least 2 disks"):
        cluster_packing.load_or_pack(n_disks, 0, material, packing, library=tmp_path / "lib")
    assert not (tmp_path / "lib").exists()


def test_fifty_disks_cannot_reach_the_fraction(material, packing, tmp_path):
    """N = 50 jams in the ring with overlaps far above the bound: refused, nothing cached."""
    with pytest.raises(ValueError, match="cannot be reached for N = 50"):
        cluster_packing.load_or_pack(50, 0, material, packing, library=tmp_path / "lib")
    assert not (tmp_path / "lib").exists()
