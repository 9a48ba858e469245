"""The packer's optional generator keys (release_ring_before_stage, ring_release_widening) and its
stage observer: absent, they pack byte for byte as the packer did before them.

The digests are of the packer at commit b0c6caf (before the options; the code now gives the same), on YADE
2023.02a (Debian, yade-double); every cached cluster and scene is keyed by packing.toml, so a
change of the default path would silently change them.
"""
import hashlib

import numpy as np
import pytest

from materials import params
from postproc.base import paths
from yade_scripts.lib.scene import cluster_packing

pytestmark = [pytest.mark.yade]

N_SMALL = 100  # below the packer's N >= 250: compact_in_ring alone, without the overlap check
DIGEST_COMPACT_100 = "0219849940d07a73b52b58484a4067bae2d530fe1d17435457089e71324532c0"
DIGEST_PACK_250_KEEP = "0b6e937f88bd79dda4be0b227fb4fb97ce1ad7a071c595d9c5f17f6ea1eb7359"


@pytest.fixture(scope="module")
def packing():
    return params.read_toml(paths.PACKING)


def start_of_small_cluster(material, gen):
    rng = np.random.default_rng(0)
    radii = 0.5 * cluster_packing.disk_diameters(N_SMALL, material, rng)
    half_D = 0.5 * material.cluster_diameter(N_SMALL, 0.8)
    start = cluster_packing.place_without_overlap(gen["initial_scale"] * radii, half_D, rng, gen["placement_attempts"])
    return start, radii, half_D


def digest(array):
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()


def test_compaction_without_the_options_is_as_before(material, packing):
    gen = packing["generator"]
    assert "release_ring_before_stage" not in gen and "ring_release_widening" not in gen
    start, radii, half_D = start_of_small_cluster(material, gen)
    seen = []
    observed = cluster_packing.compact_in_ring(start, radii, half_D, gen, lambda stage, pos: seen.append(stage))
    assert digest(observed) == DIGEST_COMPACT_100
    assert seen == [-1] + list(range(len(gen["gravity_stages"])))  # the observer does not perturb it


def test_keep_mode_cluster_is_as_before(material, packing):
    keep = dict(packing, cluster=dict(packing["cluster"], isolated_disks="keep"))
    assert digest(cluster_packing.pack_cluster(250, 0, material, keep).positions) == DIGEST_PACK_250_KEEP


@pytest.mark.parametrize("keys", [{"release_ring_before_stage": 2},
                                  {"release_ring_before_stage": 2, "ring_release_widening": 0.03}])
def test_releasing_the_ring_changes_the_compaction(material, packing, keys):
    gen = packing["generator"]
    start, radii, half_D = start_of_small_cluster(material, gen)
    released = cluster_packing.compact_in_ring(start, radii, half_D, dict(gen, **keys))
    assert digest(released) != DIGEST_COMPACT_100
    outer = np.max(np.hypot(*released.T) + radii)
    assert outer <= half_D * (1 + keys.get("ring_release_widening", 1.0)) + 1e-3  # the disks stay a cluster
