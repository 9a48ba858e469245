"""A sweep table: one run per line, in YADE's batch-table format (columns REQUIRED and OPTIONAL).

The study is the table's file name without suffix; run folders are
runs/<study>/<preset>_rate<log_rate>_seed<NN>_<variant>_dt<dt>_<start>_<hash>,
the hash of the run's identity (yade_scripts/lib/run/run_config.py: the resolved
material, variant, scene parameters and run keys), so that a changed default
gives new folders and never renames or reuses old ones.
"""
import math
import re
import shlex
import tomllib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from materials import params
from postproc.base import paths
from postproc.base.runfolder import RunFolder
from yade_scripts.lib.run import run_config
from yade_scripts.lib.scene import scene_builder

REQUIRED = ("preset", "log_rate", "seed", "gamma_max")
OPTIONAL = ("description", "dt", "variant", "start", "cpus", "time", "mem", "local", "pressure", "consolidation",
            "consolidation_test", "material")
# local = no: a line meant for a cluster (sweep.sbatch runs it; make sweep leaves it out of `all`)
LOCAL_VALUES = ("yes", "no")
SLURM_DEFAULTS = {"cpus": "1", "time": "1-00:00:00", "mem": "2G"}
SLURM_TIME = re.compile(r"^(\d+-)?\d{1,2}:\d{2}:\d{2}$|^\d+$")
SLURM_MEM = re.compile(r"^\d+[KMGT]?$")
# The plan's height strain of a consolidation: the demo scene closed by 0.03 (clusters that stay whole,
# P d / Fn0 = 0.01) to 0.235 (crushed, P d / Fn0 = 0.5; docs/findings.md, constant pressure).
CONSOLIDATION_STRAIN = 0.25
# a consolidated line's consolidation_test where its column is absent: the test of before the column
# (run_config records it nowhere, so such a line names the run it named before)
TEST_BEFORE = run_config.RUN_KEYS_BEFORE["consolidation_test"]


class TableError(ValueError):
    """A sweep table line that cannot be run."""


@dataclass(frozen=True)
class SweepLine:
    table: Path
    lineno: int
    preset: str
    log_rate: float
    seed: int
    gamma_max: float
    dt: float
    variant: str
    start: str
    cpus: int
    time: str
    mem: str
    local: bool = True
    # the normal stress a constant-pressure run holds (run_config's pressure); 0: constant volume
    pressure: float = run_config.CONSTANT_VOLUME
    # a constant-pressure line's consolidation_rate (run_config's); 0: none
    consolidation: float = run_config.NO_CONSOLIDATION
    # a consolidated line's consolidation_test (run_config's); its default is the test of before the key
    consolidation_test: str = TEST_BEFORE
    # a material file's stem in materials/ ("paper": materials/paper.toml); None: run_defaults' material
    material: str = None

    @property
    def study(self):
        return self.table.stem

    @property
    def shear_rate(self):
        return 10.0 ** self.log_rate

    @cached_property
    def physics(self):
        """The identity of this line's run, as the run will compute it from its files."""
        defaults = run_defaults()
        keys = {"shear_rate": self.shear_rate, "dt": self.dt, "start": self.start,
                "record_interval": defaults["record_interval"], "seed": self.seed,
                **{k: defaults[k] for k in run_config.PRESSURE_IDENTITY_KEYS + run_config.CONSOLIDATION_KEYS},
                "pressure": self.pressure, "consolidation_rate": self.consolidation,
                "consolidation_test": self.consolidation_test}
        material = params.load_material(self.material_path)
        return run_config.physics(keys, material, params.load_variant(self.variant),
                                  scene_builder.preset_scene_parameters(self.preset, self.seed))

    @property
    def material_path(self):
        return run_config.resolve(run_defaults()["material"]) if self.material is None \
            else paths.MATERIALS / f"{self.material}.toml"

    @cached_property
    def identity(self):
        return run_config.identity_hash(self.physics)

    @property
    def name(self):
        pressure = "" if self.pressure == run_config.CONSTANT_VOLUME else f"_p{self.pressure:g}"
        if self.consolidation != run_config.NO_CONSOLIDATION:
            pressure += f"_c{self.consolidation:g}"
        if self.consolidation_test != TEST_BEFORE:
            pressure += f"_{self.consolidation_test}"
        if self.material is not None:
            pressure += f"_m{self.material}"
        return (f"{self.preset}_rate{self.log_rate:+.1f}_seed{self.seed:02d}_{self.variant}_dt{self.dt:g}"
                f"{pressure}_{self.start}_{self.identity}")

    @property
    def run_dir(self):
        return study_dir(self.table) / self.name

    @property
    def config_file(self):
        return study_dir(self.table) / paths.STUDY_CONFIGS / f"{self.name}.toml"

    @property
    def log_file(self):
        return study_dir(self.table) / paths.STUDY_LOGS / f"{self.name}.log"

    @property
    def done_stamp(self):
        return RunFolder(self.run_dir).done_stamp(self.gamma_max)

    @property
    def scene(self):
        return paths.scene_file(self.preset, self.seed)

    @property
    def steps(self):
        return int(round(self.gamma_max / (self.shear_rate * self.dt)))

    @property
    def consolidation_steps(self):
        """A consolidated line's steps before the shear, estimated for the plan: CONSOLIDATION_STRAIN at
        its clamp, then the hold (consolidation.py)."""
        if self.consolidation == run_config.NO_CONSOLIDATION:
            return 0
        inertial = params.load_material(self.material_path).inertial_time(self.pressure)
        seconds = CONSOLIDATION_STRAIN / self.consolidation + run_defaults()["consolidation_hold"] * inertial
        return int(round(seconds / self.dt))

    def run_config(self):
        """The run file's keys for this line (paths relative to the repository root)."""
        return {
            "scene": str(self.scene.relative_to(paths.ROOT)), "shear_rate": self.shear_rate,
            "gamma_max": self.gamma_max, "dt": self.dt, "variant": self.variant, "start": self.start,
            "seed": self.seed, "output": str(self.run_dir.relative_to(paths.ROOT)),
            "snapshot_strains": [g for g in run_defaults()["snapshot_strains"] if g <= self.gamma_max],
            # constant-volume lines write no pressure key: their run files stay as they were
            **({} if self.pressure == run_config.CONSTANT_VOLUME else {"pressure": self.pressure}),
            **({} if self.consolidation == run_config.NO_CONSOLIDATION else {"consolidation_rate": self.consolidation}),
            **({} if self.consolidation_test == TEST_BEFORE else {"consolidation_test": self.consolidation_test}),
            **({} if self.material is None else {"material": str(self.material_path.relative_to(paths.ROOT))}),
        }


def run_defaults():
    with open(paths.RUN_DEFAULTS, "rb") as handle:
        return tomllib.load(handle)


def presets():
    with open(paths.SCENE_PRESETS, "rb") as handle:
        return {k: v for k, v in tomllib.load(handle).items() if isinstance(v, dict)}


def study_dir(table):
    return paths.RUNS / Path(table).stem


def _number(text, kind, where, column):
    try:
        return kind(text)
    except ValueError:
        raise TableError(f"{where}: column '{column}' = {text!r} is not {'an integer' if kind is int else 'a number'}") from None


def parse_table(table):
    """Every line of a sweep table, checked; a bad line raises TableError naming it."""
    table = Path(table)
    try:
        raw = table.read_text().splitlines()
    except OSError as error:
        raise TableError(f"{table}: cannot read the table ({error.strerror})") from None
    cleaned = [(n, re.sub(r"\s*#.*", "", text).split()) for n, text in enumerate(raw, start=1)]
    cleaned = [(n, fields) for n, fields in cleaned if fields]
    if not cleaned:
        raise TableError(f"{table}: the table is empty")
    header_line, header = cleaned[0]
    header = [h.rstrip("!") for h in header]
    unknown = [h for h in header if h not in REQUIRED + OPTIONAL]
    if unknown:
        raise TableError(f"{table}:{header_line}: unknown column '{unknown[0]}' (known: {', '.join(REQUIRED + OPTIONAL)})")
    missing = [h for h in REQUIRED if h not in header]
    if missing:
        raise TableError(f"{table}:{header_line}: missing column '{missing[0]}'")
    defaults = run_defaults()
    known_presets = presets()
    # each variant's time step for the lines that set none, read once per table
    variant_dts = {name: params.load_variant(name).run_dt(defaults["dt"]) for name in params.variant_names()}
    lines, previous, names = [], None, {}
    for lineno, fields in cleaned[1:]:
        where = f"{table}:{lineno}"
        if len(fields) != len(header):
            raise TableError(f"{where}: {len(fields)} values for {len(header)} columns")
        values = dict(zip(header, fields))
        for key, value in values.items():
            if value == "=":
                if previous is None:
                    raise TableError(f"{where}: '=' in column '{key}' but there is no line above")
                values[key] = previous[key]
        previous = values
        if values.get("local", "yes") not in LOCAL_VALUES:
            raise TableError(f"{where}: local {values['local']!r} must be yes or no")
        variant = values.get("variant", defaults["variant"])
        if variant not in variant_dts:
            raise TableError(f"{where}: unknown variant '{variant}' (known: {', '.join(variant_dts)})")
        line = SweepLine(
            table=table, lineno=lineno, preset=values["preset"],
            log_rate=_number(values["log_rate"], float, where, "log_rate"),
            seed=_number(values["seed"], int, where, "seed"),
            gamma_max=_number(values["gamma_max"], float, where, "gamma_max"),
            dt=_number(values.get("dt", str(variant_dts[variant])), float, where, "dt"),
            variant=variant, start=values.get("start", defaults["start"]),
            cpus=_number(values.get("cpus", SLURM_DEFAULTS["cpus"]), int, where, "cpus"),
            time=values.get("time", SLURM_DEFAULTS["time"]), mem=values.get("mem", SLURM_DEFAULTS["mem"]),
            local=values.get("local", "yes") == "yes",
            pressure=_number(values.get("pressure", str(run_config.CONSTANT_VOLUME)), float, where, "pressure"),
            consolidation=_number(values.get("consolidation", str(run_config.NO_CONSOLIDATION)), float, where,
                                  "consolidation"),
            consolidation_test=values.get("consolidation_test", TEST_BEFORE),
            material=_material_stem(values.get("material"), defaults),
        )
        if line.preset not in known_presets:
            raise TableError(f"{where}: unknown preset '{line.preset}' (known: {', '.join(known_presets)})")
        if line.seed < 0 or line.gamma_max <= 0 or line.dt <= 0 or line.cpus < 1 or not math.isfinite(line.log_rate):
            raise TableError(f"{where}: seed must be >= 0, gamma_max and dt > 0, cpus >= 1")
        if not math.isfinite(line.pressure) or line.pressure < 0:
            raise TableError(f"{where}: pressure {line.pressure:g} must be >= 0 (0: constant volume)")
        if not math.isfinite(line.consolidation) or line.consolidation < 0 \
                or (line.consolidation and line.pressure == run_config.CONSTANT_VOLUME):
            raise TableError(f"{where}: consolidation {line.consolidation:g} must be >= 0 (0: none), and only "
                             f"with a pressure")
        if line.consolidation_test not in run_config.CONSOLIDATION_TESTS:
            raise TableError(f"{where}: consolidation_test {line.consolidation_test!r} must be one of "
                             f"{', '.join(run_config.CONSOLIDATION_TESTS)}")
        if line.consolidation == run_config.NO_CONSOLIDATION \
                and line.consolidation_test != TEST_BEFORE:
            raise TableError(f"{where}: consolidation_test {line.consolidation_test!r} only with a consolidation "
                             f"(consolidation > 0)")
        if line.material is not None and not line.material_path.is_file():
            raise TableError(f"{where}: material '{line.material}': no file {line.material_path.relative_to(paths.ROOT)}")
        if not SLURM_TIME.match(line.time) or not SLURM_MEM.match(line.mem):
            raise TableError(f"{where}: time {line.time!r} or mem {line.mem!r} is not in SLURM's format")
        if line.name in names:
            raise TableError(f"{where}: same run as line {names[line.name]} ({line.name})")
        names[line.name] = lineno
        lines.append(line)
    if not lines:
        raise TableError(f"{table}: the table has a header but no run")
    return lines


def _material_stem(stem, defaults):
    """A material column's stem; None for run_defaults' own (one run, one folder)."""
    if stem is None or (paths.MATERIALS / f"{stem}.toml").resolve() == run_config.resolve(defaults["material"]).resolve():
        return None
    return stem


def line_by_number(table, lineno):
    for line in parse_table(table):
        if line.lineno == lineno:
            return line
    raise TableError(f"{table}: no run on line {lineno}")


def disks_of(preset):
    return params.preset_disks(preset)


def nearest_by_disks(preset, candidates, disks=None):
    """Of the candidate presets, the one nearest to preset in disk count (disks: a preset's count,
    by default disks_of); ties by name."""
    disks = disks or disks_of
    return min(candidates, key=lambda p: (abs(math.log(disks(p) / disks_of(preset))), p))


def relative(path):
    """A path for the generated files: relative to the repository root where it lies inside."""
    path = Path(path).resolve()
    return shlex.quote(str(path.relative_to(paths.ROOT) if path.is_relative_to(paths.ROOT) else path))
