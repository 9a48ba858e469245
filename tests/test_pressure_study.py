"""The constant-pressure study's reading (postproc/studies/pressure.py) on synthetic plain-disk runs with a
known mu(I) and phi(I): the fit gives back the line's constants, a drifting window is not steady, a pressure
the servo missed is not held, and the report and chart are written. YADE-free."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from materials import params
from postproc.base.runfolder import PRESSURE_COLUMNS, TIMESERIES_COLUMNS, RunFolder
from postproc.figures import pressure as figure
from postproc.studies import pressure

P = 1e-3
MU_MIN, B, PHI_MAX, A = 0.2, 1.0, 0.82, 0.3
LOG_RATES = (-4.5, -4.0, -3.5, -3.0, -2.75, -2.5, -2.25)
ROWS = 201


def write_run(study, log_rate, seed, drift=0.0, pressure_factor=1.0, noise=0.01, gamma_max=5.0, mu_offset=0.0,
              material_file="materials/paper.toml", dt=0.1, variant="plain_disks", consolidation=None, scene=None,
              k_start=375.0):
    """A finished plain-disk run at constant pressure whose mu and phi follow the known lines at its I
    (times a per-row noise), with -Pxy drifting by `drift` x mu over the run and <Pyy> = pressure_factor x P;
    mu_offset shifts mu (an arm's change), material_file and dt are what its run.json says; scene: its
    physics' scene record (spec and packing), where a test needs the clusters' sizes; k_start: a cluster
    run's first <k>, which falls to 2 as exp(-gamma)."""
    material = params.load_material()
    rate = 10.0 ** log_rate
    pyy = pressure_factor * P
    inertial = rate * material.inertial_time(pyy)
    rng = np.random.default_rng([seed, int(-100 * log_rate)])
    gamma = np.linspace(0.0, gamma_max, ROWS)
    mu = (MU_MIN + mu_offset + B * inertial) * (1 + drift * gamma / gamma_max) * (1 + noise * rng.standard_normal(ROWS))
    phi = (PHI_MAX - A * inertial) * (1 + 0.1 * noise * rng.standard_normal(ROWS))
    columns = {name: np.zeros(ROWS) for name in TIMESERIES_COLUMNS + PRESSURE_COLUMNS}
    columns.update(step=np.arange(ROWS), gamma=gamma, time=gamma / rate, Pxx=pyy * np.ones(ROWS),
                   Pyy=pyy * np.ones(ROWS), Pxy=-mu * pyy, fragments=1500 * np.ones(ROWS),
                   mean_fragment_size=np.ones(ROWS), largest_fragment=np.ones(ROWS), mu=mu, phi=phi,
                   inertial_number=rate * material.inertial_time(P) * np.ones(ROWS))
    if variant != "plain_disks":  # clusters breaking: <k> from k_start down to 2 over the run
        columns["mean_fragment_size"] = 2.0 + (k_start - 2.0) * np.exp(-gamma)
    folder = study / f"demo_rate{log_rate:g}_seed{seed:02d}_{variant}_dt{dt:g}_p0.001_{Path(material_file).stem}_affine"
    files = RunFolder(folder)
    folder.mkdir(parents=True)
    lines = [",".join(columns)] + [",".join(repr(float(columns[c][i])) for c in columns) for i in range(ROWS)]
    files.timeseries.write_text("\n".join(lines) + "\n")
    values = {k: v for k, v in material.as_dict().items() if k != "source"}
    files.run_json.write_text(json.dumps({
        "config": {"scene": f"scenes/demo_seed{seed:02d}.npz", "shear_rate": rate, "gamma_max": gamma_max,
                   "output": str(folder), "seed": seed, "material": material_file, "variant": variant,
                   "dt": dt, "start": "affine", "record_interval": gamma_max / (ROWS - 1), "snapshot_strains": [],
                   "pressure": P},
        "physics": {"material": values, **({} if scene is None else {"scene": scene})}, "seed": seed, "status": "finished", "steps_total": ROWS - 1,
        "steps_done": ROWS - 1, "gamma_reached": gamma_max, "wall_time_s": 1.0,
        **({} if consolidation is None else {"consolidation": consolidation})}))
    return folder


@pytest.fixture
def anchor(tmp_path):
    study = tmp_path / pressure.ANCHOR
    for log_rate in LOG_RATES:
        for seed in range(5):
            write_run(study, log_rate, seed)
    return study


def test_the_fit_gives_back_the_known_lines_and_every_cell_is_steady_and_held(anchor):
    """1 % row noise over 100 rows of the window and 5 seeds: the cell means are good to ~0.1 %, so the
    fitted constants must come back within 0.005 (intercepts) and 0.05 (slopes); the I of a cell is the
    rate times t_i at the pressure carried, exactly."""
    data = pressure.measure(anchor)
    assert [c["log_rate"] for c in data["cells"]] == list(LOG_RATES)
    t_i = params.load_material().inertial_time(P)
    for c in data["cells"]:
        assert math.isclose(c["I"]["mean"], 10.0 ** c["log_rate"] * t_i, rel_tol=1e-12)
        assert c["steady"] is True and c["held"] is True and c["runs"] == 5
    fit_mu, fit_phi = data["fits"]["mu"]["all"], data["fits"]["phi"]["all"]
    assert abs(fit_mu["c0"] - MU_MIN) < 0.005 and abs(fit_mu["c1"] - B) < 0.05
    assert abs(fit_phi["c0"] - PHI_MAX) < 0.005 and abs(-fit_phi["c1"] - A) < 0.05
    ranged = data["fits"]["mu"]["published_range"]
    assert 1e-2 <= ranged["I_range"][0] and ranged["I_range"][1] <= 0.2 and ranged["cells"] == 4


def test_a_drifting_window_is_not_steady_and_a_missed_pressure_is_not_held(tmp_path):
    """mu rising by 20 % over the run to gamma 5: the window's halves (gamma 2.5-3.75, 3.75-5) differ by 5 % of
    mu, beyond the 2 % the study lets pass and the seeds' t interval (~0.5 %); <Pyy> 10 % below P is beyond
    the 5 % the report calls held."""
    study = tmp_path / pressure.ANCHOR
    for seed in range(5):
        write_run(study, -3.0, seed, drift=0.2)
        write_run(study, -2.5, seed, pressure_factor=0.9)
    cells = {c["log_rate"]: c for c in pressure.measure(study)["cells"]}
    assert cells[-3.0]["steady"] is False and cells[-3.0]["held"] is True
    assert cells[-2.5]["steady"] is True and cells[-2.5]["held"] is False


def test_the_report_and_the_chart_are_written(anchor, tmp_path):
    figures, report = tmp_path / "figures", tmp_path / "pressure.md"
    assert pressure.main([str(anchor), "--figures", str(figures), "--output", str(report)]) == 0
    text = report.read_text()
    assert "da_cruz_2005_mu0.4" in text and "gdr_midi_2004_plane_shear" in text and "both move the way" in text
    written = figure.main(["--figures", str(figures)])
    assert any(str(p).endswith(".png") for p in written)


def test_no_anchor_folder_is_one_clear_message(tmp_path):
    with pytest.raises(SystemExit, match="no pressure_anchor folder"):
        pressure.main([str(tmp_path / "elsewhere")])


def test_an_arm_that_shifts_mu_is_found_and_one_that_does_not_is_not(anchor, tmp_path):
    """Two arms at the anchor's cells 10^-3 and 10^-2.5, three seeds: a material whose mu is 0.03 higher
    at every I, and dt 0.05 with nothing changed. The first's cells and its two-cell mu_min are 0.03
    above the anchor's (within 3 combined SE), the second's within 3 SE of them; the report says which
    moved."""
    arms = tmp_path / pressure.ARMS
    for log_rate in (-3.0, -2.5):
        for seed in range(3):
            write_run(arms, log_rate, seed, mu_offset=0.03, material_file="materials/anchor_mu04.toml")
            write_run(arms, log_rate, seed, dt=0.05)
    data = pressure.measure(anchor, arms)
    found = {arm["arm"]: arm for arm in data["arms"]["arms"]}
    assert set(found) == {"material anchor_mu04", "dt 0.05"}
    shifted, same = found["material anchor_mu04"], found["dt 0.05"]
    for row in shifted["rows"]:
        assert abs(row["dmu"]["mean"] - 0.03) <= 3 * row["dmu"]["se"], row["dmu"]
    change = pressure.difference(shifted["mu_min"], shifted["anchor_mu_min"])
    assert abs(change["mean"] - 0.03) <= 3 * change["se"], change
    for row in same["rows"]:
        assert abs(row["dmu"]["mean"]) <= 3 * row["dmu"]["se"], row["dmu"]
    text = pressure.report_text(data, tmp_path, tmp_path / "pressure.md")
    verdicts = [line for line in text.splitlines() if line.startswith("- ")]
    assert any(line.startswith("- material anchor_mu04:") and "moves it by" in line for line in verdicts), verdicts
    assert any(line.startswith("- dt 0.05:") and "no change beyond" in line for line in verdicts), verdicts


CONSOLIDATED = {"bonds_before": 2736, "bonds_after": 2052, "strain_yy": -0.2, "phi": 0.8, "time": 2e4}


@pytest.mark.parametrize("offset, expected", [(0.004, "agrees"), (0.1, "disagrees")])
def test_the_crushed_system_against_the_plain_disks_gets_its_verdict(tmp_path, offset, expected):
    """Crushable runs (frictvisco) beside plain disks at the same P and two rates, four seeds: mu 0.004
    above the plain disks' (within 10 % of mu ~0.25, its interval too) agrees; 0.1 above disagrees. The
    consolidation's bonds lost (25 %) and <k>/<k>(0) along the strain are read from the runs."""
    study = tmp_path / pressure.CRUSHABLE_STUDY
    for log_rate in (-3.0, -2.0):
        for seed in range(4):
            write_run(study, log_rate, seed, consolidation=dict(CONSOLIDATED, bonds_before=0, bonds_after=0))
            write_run(study, log_rate, seed, mu_offset=offset, variant=pressure.CRUSHABLE, consolidation=CONSOLIDATED)
    data = pressure.measure_crushable(study)
    assert [v["verdict"] for v in data["verdicts"]] == [expected, expected]
    crushed = [c for c in data["cells"] if c["variant"] == pressure.CRUSHABLE]
    assert all(c["consolidation"]["bonds_lost"]["mean"] == pytest.approx(0.25) for c in crushed)
    assert all(c["consolidation"]["bonds_lost"] is None for c in data["cells"] if c["variant"] == pressure.PLAIN)
    assert crushed[0]["along"]["5"]["k_ratio"]["mean"] == pytest.approx((2 + 373 * math.exp(-5)) / 375, rel=1e-3)
    text = "\n".join(pressure.crushable_text({"crushable": data}, tmp_path, tmp_path / "pressure.md"))
    assert "## Crushable clusters at constant pressure" in text and expected in text
    curve = crushed[0]["curves"]
    assert len(curve["gamma"]) == len(curve["k_ratio"]) >= 40 and curve["k_ratio"][0] > curve["k_ratio"][-1]
    figure.draw_crushable({"crushable": data}, tmp_path)
    assert (tmp_path / "pressure_crushable.png").is_file()


def test_k_at_constant_pressure_is_set_beside_constant_volume_over_the_scene_s_k(tmp_path):
    """Crushable runs at constant pressure whose consolidation left <k> at 20 (of the scene's 375), beside
    constant-volume runs on the same scenes, rate and dt (<k> from 375): both read over the constant-volume
    run's first row, (2 + 18 e^-gamma) / 375 against (2 + 373 e^-gamma) / 375, paired by scene; a run at
    another dt has no pair, so its cell has no such reading."""
    study, volume = tmp_path / pressure.CRUSHABLE_STUDY, tmp_path / pressure.VOLUME_STUDY
    for seed in range(3):
        write_run(study, -3.0, seed, variant=pressure.CRUSHABLE, consolidation=CONSOLIDATED, k_start=20.0)
        write_run(study, -2.0, seed, variant=pressure.CRUSHABLE, consolidation=CONSOLIDATED, dt=0.05)
        write_run(volume, -3.0, seed, variant=pressure.CRUSHABLE)
        write_run(volume, -2.0, seed, variant=pressure.CRUSHABLE)
    data = pressure.measure_crushable(study, volume_dir=volume)
    by_rate = {c["log_rate"]: c["constant_volume"] for c in data["cells"]}
    assert by_rate[-2.0] is None
    cv = by_rate[-3.0]
    assert cv["seeds"] == [0, 1, 2] and cv["scene_k"]["mean"] == pytest.approx(375.0)
    assert list(cv["rows"]) == ["0", "0.1", "0.5", "1", "5"]
    for strain, row in cv["rows"].items():
        g = float(strain)
        assert row["pressure"]["mean"] == pytest.approx((2 + 18 * math.exp(-g)) / 375, rel=1e-3)
        assert row["volume"]["mean"] == pytest.approx((2 + 373 * math.exp(-g)) / 375, rel=1e-3)
        assert row["difference"]["mean"] == pytest.approx(row["pressure"]["mean"] - row["volume"]["mean"], rel=1e-9)
    text = "\n".join(pressure.crushable_text({"crushable": data}, tmp_path, tmp_path / "pressure.md"))
    assert "against constant volume" in text and f"study {pressure.VOLUME_STUDY}" in text


LITE = {"spec": {"n_small": 6, "N_small": 500, "n_large": 6, "N_large": 1000},
        "packing": {"cluster": {"packing_fraction": 0.8}}}


def test_the_uncrushable_clusters_are_set_beside_the_cells_at_their_i_with_their_own_grain_scale(tmp_path):
    """Unbreakable clusters at 10^-3 with mu 1.0 above the line, beside crushable (+0.004) and plain cells at
    10^-3 and 10^-2: compared with the two at their I only, mu differences 1.0 - 0.004 and 1.0; I_D is I
    times the mean cluster diameter (500 and 1000 disks at phi_c 0.8) over d_mean, times sqrt(phi_c)."""
    study = tmp_path / pressure.CRUSHABLE_STUDY
    for log_rate in (-3.0, -2.0):
        for seed in range(3):
            write_run(study, log_rate, seed)
            write_run(study, log_rate, seed, mu_offset=0.004, variant=pressure.CRUSHABLE, consolidation=CONSOLIDATED)
    for seed in range(3):
        write_run(study, -3.0, seed, mu_offset=1.0, variant=pressure.UNCRUSHABLE, scene=LITE, noise=0.0)
    data = pressure.measure_crushable(study)
    rows = data["uncrushable"]
    assert sorted(r["against"]["variant"] for r in rows) == [pressure.CRUSHABLE, pressure.PLAIN]
    assert all(r["against"]["log_rate"] == -3.0 for r in rows)
    diff = {r["against"]["variant"]: r["mu_diff"]["mean"] for r in rows}
    assert diff[pressure.PLAIN] == pytest.approx(1.0, abs=0.01) and diff[pressure.CRUSHABLE] == pytest.approx(0.996, abs=0.01)
    material = params.load_material()
    d = [math.sqrt(n * material.mean_disk_area / 0.8 / (math.pi / 4)) for n in (500, 1000)]
    scale = np.mean(d) / (0.5 * (material.diameter_small + material.diameter_large)) * math.sqrt(0.8)
    assert rows[0]["I_D"] == pytest.approx(rows[0]["I"]["mean"] * scale, rel=1e-12) and 20 < scale < 40
    text = "\n".join(pressure.crushable_text({"crushable": data}, tmp_path, tmp_path / "pressure.md"))
    assert "The uncrushable limit" in text and "| I_D |" in text


def test_the_plain_disks_of_the_clusters_scenes_are_set_against_the_anchors_lines(anchor, tmp_path):
    """Plain disks on the crushable study's cells with mu 0.02 above the anchor's known line: read against the
    line fitted to the anchor at their I, mu - line is 0.02 (to the noise) and phi - line 0; the line's
    error at I comes from its constants' covariance (at I = 0 it is the intercept's)."""
    study = tmp_path / pressure.CRUSHABLE_STUDY
    for seed in range(4):
        write_run(study, -3.0, seed, mu_offset=0.02, consolidation=dict(CONSOLIDATED, bonds_before=0, bonds_after=0))
    data = pressure.measure(anchor, None, study)
    [row] = data["against_anchor"]
    assert row["dmu"]["mean"] == pytest.approx(0.02, abs=0.003) and row["dphi"]["mean"] == pytest.approx(0.0, abs=0.002)
    assert row["inside"] and row["stiffness"] == pytest.approx(1.0 / P)
    fit = data["fits"]["mu"]["all"]
    assert pressure.line_at(fit, 0.0)["se"] == pytest.approx(fit["se0"], rel=1e-12)
    text = "\n".join(pressure.crushable_text(data, tmp_path, tmp_path / "pressure.md"))
    assert "against the anchor's lines" in text and "| mu - line |" in text
