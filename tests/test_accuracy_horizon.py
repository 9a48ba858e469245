"""postproc.accuracy on runs of unequal length: a comparison reads each dt's runs and the reference's
up to the strain both reached (synthetic runs of postproc/synthetic_study.py, known answers)."""
import json
import os
import shutil
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402

from postproc import accuracy  # noqa: E402
from postproc.base.runfolder import RunFolder  # noqa: E402
from postproc.runs import open_study  # noqa: E402
from postproc.studies import accuracy_dt  # noqa: E402


def synthetic_dt_study(root):
    """Three seeds of a synthetic study at dt 0.05, to gamma 1 (201 rows, snapshots 0, 0.5, 1)."""
    return write_synthetic_study(root, log_rates=(-3.0,), seeds=range(3), n_disks=2000, n_clusters=4,
                                 n_rows=201, gamma_max=1.0, snapshot_strains=(0.0, 0.5, 1.0))


def copy_at_dt(folder, dt):
    """A copy of a run folder that says it ran at dt: (its RunFolder, its seed)."""
    copy = folder.with_name(f"{folder.name}_dt{dt}")
    shutil.copytree(folder, copy)
    files = RunFolder(copy)
    info = json.loads(files.run_json.read_text())
    info["config"]["dt"] = dt
    files.run_json.write_text(json.dumps(info))
    return files, info["config"]["seed"]


def test_a_longer_run_is_read_up_to_the_strain_all_runs_of_the_comparison_reached(tmp_path):
    """dt 0.05 runs go to gamma 1 (as a run shared with a longer study), their dt 0.2 copies stop at
    0.5 (the copies hold the same rows up to there). Read to 0.5 both are the same data: every
    error is 0. Read to their own ends, ln<k> (which falls after 0.5) and the onset (0.526 on
    the long runs, past 0.5) would differ."""
    for folder in synthetic_dt_study(tmp_path / "dt"):
        files, _ = copy_at_dt(folder, 0.2)
        rows = pd.read_csv(files.timeseries)
        rows[rows["gamma"] <= 0.5 + 1e-9].to_csv(files.timeseries, index=False)
        files.snapshot(1.0).unlink()
    study = open_study(tmp_path / "dt")
    (comparison,) = accuracy_dt.measure(study).values()
    rows = {r["dt"]: r for r in comparison["rows"]}
    for key in accuracy.OBSERVABLES:
        assert rows[0.2][key]["error"] == pytest.approx(0.0, abs=1e-12), key
    assert rows[0.2]["adequate"]
    assert rows[0.2]["bond_onset"]["reference"] == pytest.approx(0.5, abs=1e-9)  # the reference, read to 0.5
    assert rows[0.05]["bond_onset"]["value"] > 0.52  # the reference's own row, read to its end
    long_runs = [r for r in study.used if r.config["dt"] == 0.05]
    assert accuracy.bond_onset(long_runs[0]) > 0.52
    assert accuracy.observables(long_runs)["ln_k"][0] < accuracy.observables(long_runs, 0.5)["ln_k"][0]


def test_each_dt_is_read_as_far_as_it_and_the_reference_both_reached(tmp_path):
    """dt 0.1 copies of the dt 0.05 runs go to gamma 1 as those do, the dt 0.2 ones stop at 0.5:
    the dt 0.1 row is read to 1 (not cut to 0.5 by the dt 0.2 runs), against the reference read
    to 1 too (every error 0); the dt 0.2 row to 0.5; the cell's horizon stays the strain all reached."""
    for folder in synthetic_dt_study(tmp_path / "dt"):
        for dt, gamma_to in ((0.1, None), (0.2, 0.5)):
            files, _ = copy_at_dt(folder, dt)
            if gamma_to is not None:
                rows = pd.read_csv(files.timeseries)
                rows[rows["gamma"] <= gamma_to + 1e-9].to_csv(files.timeseries, index=False)
                files.snapshot(1.0).unlink()
    (comparison,) = accuracy_dt.measure(open_study(tmp_path / "dt")).values()
    rows = {r["dt"]: r for r in comparison["rows"]}
    assert rows[0.05]["horizon"] == pytest.approx(1.0) and rows[0.1]["horizon"] == pytest.approx(1.0)
    assert rows[0.2]["horizon"] == pytest.approx(0.5) and comparison["horizon"] == pytest.approx(0.5)
    assert rows[0.1]["bond_onset"]["value"] > 0.52  # read past 0.5: the long runs' own onset
    for key in accuracy.OBSERVABLES:
        assert rows[0.1][key]["error"] == pytest.approx(0.0, abs=1e-12), key
        assert rows[0.2][key]["error"] == pytest.approx(0.0, abs=1e-12), key
    assert comparison["largest_adequate_dt"] == 0.2
    (longer,) = accuracy_dt.measure(open_study(tmp_path / "dt"), min_gamma=1.0).values()
    assert sorted(r["dt"] for r in longer["rows"]) == [0.05, 0.1] and longer["horizon"] == pytest.approx(1.0)


def test_a_round_off_error_is_none_and_a_real_one_is_kept():
    """An onset read on the same record row at two dts differs by ~1e-14 (the row's strain is
    step * dt * rate): its error is 0, and the report says so. An error of 1e-6 on an onset of 0.1
    is a difference of the data, far above round-off (1e-9 of the values), and is kept; so is a
    stress error of 6e-8 against 3.6e-5 (round-off is relative to the values compared)."""
    def row(value, reference, se):
        obs = {k: (value, se) for k in accuracy.OBSERVABLES} | {"wall_s_per_strain": 1.0, "runs": 5}
        ref = {k: (reference, se) for k in accuracy.OBSERVABLES}
        return accuracy.compare_row(obs, ref)["bond_onset"]
    same_row = row(0.0999 + 1.5e-14, 0.0999, 0.014 / 2 ** 0.5)
    assert same_row["error"] == 0.0 and accuracy.error_text(same_row) == "0 (2 SE 0.028)"
    assert row(0.1 + 1e-6, 0.1, 0.01)["error"] == pytest.approx(1e-6, rel=1e-6)
    assert accuracy.error_text(row(3.57e-5 + 6.3e-8, 3.57e-5, 1.1e-6)).startswith("6.3e-08")


def test_paired_differences_follow_a_shift_per_scene_and_snap_round_off(tmp_path):
    """dt 0.2 copies of the dt 0.05 runs whose -Pxy is raised by 1.0, 1.1, 1.2 (x 1e-6) on seeds
    0, 1, 2: paired by scene, the -Pxy difference is their mean, 1.1e-6, with the t interval of
    those three numbers (half-width t(0.975, 2) * 0.1e-6 / sqrt(3) = 0.248e-6), and excludes 0;
    ln<k> and the onset, unchanged, pair to exactly 0. The report prints a table of them."""
    shifts = {0: 1.0e-6, 1: 1.1e-6, 2: 1.2e-6}
    for folder in synthetic_dt_study(tmp_path / "dt"):
        files, seed = copy_at_dt(folder, 0.2)
        rows = pd.read_csv(files.timeseries)
        rows["Pxy"] -= shifts[seed]
        rows.to_csv(files.timeseries, index=False)
    (comparison,) = accuracy_dt.measure(open_study(tmp_path / "dt")).values()
    rows = {r["dt"]: r for r in comparison["rows"]}
    assert "paired" not in rows[0.05]
    diff, low, high, pairs = rows[0.2]["paired"]["shear_stress"]
    assert pairs == 3 and diff == pytest.approx(1.1e-6, rel=1e-6)
    assert high - diff == pytest.approx(diff - low) and high - diff == pytest.approx(0.248e-6, rel=2e-3)
    assert rows[0.2]["shear_stress"]["error"] == pytest.approx(1.1e-6, rel=1e-6)  # unpaired: the same mean
    for key in ("ln_k", "bond_onset"):
        assert rows[0.2]["paired"][key] == [0.0, 0.0, 0.0, 3], key
    text = "\n".join(accuracy_dt.paired_lines({"-3": comparison}))
    assert "| 10^-3 | 0.2 | 3 | 0 [0, 0] | 1.1e-06 [8.5e-07, 1.3e-06] | 0 [0, 0] |" in text


def test_a_dt_that_chips_clusters_at_the_first_rows_is_judged_on_the_k_readings(tmp_path):
    """dt 0.2 copies whose <k> is cut to 60 % of <k>(0) at rows 1-4 (a few chipped disks, as a larger
    dt gives at the first records: make study-dt-switch), the rest unchanged: the means from gamma
    0.5 and the bond onset do not see it, "<k> below 90 %" does (row 1, left-censored, against the
    reference's own strain), so the dt is not adequate; "<k> halved" is not moved (60 % > 50 %)."""
    for folder in synthetic_dt_study(tmp_path / "dt"):
        files, _ = copy_at_dt(folder, 0.2)
        rows = pd.read_csv(files.timeseries)
        early = rows.index[1:5]
        rows.loc[early, "mean_fragment_size"] = 0.6 * rows["mean_fragment_size"].iloc[0]
        rows.to_csv(files.timeseries, index=False)
    study = open_study(tmp_path / "dt")
    (comparison,) = accuracy_dt.measure(study).values()
    rows = {r["dt"]: r for r in comparison["rows"]}
    first_row = [r for r in study.used if r.config["dt"] == 0.2][0].record_interval
    for key in accuracy.OBSERVABLES:
        assert rows[0.2][key]["error"] == pytest.approx(0.0, abs=1e-12), key
    assert rows[0.2]["k_onset"]["value"] == pytest.approx(first_row)
    assert rows[0.2]["k_onset"]["reference"] > 2 * first_row
    assert rows[0.2]["k_half"]["error"] == pytest.approx(0.0, abs=1e-12)
    assert not rows[0.2]["adequate"] and comparison["largest_adequate_dt"] == 0.05
