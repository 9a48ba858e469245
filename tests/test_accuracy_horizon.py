"""postproc.accuracy on runs of unequal length: a comparison reads every run up to the strain
all of them reached (synthetic runs of tests/synthetic_study.py, known answers)."""
import json
import os
import shutil
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from synthetic_study import write_synthetic_study  # noqa: E402

from postproc import accuracy  # noqa: E402
from postproc.runfolder import RunFolder  # noqa: E402
from postproc.runs import open_study  # noqa: E402
from postproc.studies import accuracy_dt  # noqa: E402


def test_a_longer_run_is_read_up_to_the_strain_all_runs_of_the_comparison_reached(tmp_path):
    """dt 0.05 runs go to gamma 1 (as a run shared with a longer study), their dt 0.2 copies stop at
    0.5 (the copies hold the same rows up to there). Read to 0.5 both are the same data: every
    error is 0. Read to their own ends, ln<k> (which falls after 0.5) and the onset (0.526 on
    the long runs, past 0.5) would differ."""
    for folder in write_synthetic_study(tmp_path / "dt", log_rates=(-3.0,), seeds=range(3), n_disks=2000,
                                        n_clusters=4, n_rows=201, gamma_max=1.0, snapshot_strains=(0.0, 0.5, 1.0)):
        short = folder.with_name(folder.name + "_dt0.2")
        shutil.copytree(folder, short)
        files = RunFolder(short)
        info = json.loads(files.run_json.read_text())
        info["config"]["dt"] = 0.2
        files.run_json.write_text(json.dumps(info))
        rows = pd.read_csv(files.timeseries)
        rows[rows["gamma"] <= 0.5 + 1e-9].to_csv(files.timeseries, index=False)
        files.snapshot(1.0).unlink()
    study = open_study(tmp_path / "dt")
    (comparison,) = accuracy_dt.measure(study).values()
    rows = {r["dt"]: r for r in comparison["rows"]}
    for key in accuracy.OBSERVABLES:
        assert rows[0.2][key]["error"] == pytest.approx(0.0, abs=1e-12), key
    assert rows[0.2]["adequate"]
    assert rows[0.05]["bond_onset"]["value"] == pytest.approx(0.5, abs=1e-9)
    long_runs = [r for r in study.used if r.config["dt"] == 0.05]
    assert accuracy.bond_onset(long_runs[0]) > 0.52
    assert accuracy.observables(long_runs)["ln_k"][0] < accuracy.observables(long_runs, 0.5)["ln_k"][0]
