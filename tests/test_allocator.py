"""jemalloc, which the Makefile preloads into every YADE it starts for speed, changes no result.

Two real `yade -n -x yade_scripts/shear.py` processes shear the same scene of bonded
clusters, one with glibc's malloc and one with jemalloc (LD_PRELOAD, as bench-alloc sets
it): the timeseries must be byte-identical and the last snapshot equal array by array. The
run breaks bonds, so interactions are erased and created while it runs: any order that
followed the addresses malloc hands out (a set of objects, a pointer-keyed map) would show.
No tolerance: one thread repeats a run bit for bit (the kill -9 test), so any difference is
a dependence on the allocator.
"""
import json

import numpy as np
import pytest

from postproc.base import paths
from yade_scripts.lib.bench import allocator
from yade_scripts.lib.scene import hand_built_scenes

import makefile_vars  # tests/
from shear_processes import SHEAR, run_yade  # tests/

pytestmark = [pytest.mark.yade,
              pytest.mark.skipif(not paths.JEMALLOC.exists(),
                                 reason=f"{paths.JEMALLOC} is missing (Debian libjemalloc2: make deps installs it)")]


@pytest.fixture(scope="module")
def runs(tmp_path_factory, material):
    tmp = tmp_path_factory.mktemp("allocator")
    scene = tmp / "lattice9.npz"
    hand_built_scenes.lattice_cluster_scene(scene, material, 3, 6.0, 13.0)
    folders = {}
    for name in allocator.ALLOCATORS:
        keys = {"scene": str(scene), "output": str(tmp / name), "shear_rate": 0.01, "gamma_max": 0.6,
                "start": "affine", "snapshot_strains": [0.0, 0.6], "exact_resume": True,
                "sync_steps": 200}
        run_file = tmp / f"{name}.toml"
        run_file.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items()))
        done = run_yade(SHEAR, run_file, env=allocator.environment(name), timeout=600)
        assert done.returncode == 0, done.stderr[-2000:]
        folders[name] = tmp / name
    return folders


def test_the_makefile_preloads_the_library_the_project_names():
    assert makefile_vars.assigned("JEMALLOC") == [str(paths.JEMALLOC)]


def test_each_run_records_the_allocator_it_ran_with(runs):
    for name, folder in runs.items():
        assert json.loads((folder / "run.json").read_text())["allocator"] == name


def test_jemalloc_changes_nothing_in_a_run_that_breaks_bonds(runs):
    glibc, jemalloc = runs["glibc"], runs["jemalloc"]
    rows = (glibc / "timeseries.csv").read_text().splitlines()
    column = rows[0].split(",").index("intact_bonds")
    first, last = (int(rows[k].split(",")[column]) for k in (1, -1))
    assert last < first, "the run must break bonds to test erasing interactions"
    assert (jemalloc / "timeseries.csv").read_bytes() == (glibc / "timeseries.csv").read_bytes()
    a, b = np.load(glibc / "snapshots" / "gamma_0.6.npz"), np.load(jemalloc / "snapshots" / "gamma_0.6.npz")
    assert a.files == b.files
    for key in a.files:
        assert np.array_equal(a[key], b[key]), key
