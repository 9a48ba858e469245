"""Shear at constant pressure (run key pressure > 0, yade_scripts/lib/run/pressure_servo.py): the servo
holds P, its work closes the energy balance, kill -9 and exact resume repeat the time series byte for
byte, a constant-volume run keeps its identity, bad input is refused (exit 2) and a pressure the servo
cannot hold stops the run (exit 3).

Scene: four hand-built lattice clusters (2 x 2, radius 6 d, 436 disks) on a pitch of 11.9 d, loose (no
contact between clusters); P = 1e-3 kn, gamma_dot* = 1e-3, the default servo (servo_response 0.1:
tau = 4.3 t0, an update every step). The servo closes the gaps at its clamp (velGrad[1][1] = -gamma_dot),
the clusters touch at gamma ~ 0.06, and Pyy settles by gamma ~ 0.1.
"""
import json
import math

import numpy as np
import pytest

from materials import params
from postproc import runs
from postproc.base.runfolder import PRESSURE_COLUMNS, PRESSURE_SNAPSHOT_KEYS, SNAPSHOT_KEYS, TIMESERIES_COLUMNS
from yade_scripts.lib.run import run_config
from yade_scripts.lib.scene import hand_built_scenes

from shear_processes import kill_after_a_checkpoint, shear_lines, yade_run

pytestmark = [pytest.mark.yade]

PRESSURE = 1e-3
RUN = dict(shear_rate=1e-3, pressure=PRESSURE, start="rigid_clusters", snapshot_strains=[0.0])


def write_run(tmp_path, name, scene_path, **keys):
    keys = dict({"scene": str(scene_path), "output": str(tmp_path / name)}, **keys)
    path = tmp_path / f"{name}.toml"
    path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items()))
    return path


@pytest.fixture(scope="module")
def lattice(tmp_path_factory, material):
    path = tmp_path_factory.mktemp("scenes") / "lattice.npz"
    hand_built_scenes.lattice_cluster_scene(path, material, 2, 6.0, 11.9)
    return path


@pytest.mark.parametrize("keys, message", [
    ({"pressure": -1e-3}, "'pressure' = -0.001 must be a positive number (kn), or 0 for constant volume"),
    ({"pressure": "high"}, "'pressure' = 'high' must be a positive number"),
    ({"servo_response": 0.5}, "'servo_response' = 0.5 is a key of constant-pressure runs only"),
    ({"pressure": PRESSURE, "servo_response": 0.0}, "'servo_response' = 0.0 must be a positive number"),
    ({"pressure": PRESSURE, "servo_response": -1.0}, "'servo_response' = -1.0 must be a positive number"),
    # t_i = 1.2 sqrt((4 / pi) / 1e-3) = 42.8 t0: 1e-3 t_i is below dt = 0.1
    ({"pressure": PRESSURE, "servo_response": 1e-3}, "not longer than the servo's update interval"),
    ({"pressure": PRESSURE, "servo_every": 0}, "'servo_every' = 0 must be an integer >= 1"),
    ({"pressure": PRESSURE, "max_height_ratio": 0.5}, "'max_height_ratio' = 0.5 must be > 1"),
    ({"consolidation_rate": 1e-4}, "'consolidation_rate' = 0.0001 is a key of constant-pressure runs only"),
    ({"pressure": PRESSURE, "consolidation_rate": -1e-4}, "'consolidation_rate' = -0.0001 must be a positive strain"),
    ({"pressure": PRESSURE, "consolidation_hold": 5.0}, "'consolidation_hold' = 5.0 is a key of consolidated runs only"),
    ({"pressure": PRESSURE, "consolidation_rate": 1e-4, "start": "affine", "consolidation_hold": 0.5},
     "'consolidation_hold' = 0.5 must be a number >= 1"),
    ({"pressure": PRESSURE, "consolidation_rate": 1e-4, "start": "affine", "consolidation_tolerance": 1.5},
     "'consolidation_tolerance' = 1.5 must be a number in (0, 1)"),
    ({"pressure": PRESSURE, "consolidation_rate": 1e-4, "start": "affine", "consolidation_test": "median"},
     "'consolidation_test' = 'median' must be one of each, mean"),
    ({"pressure": PRESSURE, "consolidation_test": "mean"}, "'consolidation_test' = 'mean' is a key of consolidated runs only"),
    ({"pressure": PRESSURE, "consolidation_rate": 1e-4, "start": "rigid_clusters"},
     "'start' = 'rigid_clusters' cannot follow a consolidation"),
])
def test_bad_pressure_input_is_one_line_naming_file_and_key(tmp_path, lattice, keys, message):
    path = write_run(tmp_path, "bad", lattice, shear_rate=1e-3, gamma_max=0.1, **keys)
    with pytest.raises(params.ParameterError) as error:
        run_config.load_run_config(path)
    text = str(error.value)
    assert message in text and str(path) in text and "\n" not in text, text
    assert not (tmp_path / "bad").exists()


def test_bad_pressure_exits_2_before_anything_runs(tmp_path, lattice):
    path = write_run(tmp_path, "bad", lattice, shear_rate=1e-3, gamma_max=0.1, pressure=-1.0)
    process = yade_run(path)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 2
    assert shear_lines(err) == [
        f"shear: {path}: key 'pressure' = -1.0 must be a positive number (kn), or 0 for constant volume"]
    assert not (tmp_path / "bad").exists()


def test_constant_volume_keeps_its_identity_and_records_no_pressure_key(tmp_path, lattice):
    """A constant-volume run's physics (hence its identity hash and sweep folder name) and run.json
    config hold no pressure key; a constant-pressure run's identity holds its servo keys."""
    volume = run_config.load_run_config(write_run(tmp_path, "v", lattice, shear_rate=1e-3, gamma_max=0.1))
    pressure = run_config.load_run_config(write_run(tmp_path, "p", lattice, shear_rate=1e-3, gamma_max=0.1,
                                                    pressure=PRESSURE))
    assert set(run_config.physics_of(volume)["run"]) == set(run_config.IDENTITY_KEYS)
    assert not set(run_config.PRESSURE_KEYS) & set(volume.as_dict())
    assert set(run_config.physics_of(pressure)["run"]) == set(run_config.IDENTITY_KEYS) | set(run_config.PRESSURE_IDENTITY_KEYS)
    assert run_config.identity_hash(run_config.physics_of(volume)) != run_config.identity_hash(run_config.physics_of(pressure))


def test_a_consolidation_is_in_the_identity_only_when_asked_for(tmp_path, lattice):
    """consolidation_rate = 0 (the default): the constant-pressure run of before, no consolidation key in
    its run.json config or identity; > 0: its keys in both (consolidation_test where it is not the test of
before it), another identity."""
    plain = run_config.load_run_config(write_run(tmp_path, "p", lattice, shear_rate=1e-3, gamma_max=0.1,
                                                 pressure=PRESSURE))
    consolidated = run_config.load_run_config(write_run(tmp_path, "c", lattice, shear_rate=1e-3, gamma_max=0.1,
                                                        pressure=PRESSURE, start="affine", consolidation_rate=1e-4))
    assert not set(run_config.CONSOLIDATION_KEYS) & set(plain.as_dict())
    assert not set(run_config.CONSOLIDATION_KEYS) & set(run_config.physics_of(plain)["run"])
    recorded = set(run_config.CONSOLIDATION_KEYS) - set(run_config.RUN_KEYS_BEFORE)
    assert recorded <= set(consolidated.as_dict())
    assert recorded <= set(run_config.physics_of(consolidated)["run"])
    assert run_config.identity_hash(run_config.physics_of(plain)) != \
        run_config.identity_hash(run_config.physics_of(consolidated))


def test_the_consolidation_test_enters_the_identity_only_when_it_is_not_the_test_of_before(tmp_path, lattice):
    """consolidation_test "each" (every row of the hold within the tolerance: the only test before the key)
    written or not: the same run.json config and identity, so that the consolidated runs made before the
    key keep their folders; "mean": recorded, and another identity."""
    keys = dict(shear_rate=1e-3, gamma_max=0.1, pressure=PRESSURE, start="affine", consolidation_rate=1e-4)
    before, each, mean = (run_config.load_run_config(write_run(tmp_path, name, lattice, **dict(keys, **extra)))
                          for name, extra in (("b", {}), ("e", {"consolidation_test": "each"}),
                                              ("m", {"consolidation_test": "mean"})))
    assert "consolidation_test" not in before.as_dict() and "consolidation_test" not in each.as_dict()
    assert {k: v for k, v in each.as_dict().items() if k != "output"} == \
        {k: v for k, v in before.as_dict().items() if k != "output"}
    assert run_config.physics_of(each) == run_config.physics_of(before)
    assert mean.as_dict()["consolidation_test"] == "mean" and run_config.physics_of(mean)["run"]["consolidation_test"] == "mean"
    assert run_config.identity_hash(run_config.physics_of(mean)) != run_config.identity_hash(run_config.physics_of(before))


CONSOLIDATED = dict(RUN, start="affine", consolidation_rate=1e-4)


@pytest.fixture(scope="module")
def consolidated(tmp_path_factory, lattice):
    tmp = tmp_path_factory.mktemp("consolidated")
    return run_in_process(write_run(tmp, "consolidated", lattice, gamma_max=0.1, **CONSOLIDATED))


def test_a_consolidation_closes_the_cell_at_its_clamp_holds_p_and_the_shear_starts_from_it(consolidated):
    """consolidation_rate 1e-4: the servo closes the loose lattice with no shear, never faster than the
    clamp; the last consolidation_hold rows (one per t_i = 42.8 t0) are within consolidation_tolerance of P
    (that ends it); clusters 12 d across then meet at ~1e-4 x 12 d = 1.2e-3 d/t0, below the 2e-3 d/t0
    below which an impact breaks no bond (reports/impact.md), and no bond breaks (measured: 0 of 1152).
    The time series starts there: gamma and time 0, the consolidated height and Pyy within tolerance."""
    record = consolidated.info["consolidation"]
    rows = np.array(record["rows"])
    columns = record["columns"]
    pyy, height, rate = (rows[:, columns.index(c)] for c in ("Pyy", "height", "strain_rate_yy"))
    assert np.all(np.abs(rate) <= CONSOLIDATED["consolidation_rate"] * (1 + 1e-12))
    config = consolidated.info["config"]
    hold, tolerance = math.ceil(config["consolidation_hold"]), config["consolidation_tolerance"]
    assert np.all(np.abs(pyy[-hold:] - PRESSURE) <= tolerance * PRESSURE), pyy[-hold:]
    assert abs(pyy[-hold - 1] - PRESSURE) > tolerance * PRESSURE, "it must end once it has held, not later"
    start = consolidated.info["scene_info"]["L"]  # the scene's square cell
    assert height[-1] < height[0] < start and record["strain_yy"] == pytest.approx(math.log(height[-1] / start))
    assert record["bonds_after"] == record["bonds_before"] == 1152
    series = consolidated.timeseries
    assert series.gamma.iloc[0] == 0.0 and series.time.iloc[0] == 0.0
    assert series.height.iloc[0] == pytest.approx(height[-1], rel=1e-6)
    assert abs(series.Pyy.iloc[0] - PRESSURE) <= tolerance * PRESSURE


def test_a_consolidation_that_never_holds_stops_the_run_with_exit_3(tmp_path, lattice):
    """consolidation_tolerance 1e-6 of P is never held: after 1 / consolidation_rate + the hold (100 + 428 t0
    at 1e-2) the run stops with the reason (exit 3), before any record: its folder holds no run.json and
    no rows, so the next start is a new run."""
    path = write_run(tmp_path, "never", lattice, gamma_max=0.1, consolidation_tolerance=1e-6,
                     **dict(CONSOLIDATED, consolidation_rate=1e-2))
    process = yade_run(path)
    _, err = process.communicate(timeout=300)
    assert process.returncode == 3, err
    lines = shear_lines(err)
    assert len(lines) == 1 and "consolidation failed: not consolidated after" in lines[0], lines
    assert not (tmp_path / "never" / "run.json").exists() and not (tmp_path / "never" / "timeseries.csv").exists()


# Below the lattice's own row-to-row swing of Pyy (measured: 2e-4 to 1.8e-3 of P in the first rows held),
# so that the two tests part.
TIGHT = 3e-4


def test_a_mean_consolidation_holds_the_hold_s_mean_where_each_row_would_not_be_held_yet(tmp_path, lattice):
    """At consolidation_tolerance TIGHT, "mean" ends the consolidation once the last consolidation_hold rows
    average within it although some row among them lies outside (measured: 20 rows, the window's rows
    0.9982-1.0008 P, mean 0.99996 P); "each" goes on until every one of the last rows is within (26 rows).
    The rows before the cell closes (Pyy 0.01-0.14 P) keep a mean window off P: a hold cannot start
    while the clusters still come together."""
    keys = dict(CONSOLIDATED, gamma_max=0.01, consolidation_tolerance=TIGHT)
    ends = {}
    for test in run_config.CONSOLIDATION_TESTS:
        run = run_in_process(write_run(tmp_path, test, lattice, consolidation_test=test, **keys))
        record = run.info["consolidation"]
        pyy = np.array(record["rows"])[:, record["columns"].index("Pyy")]
        window = pyy[-int(run.info["config"]["consolidation_hold"]):]
        ends[test] = len(pyy)
        assert abs(window.mean() - PRESSURE) <= TIGHT * PRESSURE
        outside = np.abs(window - PRESSURE) > TIGHT * PRESSURE
        assert outside.any() if test == "mean" else not outside.any(), (test, window / PRESSURE)
        assert np.all(pyy[:2] < 0.5 * PRESSURE)
    assert ends["mean"] < ends["each"], ends


def test_a_constant_pressure_run_passes_its_energy_check_and_records_its_columns(tmp_path, lattice):
    """300 steps of energy check (run_defaults' energy_check_steps) at max_energy_gain 0.05 with the
    servo's -Pyy dS work in the balance: the run finishes (a gain beyond it would stop it, exit 3),
    its rows carry the constant-pressure columns and postproc reads them."""
    path = write_run(tmp_path, "run", lattice, shear_rate=1e-3, gamma_max=0.05, pressure=PRESSURE,
                     servo_response=0.1, start="rigid_clusters", snapshot_strains=[0.0, 0.05])
    process = yade_run(path)
    _, err = process.communicate(timeout=300)
    assert process.returncode == 0, err
    run = runs.read_run(tmp_path / "run")
    assert tuple(run.timeseries.columns) == TIMESERIES_COLUMNS + PRESSURE_COLUMNS
    height = run.column("height")
    assert height[-1] < height[0], "the servo must compress the loose lattice towards P"
    assert run.info["config"]["pressure"] == PRESSURE
    # the last snapshot: the cell's height beside the format's keys, every disk inside the width x height frame
    snapshot = run.snapshot(0.05)
    assert set(snapshot) == set(SNAPSHOT_KEYS) | set(PRESSURE_SNAPSHOT_KEYS)
    assert math.isclose(float(snapshot["height"]), height[-1], rel_tol=1e-9)
    x, y = snapshot["positions"].T
    assert x.min() >= 0 and x.max() < float(snapshot["L"]) and y.min() >= 0 and y.max() < float(snapshot["height"])


def run_in_process(path):
    from yade_scripts.lib.run.shear_run import ShearRun, resolved
    config = run_config.load_run_config(path)
    ShearRun(resolved(config)).execute()
    return runs.read_run(config.output_dir)


@pytest.fixture(scope="module")
def held(tmp_path_factory, lattice):
    tmp = tmp_path_factory.mktemp("held")
    return run_in_process(write_run(tmp, "held", lattice, gamma_max=0.5, **RUN))


def test_the_servo_holds_the_mean_pressure_after_its_transient(held):
    """Transient: gamma < 0.2 (the loose start closes by 0.06, then ~30 tau). Window: gamma 0.2-0.5,
    30 rows, 300 t0 = 70 tau. Measured: mean Pyy 0.9955 P (standard error of the rows 0.002 P),
    while the cell keeps compacting (phi 0.65 -> 0.72: the square lattice of clusters rearranges)."""
    rows = held.timeseries
    window = rows[rows.gamma >= 0.2]
    assert len(window) >= 30
    mean = window.Pyy.mean()
    assert abs(mean - PRESSURE) <= 0.05 * PRESSURE, mean
    assert window.phi.iloc[-1] > rows.phi.iloc[0], "the servo must have compressed the loose lattice"
    assert rows.height.iloc[-1] == pytest.approx(held.info["scene_info"]["L"] * rows.phi.iloc[0] / rows.phi.iloc[-1],
                                                 rel=1e-9), "phi must be the disks' area over the cell's"
    # 1e-12: pandas reads the csv's repr floats to within an ulp or two
    inertial = 1e-3 * params.load_material().inertial_time(PRESSURE)
    assert np.allclose(rows.inertial_number, inertial, rtol=1e-12, atol=0)
    loaded = window.Pyy > 0
    assert np.allclose(window.mu[loaded], -window.Pxy[loaded] / window.Pyy[loaded], rtol=1e-12, atol=0)


def test_the_servo_work_closes_the_energy_balance(tmp_path, lattice):
    """The energy check of shear_run (EnergyBalance) over the first 3000 steps (to gamma 0.3, through the
    clusters' first contacts): with the servo's -Pyy dS work the gain stays below 0.01 (measured 0.0060;
    the run's own limit max_energy_gain is 0.05); the shear's work alone on the start's area (the
    constant-volume check) misses the compression's work: its gain reaches 3.6 (measured)."""
    from yade_scripts.lib.run.energy_balance import EnergyBalance
    from yade_scripts.lib.run.shear_run import ShearRun, resolved
    config = run_config.load_run_config(write_run(tmp_path, "energy", lattice, gamma_max=0.3, **RUN))
    run = ShearRun(resolved(config))
    run.out.mkdir()
    run.build()
    servo = run.energy_check
    blind = EnergyBalance(config.shear_rate, servo.power_per_stress / -config.shear_rate, config.dt, servo.floor)
    gains, blind_gains = [], []
    for _ in range(3000):
        run.steps(1)
        gains.append(servo.step())
        blind_gains.append(blind.step())
    print(f"energy gain with the servo's work {max(gains):.4g}, without {max(blind_gains):.4g}")
    assert max(gains) < 0.01, max(gains)
    assert max(blind_gains) > 0.5, max(blind_gains)


@pytest.mark.parametrize("start", [RUN, CONSOLIDATED], ids=["closed_while_sheared", "consolidated"])
def test_kill_9_and_exact_resume_repeat_the_constant_pressure_timeseries(tmp_path, lattice, start):
    """exact_resume: killed with SIGKILL after a checkpoint (sync every 200 steps), started again: the
    time series is byte-identical to the uninterrupted run's (the servo's integral and stiffnesses are in
    checkpoint.json, the rest in the scene; a consolidated run's first checkpoint comes after its
    consolidation). Then extended to gamma 0.45: it goes on from its final checkpoint and still holds P."""
    keys = dict(start, gamma_max=0.4, exact_resume=True, sync_steps=200, checkpoint_interval_s=1e-6)
    done = yade_run(write_run(tmp_path, "reference", lattice, **keys))
    _, err = done.communicate(timeout=300)
    assert done.returncode == 0, err
    path = write_run(tmp_path, "killed", lattice, **keys)
    out = tmp_path / "killed"
    rows_at_kill = kill_after_a_checkpoint(yade_run(path), out)
    assert rows_at_kill < 2 + 40, "the run must be killed before it ends"
    assert "integral" in json.loads((out / "checkpoint.json").read_text())["servo"]
    resumed = yade_run(path)
    _, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0 and "resuming at gamma" in err, err
    assert (out / "timeseries.csv").read_bytes() == (tmp_path / "reference" / "timeseries.csv").read_bytes()
    assert json.loads((out / "run.json").read_text()).get("consolidation") == \
        json.loads((tmp_path / "reference" / "run.json").read_text()).get("consolidation")
    # a finished constant-pressure run extends from its final checkpoint, the servo's state with it
    extended = yade_run(write_run(tmp_path, "killed", lattice, **dict(keys, gamma_max=0.45)))
    _, err = extended.communicate(timeout=300)
    assert extended.returncode == 0 and "extending at gamma" in err, err
    rows = runs.read_run(out).timeseries
    assert rows.gamma.iloc[-1] == pytest.approx(0.45) and len(rows) == 46
    assert abs(rows.Pyy.iloc[-5:].mean() - PRESSURE) <= 0.05 * PRESSURE


def test_a_pressure_the_servo_cannot_hold_stops_the_run_with_exit_3(tmp_path, material):
    """Clusters on a pitch of 11.2 d overlap by ~0.2 d (their rows of disks reach 5.7 d up and down): Pyy >> P pushes the cell open, past
    max_height_ratio = 1.002 of its start; the run stops (exit 3) with the reason, its rows kept."""
    scene = tmp_path / "tight.npz"
    hand_built_scenes.lattice_cluster_scene(scene, material, 2, 6.0, 11.2)
    path = write_run(tmp_path, "tight", scene, gamma_max=0.2, max_height_ratio=1.002, energy_check_steps=0, **RUN)
    process = yade_run(path)
    _, err = process.communicate(timeout=300)
    assert process.returncode == 3, err
    lines = shear_lines(err)
    assert len(lines) == 1 and "constant pressure failed" in lines[0] and "max_height_ratio" in lines[0], lines
    info = json.loads((tmp_path / "tight" / "run.json").read_text())
    assert info["status"].startswith("failed: constant pressure failed")
    assert not math.isnan(runs.read_run(tmp_path / "tight").column("height")[0])


def test_the_height_and_the_snapshot_frame_survive_yades_flip_of_a_flat_cell():
    """A cell flatter than 0.866 of its width, sheared by half its width: YADE's flipCell flips the first
    column (H0 -= H1), which leaves hSize[1][1] as it was but no longer the height of a cell whose first
    column is not horizontal; the servo's height is area / width then (measured: a demo run at P = 2.5e-3
    compacted to h = 41 d of 52.2 read a height of 0 after a later flip and stopped, exit 3)."""
    from yade import Omega
    from yade.minieigenHP import Matrix3
    from yade_scripts.lib.run import cell, shear_state
    O = Omega()
    O.reset()
    O.periodic = True
    width, height = 52.2, 41.0
    O.cell.hSize = Matrix3(width, 31.6, 0, 0, height, 0, 0, 0, 10)
    assert cell.cell_height(width) == height
    flip = O.cell.flipCell()
    assert flip[1, 0] == -1 and O.cell.hSize[1, 0] != 0, "YADE flipped the first column, as measured"
    assert math.isclose(cell.cell_height(width), height, rel_tol=1e-12)
    assert math.isclose(cell.cell_area(), width * height, rel_tol=1e-12)
    # the snapshots' frame: the image one height up is the unflipped second column, (31.6, 41)
    frame = shear_state.lees_edwards_frame(width)
    assert math.isclose(frame[0], height, rel_tol=1e-12) and math.isclose(frame[1] % width, 31.6, rel_tol=1e-12)
    # the basis (-H0, -H1) that later flips may leave: hSize[1][1] = -height, the same lattice
    O.cell.hSize = Matrix3(-width, -31.6, 0, 0, -height, 0, 0, 0, 10)
    assert math.isclose(cell.cell_height(width), height, rel_tol=1e-12)
    frame = shear_state.lees_edwards_frame(width)
    assert math.isclose(frame[0], height, rel_tol=1e-12) and math.isclose(frame[1] % width, 31.6, rel_tol=1e-12)
    O.reset()
