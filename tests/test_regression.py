"""The run-folder format end to end and a stored reference: a real tiny shear run, read
back through postproc, against tests/reference/ (regenerate: make reference).

Tolerances: integer columns (steps, bonds, fragments) must match exactly; the others
within 1e-9 relative to the column's largest value. The same Debian YADE on one thread
repeats a run bit for bit (measured: the kill -9 test); 1e-9 leaves room for another
libm or CPU summing in another order, far below what a change of the law or of the
bookkeeping does to a run in which a third of the bonds break.
"""
import numpy as np
import pandas as pd
import pytest

from postproc import runs
from postproc.base.runfolder import SNAPSHOT_KEYS, TIMESERIES_COLUMNS

import regression_reference  # tests/ (on sys.path under pytest; 'tests' would be YADE's own package)

pytestmark = [pytest.mark.yade]

EXACT = ("step", "intact_bonds", "fragments", "largest_fragment", "bonds_broken")
RELATIVE = 1e-9


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    folder = regression_reference.make_run(tmp_path_factory.mktemp("regression"))
    return runs.read_run(folder.path)


def test_a_real_run_reads_back_through_postproc(reference_run):
    run = reference_run
    assert isinstance(run, runs.Run), run
    assert run.status == "finished" and run.timeseries_notes == []
    assert tuple(run.timeseries.columns) == TIMESERIES_COLUMNS
    assert run.snapshot_strains() == [0.0, 0.3]
    snapshot = run.snapshot(0.3)
    assert set(snapshot) == set(SNAPSHOT_KEYS)
    assert len(snapshot["radii"]) == run.n_disks == len(run.cluster_id)
    assert abs(run.column("gamma")[-1] - 0.3) < 1e-9


def test_the_run_repeats_the_stored_reference(reference_run):
    reference = pd.read_csv(regression_reference.TIMESERIES)
    got = reference_run.timeseries
    assert list(got.columns) == list(reference.columns) and len(got) == len(reference)
    for column in reference.columns:
        want, have = reference[column].to_numpy(float), got[column].to_numpy(float)
        if column in EXACT:
            assert np.array_equal(want, have), column
        else:
            scale = max(np.max(np.abs(want)), 1e-300)
            worst = np.max(np.abs(have - want)) / scale
            assert worst <= RELATIVE, f"{column}: off by {worst:.3g} of its scale (allowed {RELATIVE})"
