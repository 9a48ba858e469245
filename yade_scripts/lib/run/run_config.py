"""A shear run's configuration: one TOML file, checked in full before anything runs, and its identity.

Importable without YADE, so that bad input is refused before the engine starts.

A run's identity is everything that changes its results: the run keys of
IDENTITY_KEYS, the material's and the variant's resolved values and the
parameters that made the scene. Its hash names the run folder (sweeps) and is
recorded in run.json, so that a changed default gives a new folder and never
renames, reuses or orphans an old one. gamma_max is not part of it: a run to a
larger strain continues the same trajectory (the folder is extended).
"""
import hashlib
import json
import math
import zipfile
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from materials import params
from postproc.base import paths
from postproc.base.runfolder import RunFolder
from yade_scripts.lib.law.bond_network import bond_network_critical_dt, damped_critical_dt, load_scene_arrays

STARTS = ("affine", "rest", "rigid_clusters")
REQUIRED = ("scene", "shear_rate", "gamma_max", "output")
DEFAULTS_FILE = paths.RUN_DEFAULTS
# Keys that change the trajectory (record_interval too: each record makes the bond list exact).
IDENTITY_KEYS = ("shear_rate", "dt", "start", "record_interval", "seed")
# Shear at constant pressure (yade_scripts/lib/run/pressure_servo.py): pressure > 0 selects it,
# CONSTANT_VOLUME (0) keeps today's constant-volume run. These keys are only a constant-pressure
# run's: a constant-volume run records none of them and its identity holds none, so that its
# run.json, identity hash and folder name are those of the runs made before the keys existed.
CONSTANT_VOLUME = 0.0
PRESSURE_KEYS = ("pressure", "servo_response", "servo_every", "max_height_ratio", "consolidation_rate",
                 "consolidation_hold", "consolidation_tolerance", "consolidation_test")
PRESSURE_IDENTITY_KEYS = ("pressure", "servo_response", "servo_every")
# Consolidation before the shear (yade_scripts/lib/run/consolidation.py): consolidation_rate > 0 selects it.
# Without it (NO_CONSOLIDATION) a constant-pressure run records none of these keys and its identity
# holds none: the runs made before them keep their run.json, identity and folder.
NO_CONSOLIDATION = 0.0
CONSOLIDATION_KEYS = ("consolidation_rate", "consolidation_hold", "consolidation_tolerance", "consolidation_test")
# How the hold is tested (consolidation.py): "each" row of the hold within the tolerance, or the hold's
# "mean" (a few rigid grains, whose Pyy swings by more than the tolerance from one t_i to the next).
# "each" was the only test before the key: a run with it records the key nowhere, so that the
# consolidated runs made before it keep their run.json, identity and folder.
CONSOLIDATION_TESTS = ("each", "mean")
RUN_KEYS_BEFORE = {"consolidation_test": "each"}
# Keys that change neither the physics nor what a run records (exact_resume and sync_steps
# move the reloads and sorted_reloads orders them, which reorders force sums: round-off
# only; sort_trigger moves the collider's re-sorts, not the contacts it finds: round-off
# only too; the limits only stop a
# failing run). A folder recorded with other values holds the same run, and a
# resumed run keeps the folder's values, so that it still repeats its
# uninterrupted self exactly.
BOOKKEEPING_KEYS = ("checkpoint_interval_s", "progress_interval_s", "exact_resume", "sync_steps", "sorted_reloads",
                    "sort_trigger", "max_overlap", "max_kinetic_energy_per_disk", "max_energy_gain",
                    "energy_check_steps", "stability_fraction", "time_step_guard", "max_height_ratio")
# The values of bookkeeping keys added later, for the folders recorded before them.
BEFORE_THE_KEY = {"sorted_reloads": False, "sort_trigger": "absolute", "exact_resume": True}
# The collider's re-sort trigger (contact_law.resolve_sort_trigger): auto, YADE's own
# (absolute), or the plugin's ShearFrameSortTrigger (unsheared).
SORT_TRIGGERS = ("auto", "absolute", "unsheared")
# Keys a finished run may be asked to go beyond: it is extended (resumed), never redone.
EXTENDABLE_KEYS = ("gamma_max", "snapshot_strains")
# Where a folder lives is not what it holds: a run copied into another study's folder
# (two tables with a line of the same identity) is that study's run too.
LOCATION_KEYS = ("output",)
HASH_LENGTH = 8
# Errors numpy raises on a scene file that is not one (random bytes, truncated, wrong arrays).
SCENE_READ_ERRORS = (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile)


# Variant keys that enter the identity only when they differ from their default, so that the runs
# made before the key existed keep their folders: the Python and the compiled dashpot engines give the
# same physics to round-off, but not the same trajectory bit for bit.
IDENTITY_ONLY_IF_NOT_DEFAULT = ("dashpot_engine", "bonds")


# Variant keys that never enter the identity: the variant's dt is only the run's default time
# step, and the run's own dt is in IDENTITY_KEYS; its stability_fraction only the default of the
# run's guard (a bookkeeping key: it refuses a run, it never changes one).
NOT_IDENTITY = ("name", "dt", "stability_fraction")


def _variant_values(variant_dict):
    return {k: v for k, v in variant_dict.items()
            if k not in NOT_IDENTITY and not (k in IDENTITY_ONLY_IF_NOT_DEFAULT and v == params.VARIANT_DEFAULTS[k])}


def _material_values(material_dict):
    return {k: v for k, v in material_dict.items() if k != "source"}


def physics(run_keys, material, variant, scene_metadata):
    """Everything that changes a run's results, as plain data (see the module's note)."""
    run = {key: run_keys[key] for key in IDENTITY_KEYS}
    if is_constant_pressure(run_keys):
        run.update({key: run_keys[key] for key in PRESSURE_IDENTITY_KEYS})
        if is_consolidated(run_keys):
            run.update({key: run_keys[key] for key in CONSOLIDATION_KEYS if not _as_before(key, run_keys)})
    return {
        "run": run,
        "material": _material_values(material.as_dict()),
        "variant": _variant_values(variant.as_dict()),
        "scene": {"spec": scene_metadata.get("spec"), "packing": scene_metadata.get("packing"),
                  "material": _material_values(scene_metadata.get("material", {}))},
    }


def _as_before(key, run_keys):
    """Whether key is one added later that these run keys leave at (or without) its earlier behaviour."""
    return key in RUN_KEYS_BEFORE and run_keys.get(key, RUN_KEYS_BEFORE[key]) == RUN_KEYS_BEFORE[key]


def is_constant_pressure(run_keys):
    """Whether these run keys (a run file's, resolved, or a recorded config) shear at constant pressure."""
    return run_keys.get("pressure", CONSTANT_VOLUME) != CONSTANT_VOLUME


def is_consolidated(run_keys):
    """Whether these run keys consolidate the packing at constant pressure before the shear."""
    return run_keys.get("consolidation_rate", NO_CONSOLIDATION) != NO_CONSOLIDATION


def identity_hash(physics_dict):
    text = json.dumps(physics_dict, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:HASH_LENGTH]


def scene_metadata(path):
    """The parameters a scene file was made from (its metadata), without loading its arrays."""
    try:
        with np.load(path) as data:
            return json.loads(str(data["metadata"]))
    except SCENE_READ_ERRORS + (json.JSONDecodeError,) as error:
        raise params.ParameterError(f"{path}: not a readable scene file ({type(error).__name__}: {error})") from None


@dataclass(frozen=True)
class RunConfig:
    scene: str
    shear_rate: float
    gamma_max: float
    output: str
    seed: int
    material: str
    variant: str
    dt: float
    start: str
    record_interval: float
    snapshot_strains: tuple
    checkpoint_interval_s: float
    exact_resume: bool
    sync_steps: int
    sorted_reloads: bool
    sort_trigger: str
    progress_interval_s: float
    max_overlap: float
    max_kinetic_energy_per_disk: float
    max_energy_gain: float
    energy_check_steps: int
    stability_fraction: float
    time_step_guard: bool
    vtk: bool
    pressure: float
    servo_response: float
    servo_every: int
    max_height_ratio: float
    consolidation_rate: float
    consolidation_hold: float
    consolidation_tolerance: float
    consolidation_test: str

    def as_dict(self):
        """The resolved keys as run.json records them; a constant-volume run without PRESSURE_KEYS,
        an unconsolidated one without CONSOLIDATION_KEYS."""
        data = asdict(self)
        data["snapshot_strains"] = list(self.snapshot_strains)
        unused = PRESSURE_KEYS if not self.constant_pressure else () if self.consolidated else CONSOLIDATION_KEYS
        for key in unused + tuple(k for k in RUN_KEYS_BEFORE if _as_before(k, data)):
            data.pop(key, None)
        return data

    @property
    def consolidated(self):
        return self.constant_pressure and is_consolidated(asdict(self))

    @property
    def constant_pressure(self):
        return is_constant_pressure(asdict(self))

    @property
    def output_dir(self):
        return resolve(self.output)

    @property
    def scene_path(self):
        return resolve(self.scene)

    @property
    def kept_snapshot_strains(self):
        return tuple(g for g in self.snapshot_strains if g <= self.gamma_max + 1e-12)


def physics_of(config, material=None, variant=None):
    """A run's identity (see physics) from its resolved keys and its material, variant and scene files
    (the material and variant records given, or loaded from the keys' names)."""
    material = material or params.load_material(resolve(config.material))
    variant = variant or params.load_variant(config.variant)
    return physics(config.as_dict(), material, variant, scene_metadata(config.scene_path))


@dataclass(frozen=True)
class ResolvedRun:
    """One run, resolved once (resolve_run): what ShearRun consumes; nothing in it is resolved later.

    config holds the run file's keys with the sort trigger resolved and, where the folder holds the
    run already (a run.json and a checkpoint: a resume or an extension), the folder's bookkeeping
    values (KEPT_ON_RESUME, named in kept) in place of the file's; material and variant are the
    parameter records the run uses; physics and identity are computed from these three alone; the
    step counts follow from them too.
    """
    config: RunConfig
    material: params.Material
    variant: params.Variant
    physics_json: str
    identity: str
    steps_total: int
    steps_per_record: int
    check_steps: int
    sync_steps: int
    kept: tuple

    @property
    def physics(self):
        return json.loads(self.physics_json)

    def kept_values(self):
        """{key: value} of the folder's bookkeeping values this run keeps (empty for a new run)."""
        return {key: getattr(self.config, key) for key in self.kept}

    def with_steps_total(self, steps_total):
        """The same run stopped after steps_total steps (benchmarks that time a run in parts)."""
        return replace(self, steps_total=int(steps_total))


# A resumed or extended run keeps its folder's values of these (its own reload points and limits);
# the wall-clock intervals of checkpoints and progress lines are the run file's.
KEPT_ON_RESUME = tuple(k for k in BOOKKEEPING_KEYS if k not in ("checkpoint_interval_s", "progress_interval_s"))


def folder_values(config):
    """The bookkeeping values a run keeps from its folder: those its run.json records (or the value
    before the key existed) where the folder holds a checkpoint of it; {} otherwise (a new run)."""
    folder = RunFolder(config.output_dir)
    if not (folder.run_json.is_file() and folder.checkpoint_json.is_file()):
        return {}
    recorded = json.loads(folder.run_json.read_text()).get("config", {})
    return {k: recorded.get(k, BEFORE_THE_KEY.get(k)) for k in KEPT_ON_RESUME if k in recorded or k in BEFORE_THE_KEY}


def resolve_run(config, resolve_sort_trigger, check_engine, variant=None):
    """The one resolution of a run (ResolvedRun) from its checked configuration.

    resolve_sort_trigger(value) -> 'absolute' | 'unsheared' and check_engine(variant) (raises
    ParameterError where the variant's engine is missing) are the engine's answers, passed in so that
    this module stays importable without YADE (yade_scripts.lib.run.shear_run.resolved passes
    contact_law's). variant: a record to use instead of the named one (a benchmark's or a test's
    modified copy: the identity is then that record's).
    """
    kept = folder_values(config)
    if "sort_trigger" not in kept:  # the folder's value was resolved when the folder was made
        config = replace(config, sort_trigger=resolve_sort_trigger(config.sort_trigger))
    config = replace(config, **kept)
    material = params.load_material(resolve(config.material))
    variant = variant or params.load_variant(config.variant)
    check_engine(variant)
    per_step = config.shear_rate * config.dt
    steps_per_record = max(1, int(round(config.record_interval / per_step)))
    physics_dict = physics_of(config, material, variant)
    return ResolvedRun(config=config, material=material, variant=variant,
                       physics_json=json.dumps(physics_dict, sort_keys=True), identity=identity_hash(physics_dict),
                       steps_total=int(round(config.gamma_max / per_step)), steps_per_record=steps_per_record,
                       check_steps=variant.broken_bond_check_steps,
                       # exact_resume: the sync points are records (see shear_run.ShearRun.sync)
                       sync_steps=steps_per_record * max(1, round(config.sync_steps / steps_per_record)),
                       kept=tuple(sorted(kept)))


def same_run(recorded, current):
    """Keys in which a run folder's recorded configuration differs from the current one,
    leaving out BOOKKEEPING_KEYS, EXTENDABLE_KEYS and LOCATION_KEYS (see resume and extension in shear_run).

    A key the recorded run did not have yet (it predates the key) counts as
    equal when the current value is the key's default: the run was made with
    the behaviour that default keeps.
    """
    defaults = params.read_toml(DEFAULTS_FILE)
    missing = object()
    differ = []
    for key, value in current.items():
        if key in BOOKKEEPING_KEYS or key in EXTENDABLE_KEYS or key in LOCATION_KEYS:
            continue
        old = recorded.get(key, missing)
        if old is missing:
            default = defaults.get(key, missing)
            if default is missing or default != value:
                differ.append(key)
        elif old != value:
            differ.append(key)
    return sorted(differ)


def resolve(path):
    """Paths in a run file are relative to the repository root."""
    path = Path(path)
    return path if path.is_absolute() else paths.ROOT / path


def bond_dashpot_ratio(material, variant):
    """beta = eta / k of the bonds' dashpots: 0 for the stock bonds; the larger of
    eta_n / kn and eta_t / kt (exact for a network when they are equal, as in the
    paper: the damping matrix is then beta K)."""
    if not variant.bond_dashpots:
        return 0.0
    return max(material.eta_n / material.kn, material.eta_t / material.kt)


def critical_time_step(material, variant=None):
    """Critical dt of one contact between two small disks (leapfrog, half-step dashpot).

    Modes: tangential, 1/m_t = 1/m1 + 1/m2 + r1^2/I1 + r2^2/I2 = 6/m, damped by
    eta_t when the variant has the contact's tangential dashpot; normal, 1/m_n =
    2/m, damped by eta_n. A dashpot of ratio zeta lowers a mode's bound 2/omega to
    (2/omega)(sqrt(1 + zeta^2) - zeta).
    """
    m = material.mass_small
    omega_t = math.sqrt(material.kt * 6.0 / m)
    omega_n = math.sqrt(material.kn * 2.0 / m)
    zeta_n = material.eta_n / (2.0 * math.sqrt(material.kn * m / 2.0))
    zeta_t = material.eta_t / (2.0 * math.sqrt(material.kt * m / 6.0)) if variant and variant.contact_dashpot else 0.0
    return min(damped_critical_dt(omega_t, zeta_t), damped_critical_dt(omega_n, zeta_n))


def stability_limit(material, scene_path, fraction, variant=None):
    """The largest dt a run accepts on this scene, with the two critical steps it comes from:
    fraction x min(one contact, the scene's bond network), both with the variant's dashpots."""
    one_contact = critical_time_step(material, variant)
    try:
        arrays = load_scene_arrays(scene_path)
    except SCENE_READ_ERRORS as error:
        raise params.ParameterError(f"{scene_path}: not a readable scene file ({type(error).__name__}: {error})") from None
    ratio = bond_dashpot_ratio(material, variant) if variant else 0.0
    network = bond_network_critical_dt(arrays, material, ratio)["dt"]
    return fraction * min(one_contact, network), one_contact, network


def _fail(path, key, value, allowed):
    raise params.ParameterError(f"{path}: key '{key}' = {value!r} {allowed}")


def load_run_config(path):
    """Read and check a run file; every problem is one ParameterError naming the key."""
    path = Path(path)
    data = params.read_toml(path)
    defaults = params.read_toml(DEFAULTS_FILE)
    allowed = set(defaults) | set(REQUIRED) | {"seed"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise params.ParameterError(f"{path}: unknown key '{unknown[0]}' (allowed: {', '.join(sorted(allowed))})")
    for key in REQUIRED:
        if key not in data:
            raise params.ParameterError(f"{path}: missing key '{key}'")
    merged = dict(defaults, **data)
    known = params.variant_names()
    if merged["variant"] not in known:
        _fail(path, "variant", merged["variant"], f"is not a variant of materials/variants.toml ({', '.join(known)})")
    variant = params.load_variant(merged["variant"])
    if "dt" not in data:
        merged["dt"] = variant.run_dt(defaults["dt"])
    if "stability_fraction" not in data:
        merged["stability_fraction"] = variant.run_stability_fraction(defaults["stability_fraction"])
    for key in ("shear_rate", "gamma_max", "dt", "record_interval", "checkpoint_interval_s",
                "progress_interval_s", "max_overlap", "max_kinetic_energy_per_disk", "max_energy_gain",
                "stability_fraction"):
        value = merged[key]
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value) or value <= 0:
            _fail(path, key, value, "must be a positive number")
        merged[key] = float(value)
    if merged["stability_fraction"] > 1:
        _fail(path, "stability_fraction", merged["stability_fraction"],
              "must be in (0, 1]: a fraction of the critical step (time_step_guard = false steps past it on purpose)")
    if merged["start"] not in STARTS:
        _fail(path, "start", merged["start"], f"must be one of {', '.join(STARTS)}")
    if merged["sort_trigger"] not in SORT_TRIGGERS:
        _fail(path, "sort_trigger", merged["sort_trigger"], f"must be one of {', '.join(SORT_TRIGGERS)}")
    for key in ("vtk", "sorted_reloads", "exact_resume", "time_step_guard"):
        if not isinstance(merged[key], bool):
            _fail(path, key, merged[key], "must be true or false")
    strains = merged["snapshot_strains"]
    if not isinstance(strains, list) or any(not isinstance(g, (int, float)) or g < 0 for g in strains):
        _fail(path, "snapshot_strains", strains, "must be a list of strains >= 0")
    beyond = [g for g in strains if g > merged["gamma_max"] + 1e-12]
    if beyond and "snapshot_strains" in data:
        _fail(path, "snapshot_strains", strains, f"has strains beyond gamma_max = {merged['gamma_max']}")
    merged["snapshot_strains"] = tuple(float(g) for g in strains)
    scene = resolve(merged["scene"])
    if not scene.is_file():
        _fail(path, "scene", merged["scene"], "is not a readable scene file (build it: make scene)")
    material = params.load_material(resolve(merged["material"]))
    limit, one_contact, network = stability_limit(material, scene, merged["stability_fraction"], variant)
    if merged["time_step_guard"] and merged["dt"] > limit:
        _fail(path, "dt", merged["dt"], f"is above the stability limit {limit:.3g} t0 ({merged['stability_fraction']} "
                                        f"x the smaller critical step of one contact, {one_contact:.3g}, and of the "
                                        f"scene's bond network, {network:.3g}"
                                        f"{', with the bond dashpots' if variant.bond_dashpots else ''})")
    if not isinstance(merged["energy_check_steps"], int) or merged["energy_check_steps"] < 0:
        _fail(path, "energy_check_steps", merged["energy_check_steps"], "must be an integer >= 0")
    if not isinstance(merged["sync_steps"], int) or merged["sync_steps"] < 1:
        _fail(path, "sync_steps", merged["sync_steps"], "must be an integer >= 1")
    seed = merged.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        _fail(path, "seed", seed, "must be an integer >= 0")
    merged["seed"] = seed
    _check_pressure_keys(path, data, merged, material)
    return RunConfig(**merged)


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _switched_on(path, data, merged, key, off, keys, wrong, other_only):
    """A mode's switch: key is off or a number > 0 (else refused with `wrong`); with it off, the mode's
    other keys are refused (`other_only`). Returns whether the mode is on."""
    value = merged[key]
    if not _is_number(value) or value < 0:
        _fail(path, key, value, wrong)
    merged[key] = float(value)
    if value == off:
        given = [k for k in keys if k in data and k != key]
        if given:
            _fail(path, given[0], data[given[0]], other_only)
        return False
    return True


def _check_pressure_keys(path, data, merged, material):
    """pressure: CONSTANT_VOLUME or > 0; the servo's keys only with a pressure, each in range;
    the servo's response time longer than its update interval (at least one step)."""
    if not _switched_on(path, data, merged, "pressure", CONSTANT_VOLUME, PRESSURE_KEYS,
                        f"must be a positive number (kn), or {CONSTANT_VOLUME:g} for constant volume",
                        "is a key of constant-pressure runs only (set pressure > 0)"):
        return
    for key in ("servo_response", "max_height_ratio"):
        value = merged[key]
        if not _is_number(value) or value <= 0:
            _fail(path, key, value, "must be a positive number")
        merged[key] = float(value)
    if merged["max_height_ratio"] <= 1:
        _fail(path, "max_height_ratio", merged["max_height_ratio"], "must be > 1 (a height ratio to the start's)")
    every = merged["servo_every"]
    if not isinstance(every, int) or isinstance(every, bool) or every < 1:
        _fail(path, "servo_every", every, "must be an integer >= 1 (steps between servo updates)")
    inertial = material.inertial_time(merged["pressure"])
    response = merged["servo_response"] * inertial
    if response <= every * merged["dt"]:
        _fail(path, "servo_response", merged["servo_response"],
              f"gives a response time {response:.3g} t0 (x t_i = {inertial:.3g} t0) "
              f"not longer than the servo's update interval servo_every x dt = {every * merged['dt']:.3g} t0")
    _check_consolidation_keys(path, data, merged)


def _check_consolidation_keys(path, data, merged):
    """consolidation_rate: NO_CONSOLIDATION or > 0; its two other keys only with it, each in range; its
    packing starts at rest or affine (a rigid-cluster start reads the scene's cluster centres, which the
    consolidation has moved)."""
    if not _switched_on(path, data, merged, "consolidation_rate", NO_CONSOLIDATION, CONSOLIDATION_KEYS,
                        f"must be a positive strain rate (1/t0), or {NO_CONSOLIDATION:g} for none",
                        "is a key of consolidated runs only (set consolidation_rate > 0)"):
        return
    hold = merged["consolidation_hold"]
    if not _is_number(hold) or hold < 1:
        _fail(path, "consolidation_hold", hold, "must be a number >= 1 (inertial times)")
    merged["consolidation_hold"] = float(hold)
    tolerance = merged["consolidation_tolerance"]
    if not _is_number(tolerance) or not 0 < tolerance < 1:
        _fail(path, "consolidation_tolerance", tolerance, "must be a number in (0, 1) (a fraction of pressure)")
    merged["consolidation_tolerance"] = float(tolerance)
    if merged["consolidation_test"] not in CONSOLIDATION_TESTS:
        _fail(path, "consolidation_test", merged["consolidation_test"], f"must be one of {', '.join(CONSOLIDATION_TESTS)}")
    if merged["start"] == "rigid_clusters":
        _fail(path, "start", merged["start"], "cannot follow a consolidation (use affine or rest): the "
                                              "consolidation moves the clusters from the scene's centres")
