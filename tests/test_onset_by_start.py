"""The start-of-shear comparison (postproc/studies/onset.py and its figure) on synthetic runs with known answers.

Synthetic runs (postproc/synthetic_study.py) keep <k> at <k>(0) up to gamma = 0.5 and
then follow <k>(0) 0.5 / gamma, intact bonds in proportion. Runs relabelled
`affine` here follow <k>(0) min(1, 0.25 / gamma) instead.
"""
import json
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402

from postproc.base.runfolder import RunFolder  # noqa: E402
from postproc.figures import onset_by_start as onset_figure  # noqa: E402
from postproc.runs import open_study  # noqa: E402
from postproc.studies import onset as onset_by_start  # noqa: E402

N_ROWS, GAMMA_MAX = 201, 1.0
GRID = GAMMA_MAX / (N_ROWS - 1)  # the onset is the first row past the threshold: exact to one row


def relabel_as_affine(folder, knee):
    """Give a synthetic run the start `affine` and <k>, intact bonds proportional to min(1, knee / gamma)."""
    files = RunFolder(folder)
    info = json.loads(files.run_json.read_text())
    info["config"]["start"] = "affine"
    files.run_json.write_text(json.dumps(info))
    rows = pd.read_csv(files.timeseries)
    shape = np.minimum(1.0, knee / np.maximum(rows.gamma.to_numpy(), 1e-12))
    rows["mean_fragment_size"] = rows.mean_fragment_size.iloc[0] * shape
    rows["intact_bonds"] = np.round(rows.intact_bonds.iloc[0] * shape).astype(np.int64)
    rows.to_csv(files.timeseries, index=False)
    folder.rename(folder.with_name(folder.name + "_affine"))


def test_onset_ratio_and_breakage_per_start(tmp_path):
    folder = tmp_path / "onset_start"
    keys = dict(log_rates=(-3.0,), n_disks=200, n_clusters=4, n_rows=N_ROWS, gamma_max=GAMMA_MAX,
                snapshot_strains=(0.0,), stress_noise=0.0)
    write_synthetic_study(folder, seeds=(0, 1, 2), **keys)
    for run in write_synthetic_study(tmp_path / "other", seeds=(0, 1, 2, 3), **keys):
        relabel_as_affine(run, knee=0.25)
    for run in sorted((tmp_path / "other").iterdir()):
        run.rename(folder / run.name)
    failed = folder / "synthetic_rate-3_seed03_affine"
    info = json.loads(RunFolder(failed).run_json.read_text())
    info["status"] = "failed: overlap 0.5 d"
    RunFolder(failed).run_json.write_text(json.dumps(info))

    data = onset_by_start.measure(open_study(folder))
    rigid, affine = (data["rates"]["-3.0"][s] for s in ("rigid_clusters", "affine"))
    assert (rigid["runs"], rigid["failed"], affine["runs"], affine["failed"]) == (3, 0, 3, 1)
    # <k>/<k>(0) first below 0.9 where knee / gamma < 0.9
    assert rigid["onset"][0] == pytest.approx(0.5 / 0.9, abs=GRID) and rigid["onset"][1] == 0.0
    assert affine["onset"][0] == pytest.approx(0.25 / 0.9, abs=GRID)
    assert rigid["k_ratio_at_paper_onset"][0] == pytest.approx(1.0, abs=1e-12)
    assert affine["k_ratio_at_paper_onset"][0] == pytest.approx(0.5, rel=1e-9)
    # bonds broken by gamma 0.3: none before the knee; 1 - 0.25 / 0.3 past it (rounding of 400 bonds)
    assert rigid["broken_by_early_strain"][0] == pytest.approx(0.0, abs=1e-12)
    assert affine["broken_by_early_strain"][0] == pytest.approx(1 - 0.25 / 0.3, abs=1.5 / 400)

    assert onset_by_start.main([str(folder), "--figures", str(tmp_path / "figures")]) == 0
    assert onset_figure.main([str(folder), "--figures", str(tmp_path / "figures")]) == 0
    assert json.loads((tmp_path / "figures" / "onset_by_start.json").read_text()) == json.loads(json.dumps(data))
    assert (tmp_path / "figures" / "onset_by_start.png").stat().st_size > 0


def test_report_section_before_and_after_the_study(tmp_path, monkeypatch):
    monkeypatch.setattr(onset_by_start.paths, "FIGURES", tmp_path)
    assert "Not measured yet (`make study-onset`)" in onset_by_start.report_section(tmp_path / "REPORT.md")
    target = onset_by_start.result_file()
    target.parent.mkdir(parents=True)
    entry = {"runs": 8, "failed": 1, "onset": [0.05, 0.01, 8], "k_ratio_at_paper_onset": [0.2, 0.03, 8],
             "broken_by_early_strain": [0.1, 0.02, 8]}
    target.write_text(json.dumps({"paper_onset": 0.5, "early_strain": 0.3, "onset_fraction": 0.9,
                                  "rates": {"-3.0": {"rest": entry}}}))
    text = onset_by_start.report_section(tmp_path / "REPORT.md")
    assert "| 10^-3 | rest | 8 | 1 | 0.05 +- 0.01 | 0.2 +- 0.03 | 0.1 +- 0.02 |" in text, text
    entry["onset"] = [0.5, 0.1, 7]  # one run never fell below 90 %
    target.write_text(json.dumps({"paper_onset": 0.5, "early_strain": 0.3, "onset_fraction": 0.9,
                                  "rates": {"-4.5": {"rigid_clusters": entry}}}))
    assert "| 0.5 +- 0.1 (7 of 8 fell) |" in onset_by_start.report_section(tmp_path / "REPORT.md")
