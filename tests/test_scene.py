"""Scene building (yade_scripts/scene_builder.py and the build_scene.py entry).

The real scene is the demo preset cut to 2 x 250 + 2 x 500 disks; its clusters
come from the project's cluster library (library/clusters, validated by their
generator signature; packed and cached there, ~25 s, if missing). Bad input is
refused in-process and by the entry script run as a subprocess in a temporary
copy of the repository, so that a modified scenes.toml never touches the real one.
"""
import json
import math
import os
import shutil

import numpy as np
import pytest
from scipy.spatial import cKDTree

from materials import params
from postproc.base import paths
from yade_scripts.lib.scene import cluster_packing, scene_builder

from shear_processes import run_yade  # tests/

pytestmark = [pytest.mark.yade]

SMALL_SCENE = dict(n_small=2, N_small=250, n_large=2, N_large=500)


@pytest.fixture(scope="module")
def packing():
    return params.read_toml(paths.PACKING)


@pytest.fixture(scope="module")
def spec():
    return scene_builder.load_spec("demo", 0, SMALL_SCENE)


@pytest.fixture(scope="module")
def scene(spec, material, packing):
    return scene_builder.build_scene(spec, material, packing, progress=lambda message: None)


def periodic_pairs(scene, cutoff):
    """Pairs closer than cutoff (centre distance, minimum image) with their gap."""
    tree = cKDTree(scene.positions, boxsize=scene.L)
    pairs = tree.query_pairs(cutoff, output_type="ndarray")
    delta = scene.positions[pairs[:, 1]] - scene.positions[pairs[:, 0]]
    delta -= scene.L * np.round(delta / scene.L)
    d_ij = scene.radii[pairs[:, 0]] + scene.radii[pairs[:, 1]]
    return pairs, np.hypot(*delta.T) - d_ij, d_ij


def min_image(delta, L):
    return delta - L * np.round(delta / L)


def write_presets(tmp_path, text, name="scenes.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


# --- the paper's cell ----------------------------------------------------------------

def test_paper_cell_size(material, packing):
    """L from D(500), D(1000), 20 + 20 clusters and the fractions: the paper's 233.4 d (4 s.f.)."""
    spec = scene_builder.load_spec("paper", 0)
    assert (spec.n_small, spec.N_small, spec.n_large, spec.N_large) == (20, 500, 20, 1000)
    assert spec.cluster_fraction == 0.80
    diameters = [material.cluster_diameter(n, packing["cluster"]["packing_fraction"])
                 for n in scene_builder.cluster_sizes(spec)]
    L = scene_builder.cell_size(diameters, spec.cluster_fraction)
    assert abs(L - 233.4) < 0.05, L
    assert sum(math.pi / 4 * D ** 2 for D in diameters) / L ** 2 == pytest.approx(0.80, rel=1e-12)
    scene_builder.check_cell(diameters, L)  # the paper's cell holds its clusters


# --- a small real scene --------------------------------------------------------------

def test_scene_counts_and_fraction(spec, scene, material, packing):
    sizes = [250] * 2 + [500] * 2
    assert len(scene.radii) == sum(sizes)
    assert np.array_equal(np.bincount(scene.cluster_id), sizes)
    diameters = [material.cluster_diameter(n, packing["cluster"]["packing_fraction"]) for n in sizes]
    cluster_fraction = sum(math.pi / 4 * D ** 2 for D in diameters) / scene.L ** 2
    assert cluster_fraction == pytest.approx(0.80, rel=1e-12)
    summary = scene_builder.scene_summary(scene)
    assert summary["cluster_area_fraction"] == pytest.approx(0.80, rel=1e-12)
    # disks fill 0.80 of each cluster, clusters 0.80 of the cell
    assert np.sum(math.pi * scene.radii ** 2) / scene.L ** 2 == pytest.approx(0.64, abs=0.005)
    assert np.array_equal(scene.masses, [material.disk_mass(2 * r) for r in scene.radii])


def test_positions_inside_cell(scene):
    assert np.all(scene.positions >= 0) and np.all(scene.positions < scene.L)


def test_no_overlap_between_clusters(scene, packing):
    pairs, gaps, _ = periodic_pairs(scene, 2 * scene.radii.max())
    inter = scene.cluster_id[pairs[:, 0]] != scene.cluster_id[pairs[:, 1]]
    assert inter.any(), "the clusters should have neighbours at 0.80"  # guards a vacuous test
    assert gaps[inter].min() >= 0, gaps[inter].min()
    # inside each cluster the packing's bound holds after rotation and wrapping
    assert -gaps[~inter].min() < packing["cluster"]["max_overlap"]


def test_clusters_are_rotated_copies_of_the_library(spec, scene, material, packing):
    """Each cluster is its library cluster moved rigidly (rotation, no reflection), inside its circle."""
    centres = np.array(scene.metadata["cluster_centres"])
    diameters = scene.metadata["cluster_diameters"]
    angles = []
    for index, n_disks in enumerate(scene_builder.cluster_sizes(spec)):
        size_index = 0 if index < spec.n_small else 1
        k = index if size_index == 0 else index - spec.n_small
        library, cached = cluster_packing.load_or_pack(
            n_disks, scene_builder.cluster_seed(spec, size_index, k), material, packing)
        assert cached
        mine = scene.cluster_id == index
        offset = min_image(scene.positions[mine] - centres[index], scene.L)
        assert np.array_equal(scene.radii[mine], library.radii)
        assert np.allclose(np.hypot(*offset.T), np.hypot(*library.positions.T), atol=1e-9)
        turn = np.angle((offset[:, 0] + 1j * offset[:, 1]) / (library.positions[:, 0] + 1j * library.positions[:, 1]))
        assert np.ptp(np.unwrap(turn)) < 1e-9  # one angle for every disk: a rotation
        angles.append(turn[0])
        # the packing's bound (see test_packing.test_every_disk_inside_half_D)
        tol = packing["cluster"]["max_overlap_after_compaction"] * (1 + diameters[index] / 2)
        assert np.max(np.hypot(*offset.T) + scene.radii[mine]) <= diameters[index] / 2 + tol
    assert len(set(np.round(angles, 6))) == len(angles)  # each cluster its own rotation


def test_bonds_only_inside_clusters_and_below_u(scene, material):
    bonds = scene.bonds
    assert bonds.shape[1] == 2 and len(bonds) > 0
    assert np.all(bonds[:, 0] < bonds[:, 1])
    assert len(np.unique(bonds, axis=0)) == len(bonds)
    assert np.all(scene.cluster_id[bonds[:, 0]] == scene.cluster_id[bonds[:, 1]])
    delta = min_image(scene.positions[bonds[:, 1]] - scene.positions[bonds[:, 0]], scene.L)
    d_ij = scene.radii[bonds[:, 0]] + scene.radii[bonds[:, 1]]
    gaps = np.hypot(*delta.T) - d_ij
    assert np.all(gaps < material.u * d_ij), np.max(gaps / d_ij)
    # and they are all the intra-cluster pairs with gap < u d_ij in the periodic scene
    pairs, gaps, d_ij = periodic_pairs(scene, 2 * scene.radii.max() * (1 + material.u))
    intra = scene.cluster_id[pairs[:, 0]] == scene.cluster_id[pairs[:, 1]]
    expected = {tuple(p) for p in np.sort(pairs[intra & (gaps < material.u * d_ij)], axis=1).tolist()}
    assert {tuple(b) for b in bonds.tolist()} == expected
    summary = scene_builder.scene_summary(scene)
    assert summary["bonds"] == sum(report["bonds"] for report in scene.metadata["clusters"])
    assert summary["isolated_disks"] == 0 and summary["fragments"] == 4


def test_same_seed_same_scene(spec, scene, material, packing):
    again = scene_builder.build_scene(spec, material, packing, progress=lambda message: None)
    assert again.positions.tobytes() == scene.positions.tobytes()
    assert np.array_equal(again.bonds, scene.bonds)


def test_save_load_round_trip(scene, tmp_path):
    path = tmp_path / "scenes" / "small_seed00.npz"
    scene_builder.save_scene(scene, path)
    assert [p.name for p in path.parent.iterdir()] == [path.name]  # no temporary file left
    loaded = scene_builder.load_scene(path)
    for name in ("positions", "radii", "masses", "cluster_id", "bonds"):
        original, back = getattr(scene, name), getattr(loaded, name)
        assert back.dtype == original.dtype and back.tobytes() == original.tobytes(), name
    assert loaded.L == scene.L
    expected = json.loads(json.dumps(dict(scene.metadata, summary=scene_builder.scene_summary(scene))))
    assert loaded.metadata == expected
    assert scene_builder.scene_summary(loaded) == scene_builder.scene_summary(scene)


# --- refused input, in-process -------------------------------------------------------

def test_unknown_preset_refused():
    with pytest.raises(params.ParameterError, match="unknown preset 'nope'"):
        scene_builder.load_spec("nope", 0)


@pytest.mark.parametrize("key", ["N_small", "N_large"])
def test_cluster_of_one_disk_refused(key):
    with pytest.raises(params.ParameterError, match=f"{key}' = 1 must be >= 2 disks"):
        scene_builder.load_spec("demo", 0, {key: 1})


def test_unknown_override_refused():
    with pytest.raises(params.ParameterError, match="override 'n_tiny' is not a scene count"):
        scene_builder.load_spec("demo", 0, {"n_tiny": 3})


@pytest.mark.parametrize("fraction", ["0.90", "1.2", "0.0", "-0.5", '"0.8"'])
def test_unreachable_cluster_fraction_refused(tmp_path, fraction):
    text = paths.SCENE_PRESETS.read_text().replace("cluster_fraction = 0.80", f"cluster_fraction = {fraction}", 1)
    assert f"cluster_fraction = {fraction}" in text
    path = write_presets(tmp_path, text)
    with pytest.raises(params.ParameterError, match="cluster_fraction .* cannot be reached") as error:
        scene_builder.load_spec("paper", 0, path=path)
    assert str(path) in str(error.value)


def test_a_preset_sets_its_own_cluster_fraction(tmp_path, material, packing):
    """lite_cf070 and lite_cf075: the lite clusters (the same cluster seeds) in a larger cell; a
    preset's fraction out of range is refused with its key named."""
    lite, wide = scene_builder.load_spec("lite", 3), scene_builder.load_spec("lite_cf070", 3)
    assert (lite.cluster_fraction, wide.cluster_fraction, scene_builder.load_spec("lite_cf075", 3).cluster_fraction) \
        == (0.80, 0.70, 0.75)
    assert [scene_builder.cluster_seed(wide, i, k) for i in (0, 1) for k in range(6)] == \
        [scene_builder.cluster_seed(lite, i, k) for i in (0, 1) for k in range(6)]
    diameters = [material.cluster_diameter(n, packing["cluster"]["packing_fraction"])
                 for n in scene_builder.cluster_sizes(wide)]
    assert scene_builder.cell_size(diameters, 0.70) / scene_builder.cell_size(diameters, 0.80) == \
        pytest.approx(math.sqrt(0.80 / 0.70), rel=1e-12)
    path = write_presets(tmp_path, "cluster_fraction = 0.80\n[wide]\n"
                                   "n_small = 2\nN_small = 250\nn_large = 2\nN_large = 500\ncluster_fraction = 0.9\n")
    with pytest.raises(params.ParameterError, match="'wide.cluster_fraction' = 0.9 cannot be reached"):
        scene_builder.load_spec("wide", 0, path=path)


def test_a_preset_overrides_the_packing_generator_for_its_clusters_only(tmp_path, packing):
    """packing_generator replaces keys of packing.toml's [generator] in the preset's packing (and so its
    clusters' cache entries and its runs' identity); a preset without it records the spec it always had."""
    path = write_presets(tmp_path, "cluster_fraction = 0.80\n[slow]\nn_small = 2\nN_small = 250\nn_large = 2\n"
                                   "N_large = 500\npacking_generator = {steps_per_gravity_stage = 3000}\n"
                                   "[plain]\nn_small = 2\nN_small = 250\nn_large = 2\nN_large = 500\n")
    slow, plain = scene_builder.load_spec("slow", 0, path=path), scene_builder.load_spec("plain", 0, path=path)
    assert slow.packing_generator == (("steps_per_gravity_stage", 3000),)
    assert scene_builder.effective_packing(slow, packing)["generator"] == dict(packing["generator"],
                                                                             steps_per_gravity_stage=3000)
    assert scene_builder.effective_packing(plain, packing) == packing
    assert slow.as_dict()["packing_generator"] == {"steps_per_gravity_stage": 3000}
    assert "packing_generator" not in plain.as_dict()
    original = path.read_text()
    for bad, message in (("{steps = 3}", "must be a table of keys of packing.toml's"),
                         ("{steps_per_gravity_stage = 3000.0}", "must be a int, as in packing.toml")):
        text = original.replace("{steps_per_gravity_stage = 3000}", bad)
        with pytest.raises(params.ParameterError, match=message):
            scene_builder.load_spec("slow", 0, path=write_presets(tmp_path, text, "bad.toml"))


@pytest.mark.parametrize("counts", [(1, 0), (0, 1)])
def test_one_cluster_preset_refused(tmp_path, material, packing, counts):
    """A single cluster at fraction 0.80 needs L = 0.99 D: the cell is smaller than the cluster."""
    path = write_presets(tmp_path, "cluster_fraction = 0.80\n[one]\n"
                                   f"n_small = {counts[0]}\nN_small = 250\nn_large = {counts[1]}\nN_large = 500\n")
    spec = scene_builder.load_spec("one", 0, path=path)
    with pytest.raises(params.ParameterError, match="smaller than a cluster"):
        scene_builder.build_scene(spec, material, packing, progress=lambda message: None)


def test_two_equal_clusters_cannot_reach_the_fraction(tmp_path, material, packing):
    """Two circles of D in a periodic square are at most L/sqrt(2) apart: fraction <= pi/4 < 0.80.

    load_spec accepts the fraction (it is below the bidisperse limit); the
    placement must then refuse it rather than return overlapping clusters.
    """
    path = write_presets(tmp_path, "cluster_fraction = 0.80\n[two]\n"
                                   "n_small = 2\nN_small = 250\nn_large = 0\nN_large = 500\n")
    spec = scene_builder.load_spec("two", 0, path=path)
    with pytest.raises(params.ParameterError, match="cluster fraction cannot be reached"):
        scene_builder.build_scene(spec, material, packing, progress=lambda message: None)


def test_no_cluster_and_negative_seed_refused():
    with pytest.raises(params.ParameterError, match="has no cluster"):
        scene_builder.load_spec("demo", 0, {"n_small": 0, "n_large": 0})
    with pytest.raises(params.ParameterError, match="seed"):
        scene_builder.load_spec("demo", -1)


# --- refused input, the entry script -------------------------------------------------

@pytest.fixture(scope="module")
def repo_copy(tmp_path_factory):
    """The code and parameter files in a temporary root: its scenes/ is a fresh folder."""
    root = tmp_path_factory.mktemp("repo")
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for folder in ("materials", "postproc", "yade_scripts"):
        shutil.copytree(paths.ROOT / folder, root / folder, ignore=ignore)
    shutil.copy(paths.ROOT / "matplotlibrc", root / "matplotlibrc")
    return root


def run_build_scene(root, *args):
    env = dict(os.environ, OMP_NUM_THREADS="1", MPLCONFIGDIR=str(root / ".mplconfig"))
    return run_yade(root / "yade_scripts" / "build_scene.py", *args, env=env, cwd=root, timeout=120)


@pytest.mark.parametrize("args, message", [
    (("nope", 0), "unknown preset 'nope'"),
    (("demo", 0, "-", 1, "-", "-"), "N_small' = 1 must be >= 2"),
    (("demo", 0, 1, "-", 0, "-"), "smaller than a cluster"),
    (("demo", "x"), "must be integers"),
    (("demo",), "usage"),
])
def test_entry_bad_input_exits_2_without_file(repo_copy, args, message):
    result = run_build_scene(repo_copy, *args)
    assert result.returncode == 2, (result.returncode, result.stderr[-2000:])
    assert message in result.stderr, result.stderr[-2000:]
    scenes = repo_copy / "scenes"
    assert not scenes.exists() or not any(scenes.iterdir())


def test_entry_unreachable_fraction_exits_2_without_file(repo_copy):
    presets = repo_copy / "materials" / "scenes.toml"
    original = presets.read_text()
    try:
        presets.write_text(original.replace("cluster_fraction = 0.80", "cluster_fraction = 0.90", 1))
        result = run_build_scene(repo_copy, "demo", 0)
    finally:
        presets.write_text(original)
    assert result.returncode == 2, result.stderr[-2000:]
    assert f"{presets}: cluster_fraction = 0.9 cannot be reached" in result.stderr, result.stderr[-2000:]
    scenes = repo_copy / "scenes"
    assert not scenes.exists() or not any(scenes.iterdir())


def test_entry_in_the_real_repository_refuses_unknown_preset():
    before = set(paths.SCENES.glob("nope*")) if paths.SCENES.exists() else set()
    result = run_build_scene(paths.ROOT, "nope", 0)
    assert result.returncode == 2 and "unknown preset 'nope'" in result.stderr, result.stderr[-2000:]
    assert not paths.scene_file("nope", 0).exists()
    assert (set(paths.SCENES.glob("nope*")) if paths.SCENES.exists() else set()) == before
