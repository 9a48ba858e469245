"""The run-folder format end to end and the stored references: real tiny shear runs, one per
variant of yade_scripts/lib/checks/reference.py (the default model, the bond dashpots, one
ablation), read back through postproc, against tests/reference/<variant>.csv (regenerate:
make reference). Each file states its tolerances, the YADE version and the commit that made it
(why those tolerances: yade_scripts/lib/checks/reference.py, EXACT and RELATIVE)."""
import io

import numpy as np
import pandas as pd
import pytest

from postproc import runs
from postproc.base.runfolder import SNAPSHOT_KEYS, TIMESERIES_COLUMNS
from yade_scripts.lib.checks import reference

pytestmark = [pytest.mark.yade]


@pytest.fixture(scope="module", params=reference.VARIANTS)
def variant_run(request, tmp_path_factory):
    folder = reference.make_run(tmp_path_factory.mktemp(f"regression_{request.param}"), request.param)
    return request.param, runs.read_run(folder.path)


def test_every_variant_has_a_reference_that_says_who_made_it_and_its_tolerances():
    for variant in reference.VARIANTS:
        fields, _ = reference.read_reference(reference.reference_file(variant))
        assert fields["variant"] == variant
        assert fields["yade_version"] and fields["project_commit"], fields
        assert set(fields["exact"].split(",")) <= set(TIMESERIES_COLUMNS) and 0 < float(fields["relative"]) < 1e-6


def test_a_real_run_reads_back_through_postproc(variant_run):
    _, run = variant_run
    assert isinstance(run, runs.Run), run
    assert run.status == "finished" and run.timeseries_notes == []
    assert tuple(run.timeseries.columns) == TIMESERIES_COLUMNS
    assert run.snapshot_strains() == [0.0, 0.3]
    snapshot = run.snapshot(0.3)
    assert set(snapshot) == set(SNAPSHOT_KEYS)
    assert len(snapshot["radii"]) == run.n_disks == len(run.cluster_id)
    assert abs(run.column("gamma")[-1] - 0.3) < 1e-9


def test_the_run_repeats_its_stored_reference(variant_run):
    variant, run = variant_run
    fields, text = reference.read_reference(reference.reference_file(variant))
    want_all, got = pd.read_csv(io.StringIO(text)), run.timeseries
    assert list(got.columns) == list(want_all.columns) and len(got) == len(want_all)
    exact, relative = fields["exact"].split(","), float(fields["relative"])
    assert int(got["bonds_broken"].sum()) > 0, "the reference run must break bonds to test the law"
    for column in want_all.columns:
        want, have = want_all[column].to_numpy(float), got[column].to_numpy(float)
        if column in exact:
            assert np.array_equal(want, have), f"{variant} {column}"
        else:
            scale = max(np.max(np.abs(want)), 1e-300)
            worst = np.max(np.abs(have - want)) / scale
            assert worst <= relative, f"{variant} {column}: off by {worst:.3g} of its scale (allowed {relative})"
