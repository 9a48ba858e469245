"""Speed changes that claim to change nothing, or only round-off, checked on real runs.

- Ig2_Sphere_Sphere_ScGeom6D with updateRotations off (contact_law): the twist and
  bending it skips feed only the moment law, which no material here uses, so a run must
  be byte-identical to one with YADE's default (on).
- Sorted reloads (run_defaults' sorted_reloads): a reload writes the interactions in
  body-id order, which reorders force sums only; a run must equal its unsorted twin to
  round-off, and a folder recorded before the key existed must resume with its old
  (unsorted) reloads, so that it still repeats its uninterrupted self exactly. The same for
  sort_trigger: a folder from before it resumes with YADE's own trigger (tests/test_plugin.py
  checks the plugin's).

The scene is the 3 x 3 lattice of bonded clusters from the affine start, which breaks bonds
from the first rows (interactions erased and created while it runs), with a reload every
200 steps.
"""
import json

import numpy as np
import pandas as pd
import pytest

from postproc.base import paths
from yade_scripts.lib.run import run_config
from yade_scripts.lib.scene import hand_built_scenes

from shear_processes import SHEAR, kill_after_a_checkpoint, yade_run

pytestmark = [pytest.mark.yade]

# exact_resume: these changes are about reloaded scenes, which only the exact mode makes between checkpoints
KEYS = {"shear_rate": 0.01, "start": "affine", "exact_resume": True, "sync_steps": 200}
# One thread sums the same forces in a different order: the differences measured on this run
# are below 2e-17 of each column's largest value; 1e-12 leaves room for a longer chaotic growth
# and still fails on any change of physics (a bond broken one row apart moves a column by 1e-3).
ROUND_OFF = 1e-12
STOCK_ROTATIONS = paths.ROOT / "tests" / "stock_rotations_shear.py"


@pytest.fixture(scope="module")
def scene(tmp_path_factory, material):
    path = tmp_path_factory.mktemp("speed_changes") / "lattice9.npz"
    hand_built_scenes.lattice_cluster_scene(path, material, 3, 6.0, 13.0)
    return path


def write_run(folder, name, scene, **keys):
    keys = dict(KEYS, scene=str(scene), output=str(folder / name), **keys)
    path = folder / f"{name}.toml"
    path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items()))
    return path


def shear(path, entry=SHEAR):
    process = yade_run(path, entry)
    _, err = process.communicate(timeout=300)
    assert process.returncode == 0, err[-2000:]
    return run_config.load_run_config(path).output_dir


def breaks_bonds(out):
    bonds = pd.read_csv(out / "timeseries.csv")["intact_bonds"]
    return bonds.iloc[-1] < bonds.iloc[0]


def test_skipping_the_rotations_changes_nothing(tmp_path, scene):
    keys = dict(gamma_max=0.6, snapshot_strains=[0.0, 0.6])
    fast = shear(write_run(tmp_path, "fast", scene, **keys))
    rotations = shear(write_run(tmp_path, "rotations", scene, **keys), STOCK_ROTATIONS)
    assert breaks_bonds(fast), "the run must break bonds to test erased and new interactions"
    assert (fast / "timeseries.csv").read_bytes() == (rotations / "timeseries.csv").read_bytes()
    a, b = np.load(fast / "snapshots" / "gamma_0.6.npz"), np.load(rotations / "snapshots" / "gamma_0.6.npz")
    assert a.files == b.files
    for key in a.files:
        assert np.array_equal(a[key], b[key]), key


def test_sorted_reloads_change_round_off_only(tmp_path, scene):
    runs = {flag: pd.read_csv(shear(write_run(tmp_path, f"sorted_{flag}", scene, gamma_max=1.0,
                                              snapshot_strains=[0.0], sorted_reloads=flag)) / "timeseries.csv")
            for flag in (False, True)}
    assert json.loads((tmp_path / "sorted_True" / "run.json").read_text())["config"]["sorted_reloads"] is True
    unsorted, sorted_ = runs[False], runs[True]
    # the reorder shows in the last digits (this is what gives the resume test below its teeth)
    assert (tmp_path / "sorted_True" / "timeseries.csv").read_bytes() != \
        (tmp_path / "sorted_False" / "timeseries.csv").read_bytes()
    assert list(unsorted.columns) == list(sorted_.columns) and len(unsorted) == len(sorted_) == 101
    for column in unsorted.columns:
        scale = max(float(np.max(np.abs(unsorted[column]))), 1e-300)
        worst = float(np.max(np.abs(sorted_[column] - unsorted[column]))) / scale
        assert worst <= ROUND_OFF, (column, worst)


def test_a_folder_from_before_the_key_resumes_with_its_own_reloads(tmp_path, scene):
    """Killed, its run.json stripped of sorted_reloads, sort_trigger and exact_resume (as a folder made
    before the keys), and started again under the new defaults (sorted; the plugin's trigger where it
    is loaded; no reloads): byte-identical to an uninterrupted unsorted exact run with YADE's trigger."""
    new_keys = ("sorted_reloads", "sort_trigger", "exact_resume")
    keys = dict(gamma_max=1.0, snapshot_strains=[0.0], checkpoint_interval_s=1e-6, sorted_reloads=False,
                sort_trigger="absolute")
    reference = yade_run(write_run(tmp_path, "reference", scene, **keys))
    _, err = reference.communicate(timeout=300)
    assert reference.returncode == 0, err
    out = tmp_path / "old"
    rows_at_kill = kill_after_a_checkpoint(yade_run(write_run(tmp_path, "old", scene, **keys)), out)
    assert rows_at_kill < 102, "the run must be killed before it ends"
    record = json.loads((out / "run.json").read_text())
    for key in new_keys:
        del record["config"][key]
    (out / "run.json").write_text(json.dumps(record))
    # the run file now asks for the new defaults (exact_resume false in so many words)
    resumed = yade_run(write_run(tmp_path, "old", scene, exact_resume=False,
                                 **{k: v for k, v in keys.items() if k not in new_keys}))
    _, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0 and "resuming at gamma" in err, err
    config = json.loads((out / "run.json").read_text())["config"]
    assert config["sorted_reloads"] is False and config["sort_trigger"] == "absolute" and config["exact_resume"]
    assert (out / "timeseries.csv").read_bytes() == (tmp_path / "reference" / "timeseries.csv").read_bytes()
