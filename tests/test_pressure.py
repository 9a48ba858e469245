"""Shear at constant pressure (run key pressure > 0, yade_scripts/lib/run/pressure_servo.py): bad input,
the identity of constant-volume runs left as it was, a short real run through the servo and its energy check.

Scene: four hand-built lattice clusters (2 x 2, radius 6 d) on a pitch of 11.9 d, at P = 1e-3 kn,
gamma_dot* = 1e-3, servo_response 0.1 (tau = 4.3 t0).
"""
import json

import pytest

from materials import params
from postproc import runs
from postproc.base.runfolder import PRESSURE_COLUMNS, TIMESERIES_COLUMNS
from yade_scripts.lib.run import run_config
from yade_scripts.lib.scene import hand_built_scenes

from shear_processes import yade_run

pytestmark = [pytest.mark.yade]

PRESSURE = 1e-3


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
    assert [line for line in err.splitlines() if line.startswith("shear:")] == [
        f"shear: {path}: key 'pressure' = -1.0 must be a positive number (kn), or 0 for constant volume"]
    assert not (tmp_path / "bad").exists()


def test_constant_volume_keeps_its_identity_and_records_no_pressure_key(tmp_path, lattice):
    """A constant-volume run's physics (hence its identity hash and sweep folder name) and run.json
    config hold no pressure key; a constant-pressure run's identity holds its servo keys."""
    volume = run_config.load_run_config(write_run(tmp_path, "v", lattice, shear_rate=1e-3, gamma_max=0.1))
    pressure = run_config.load_run_config(write_run(tmp_path, "p", lattice, shear_rate=1e-3, gamma_max=0.1,
                                                    pressure=PRESSURE))
    assert set(volume.physics()["run"]) == set(run_config.IDENTITY_KEYS)
    assert not set(run_config.PRESSURE_KEYS) & set(volume.as_dict())
    assert set(pressure.physics()["run"]) == set(run_config.IDENTITY_KEYS) | set(run_config.PRESSURE_IDENTITY_KEYS)
    assert run_config.identity_hash(volume.physics()) != run_config.identity_hash(pressure.physics())


def test_a_constant_pressure_run_passes_its_energy_check_and_records_its_columns(tmp_path, lattice):
    """300 steps of energy check (run_defaults' energy_check_steps) at max_energy_gain 0.05 with the
    servo's -Pyy dS work in the balance: the run finishes (a gain beyond it would stop it, exit 3),
    its rows carry the constant-pressure columns and postproc reads them."""
    path = write_run(tmp_path, "run", lattice, shear_rate=1e-3, gamma_max=0.05, pressure=PRESSURE,
                     servo_response=0.1, start="rigid_clusters", snapshot_strains=[0.0])
    process = yade_run(path)
    _, err = process.communicate(timeout=300)
    assert process.returncode == 0, err
    run = runs.read_run(tmp_path / "run")
    assert tuple(run.timeseries.columns) == TIMESERIES_COLUMNS + PRESSURE_COLUMNS
    height = run.column("height")
    assert height[-1] < height[0], "the servo must compress the loose lattice towards P"
    assert run.info["config"]["pressure"] == PRESSURE
