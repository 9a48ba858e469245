"""The scene-size comparison (postproc/studies/accuracy_scene.py and its chart) on inputs with exact answers.

Pure comparisons on hand-made observables, and one synthetic study (tests/
synthetic_study.py) of two presets whose <k> curves differ
by an exact factor 2 at the start and have the same shape and stress.
"""
import json
import math
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402

from postproc.accuracy import ADEQUATE_SIGMAS  # noqa: E402
from postproc.figures import speed_accuracy_scene as scene_figure  # noqa: E402
from postproc.studies import accuracy_scene as scene  # noqa: E402

SE = 0.01
# rounding of means over runs and of logs: far below any SE used here
EXACT = 1e-12


def measured(disks, ln_k=1.0, stress=1e-4, alpha=2.0, wall=10.0, se=SE):
    """Observables of one preset as scene_measurements returns them."""
    return {"ln_k": (ln_k, se), "shear_stress": (stress, se * 1e-4), "alpha": (alpha, se), "bond_onset": (0.1, se),
            scene.NORMALISED: (ln_k - 6.0, se), "wall_s_per_strain": wall, "runs": 3, "alpha_strain": 2.0,
            "disks": disks, "clusters": disks // 750, "initial_mean_k": (750.0, 0.0),
            "disk_steps_per_s": 1e6, "seeds": [0, 1, 2], "partial": 0, "gamma_reached": 2.0}


def rows_by_preset(comparison):
    return {r["preset"]: r for r in comparison["rows"]}


def test_identical_ensembles_give_zero_error_and_are_adequate():
    comparison = scene.compare({"paper": measured(30000), "demo": measured(1500, wall=0.5)})
    assert comparison["reference_preset"] == "paper"          # the most disks
    demo = rows_by_preset(comparison)["demo"]
    for key in ("ln_k", "shear_stress", "alpha", "bond_onset", scene.NORMALISED):
        assert demo[key]["error"] == 0.0
    assert demo["ln_k"]["uncertainty"] == pytest.approx(math.hypot(SE, SE), abs=EXACT)
    assert demo["adequate"] and demo[scene.NORMALISED]["within"]
    assert demo["cost_vs_reference"] == pytest.approx(0.05)
    assert [r["preset"] for r in comparison["rows"]] == ["demo", "paper"]   # fewest disks first


@pytest.mark.parametrize("sigmas, adequate", [(0.5 * ADEQUATE_SIGMAS, True), (1.5 * ADEQUATE_SIGMAS, False)])
def test_a_shift_is_adequate_only_within_two_combined_se(sigmas, adequate):
    combined = math.hypot(SE, SE)
    shifted = measured(9000, alpha=2.0 + sigmas * combined)
    lite = rows_by_preset(scene.compare({"paper": measured(30000), "lite": shifted}))["lite"]
    assert lite["alpha"]["error"] == pytest.approx(sigmas * combined, abs=EXACT)
    assert lite["adequate"] is adequate
    assert lite["ln_k"]["error"] == 0.0                       # the other observables are untouched


def test_a_noisier_small_scene_sets_the_uncertainty():
    """The same shift is resolved against a quiet small scene and not against a noisy one."""
    shift = 3 * SE
    quiet = rows_by_preset(scene.compare({"paper": measured(30000, se=0.5 * SE),
                                          "demo": measured(1500, ln_k=1.0 + shift, se=0.5 * SE)}))["demo"]
    noisy = rows_by_preset(scene.compare({"paper": measured(30000, se=0.5 * SE),
                                          "demo": measured(1500, ln_k=1.0 + shift, se=3 * SE)}))["demo"]
    assert not quiet["adequate"] and noisy["adequate"]


@pytest.fixture(scope="module")
def two_presets(tmp_path_factory):
    """A 'small' preset (2 clusters of 100 disks) and a 'large' one (16 clusters of 50): <k>_0 100 vs 50."""
    study = tmp_path_factory.mktemp("studies") / "accuracy_scene"
    shared = dict(log_rates=(-2.5,), seeds=(0, 1, 2), n_rows=201, gamma_max=2.0,
                  snapshot_strains=(0.0, 0.5, 1.0, 2.0), stress_noise=0.0)
    write_synthetic_study(study, preset="small", n_disks=200, n_clusters=2, **shared)
    write_synthetic_study(study, preset="large", n_disks=800, n_clusters=16, **shared)
    figures = tmp_path_factory.mktemp("figures")
    scene.main([str(study), "--figures", str(figures)])
    scene_figure.main([str(study), "--figures", str(figures)])
    return study, figures


def test_study_files_and_exact_errors(two_presets):
    _, figures = two_presets
    for suffix in (".png", ".pdf", ".json"):
        assert (figures / f"{scene.STEM}{suffix}").is_file()
    data = json.loads((figures / f"{scene.STEM}.json").read_text())
    comparison = data["-2.5"]
    assert comparison["reference_preset"] == "large"
    small = rows_by_preset(comparison)["small"]
    assert small["disks"] == 200 and small["clusters"] == 2
    assert small["initial_mean_k"][0] == pytest.approx(100.0 * 0.98, rel=EXACT)   # mean seed factor 0.98
    # the curves differ by exactly a factor 2: ln <k> by ln 2, ln(<k>/<k>_0) and -Pxy not at all
    assert small["ln_k"]["error"] == pytest.approx(math.log(2.0), abs=EXACT)
    assert small[scene.NORMALISED]["error"] < EXACT and small[scene.NORMALISED]["within"]
    assert small["shear_stress"]["error"] < EXACT
    assert not small["adequate"]                              # ln 2 is far beyond 2 SE (~0.02)
    assert small["cost_vs_reference"] == pytest.approx(1.0)   # the synthetic runs share their wall times
    # <k> holds to gamma 0.5, then falls as 0.5 / gamma: below 90 % one row (0.01) past 0.5 / 0.9
    assert small["onset"][0] == pytest.approx(0.5 / 0.9, abs=0.01) and small["onset"][2] == 3
    assert small["k_ratio_at_paper_onset"][0] == pytest.approx(1.0, abs=EXACT)


def test_report_section_from_the_json_or_not_measured(two_presets, tmp_path):
    _, figures = two_presets
    text = scene.report_section(tmp_path / "REPORT.md", source=figures / f"{scene.STEM}.json")
    assert "| 10^-2.5 | small | 200 | 3 |" in text and "| 10^-2.5 | large | 800 | 3 |" in text
    assert "reference" in text and "| no | 0.56 +- 0 | 1 +- 0 |" in text, text
    missing = scene.report_section(tmp_path / "REPORT.md", source=tmp_path / "absent.json")
    assert "not measured yet (`make study-accuracy`)" in missing
