"""Load and validate the parameter files of materials/.

Every loader checks the whole file before anything runs and raises
ParameterError with one line naming the file, the key and what is allowed.
"""
import math
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path

# The parameter files (postproc.base.paths re-exports them: one module names every path)
MATERIALS = Path(__file__).resolve().parent
PAPER_MATERIAL = MATERIALS / "paper.toml"
VARIANTS = MATERIALS / "variants.toml"
PACKING = MATERIALS / "packing.toml"
CONTACT_CHECKS = MATERIALS / "contact_checks.toml"
RUN_DEFAULTS = MATERIALS / "run_defaults.toml"
STABILITY_CONFIG = MATERIALS / "stability.toml"
SCENE_PRESETS = MATERIALS / "scenes.toml"
SWEEPS = MATERIALS / "sweeps"
SWEEP_SPECS = SWEEPS / "specs.toml"


class ParameterError(ValueError):
    """A parameter file is unreadable, incomplete or out of range."""


def _positive(x):
    return x > 0


def _non_negative(x):
    return x >= 0


def _unit_interval(x):
    return 0 <= x < 1


def _above_one(x):
    return x > 1


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


# section -> key -> (check, description of the allowed range)
MATERIAL_SCHEMA = {
    "particles": {
        "diameter_small": (_positive, "> 0"),
        "diameter_ratio": (_above_one, "> 1"),
        "mass_small": (_positive, "> 0"),
    },
    "contact": {
        "kn": (_positive, "> 0"),
        "kt_over_kn": (_positive, "> 0"),
        "eta_n": (_non_negative, ">= 0"),
        "eta_t": (_non_negative, ">= 0"),
        "mu": (_non_negative, ">= 0"),
    },
    "bond": {
        "Fn0": (_positive, "> 0"),
        "Ft0": (_positive, "> 0"),
        "u": (_positive, "> 0"),
    },
}

UNBONDED_LAWS = ("frictvisco", "viscel", "cohfrict")
# Eq. 3 tested on the bond's spring force (the stock law) or on spring + dashpot.
BREAKAGE_CRITERIA = ("spring", "total")
# Who adds the dashpots: the Python engine (yade_scripts/lib/law/dashpots.py) or the optional compiled
# laws of yade_scripts/plugin/ (make plugin YADE_SRC=...; the run needs YADE_PREFIX, make sets it).
DASHPOT_ENGINES = ("python", "compiled")
# What a scene's bonds are in a run: the paper's breakable bonds; none (the same disks, plain: the
# unbonded references of constant-pressure flow); unbreakable (clusters that never crush).
BONDS = ("breakable", "none", "unbreakable")

VARIANT_SCHEMA = {
    "unbonded_law": (lambda x: x in UNBONDED_LAWS, "one of " + ", ".join(UNBONDED_LAWS)),
    "newton_damping": (_unit_interval, "in [0, 1)"),
    "broken_bond_check_steps": (lambda x: isinstance(x, int) and not isinstance(x, bool) and x >= 1,
                                "an integer >= 1"),
    "rotations": (lambda x: True, "true or false"),
    "collider_verlet_dist": (lambda x: math.isfinite(x) and x > 0, "> 0, in d"),
    "pair_checks": (lambda x: True, "true or false"),
    "bond_dashpots": (lambda x: True, "true or false"),
    "contact_dashpot": (lambda x: True, "true or false"),
    "breakage_criterion": (lambda x: x in BREAKAGE_CRITERIA, "one of " + ", ".join(BREAKAGE_CRITERIA)),
    "dashpot_engine": (lambda x: x in DASHPOT_ENGINES, "one of " + ", ".join(DASHPOT_ENGINES)),
    "dt": (lambda x: x is None or (math.isfinite(x) and x > 0), "> 0, in t0"),
    "stability_fraction": (lambda x: x is None or (math.isfinite(x) and 0 < x <= 1), "in (0, 1]"),
    "bonds": (lambda x: x in BONDS, "one of " + ", ".join(BONDS)),
}
# Keys a variant may leave out, and what it then gets: the behaviour of the runs
# made before the keys existed (their run.json records only the variant's name).
VARIANT_DEFAULTS = {
    "rotations": True,              # disks spin (blockedDOFs 'zXY'); false blocks the spin too
    "collider_verlet_dist": 0.1,    # in d; YADE's collider skin, not physics
    "pair_checks": True,            # false: an ablation whose pair-level law differs from the paper's by design
    "bond_dashpots": False,         # true: the paper's normal and tangential dashpots on intact bonds
    "contact_dashpot": False,       # true: the paper's tangential dashpot on unbonded contacts too
    "breakage_criterion": "spring", # Eq. 3 on the spring force (stock) or on spring + dashpot ("total")
    "dashpot_engine": "python",     # "compiled": the plugin's laws add the dashpots (needs make plugin)
    "dt": None,                     # the time step of its runs that set none; None: run_defaults.toml's
    "stability_fraction": None,     # the time-step guard of its runs that set none; None: run_defaults.toml's
    "bonds": "breakable",           # "none": plain disks; "unbreakable": clusters that never break
}
# Keys whose value must have a type before its range can be checked: key -> (type test, what it must be)
VARIANT_TYPES = {
    "newton_damping": (_is_number, "a number"),
    "collider_verlet_dist": (_is_number, "a number"),
    "rotations": (lambda x: isinstance(x, bool), "a boolean"),
    "pair_checks": (lambda x: isinstance(x, bool), "a boolean"),
    "bond_dashpots": (lambda x: isinstance(x, bool), "a boolean"),
    "contact_dashpot": (lambda x: isinstance(x, bool), "a boolean"),
    "breakage_criterion": (lambda x: isinstance(x, str), "a string"),
    "dashpot_engine": (lambda x: isinstance(x, str), "a string"),
    "dt": (lambda x: x is None or _is_number(x), "a number"),
    "stability_fraction": (lambda x: x is None or _is_number(x), "a number"),
    "bonds": (lambda x: isinstance(x, str), "a string"),
}


@dataclass(frozen=True)
class Material:
    """The paper's contact parameters, reduced units (d = m = kn = 1)."""

    diameter_small: float
    diameter_ratio: float
    mass_small: float
    kn: float
    kt_over_kn: float
    eta_n: float
    eta_t: float
    mu: float
    Fn0: float
    Ft0: float
    u: float
    source: str

    @property
    def kt(self):
        return self.kt_over_kn * self.kn

    @property
    def diameter_large(self):
        return self.diameter_small * self.diameter_ratio

    def disk_mass(self, diameter):
        """Mass of a disk: it grows with area (2D), mass_small at diameter_small."""
        return self.mass_small * (diameter / self.diameter_small) ** 2

    @staticmethod
    def disk_inertia(mass, radius):
        """Moment of inertia of a uniform disk about its axis."""
        return 0.5 * mass * radius ** 2

    @property
    def mean_disk_area(self):
        """Mean disk area for the 1:1 number mix of the two sizes."""
        return 0.5 * math.pi / 4 * (self.diameter_small ** 2 + self.diameter_large ** 2)

    def cluster_diameter(self, n_disks, packing_fraction):
        """D(N) = sqrt(N <a> / phi / (pi/4)): the circle N disks of the 1:1 mix fill at packing_fraction."""
        return math.sqrt(n_disks * self.mean_disk_area / packing_fraction / (math.pi / 4))

    @property
    def mean_diameter(self):
        """d_mean = (d_small + d_large) / 2, the number mean of the paper's 1:1 mixture."""
        return 0.5 * (self.diameter_small + self.diameter_large)

    def inertial_time(self, pressure):
        """t_i = d_mean sqrt(rho / P) (2D): rho the disks' mass per disk area (mass_small over the small
        disk's area: a disk's mass grows with its area), d_mean the mean diameter (mean_diameter). The
        inertial number of a flow at gamma_dot is I = gamma_dot t_i."""
        rho = self.mass_small / (math.pi * (0.5 * self.diameter_small) ** 2)
        return self.mean_diameter * math.sqrt(rho / pressure)

    def as_dict(self):
        return {f.name: getattr(self, f.name) for f in fields(self)}


def material_of(values):
    """A Material from a run's recorded material values (run.json's physics["material"]: no source)."""
    return Material(**dict(values, source=values.get("source", "recorded")))


@dataclass(frozen=True)
class Variant:
    """How the paper's law is realised with stock YADE laws."""

    name: str
    unbonded_law: str
    newton_damping: float
    broken_bond_check_steps: int
    rotations: bool
    collider_verlet_dist: float
    pair_checks: bool
    bond_dashpots: bool
    contact_dashpot: bool
    breakage_criterion: str
    dashpot_engine: str = "python"
    dt: float | None = None
    stability_fraction: float | None = None
    bonds: str = "breakable"

    def run_dt(self, default_dt):
        """The time step of a run of this variant whose run file or table line sets none."""
        return default_dt if self.dt is None else float(self.dt)

    def run_stability_fraction(self, default_fraction):
        """The time-step guard's fraction of the critical step for a run of this variant whose run file sets none."""
        return default_fraction if self.stability_fraction is None else float(self.stability_fraction)

    @property
    def has_dashpots(self):
        """This variant adds the paper's dashpots (by the Python engine or the compiled laws)."""
        return self.bond_dashpots or self.contact_dashpot

    @property
    def has_dashpot_engine(self):
        """The Python dashpot engine (yade_scripts/lib/law/dashpots.py) runs in this variant."""
        return self.has_dashpots and self.dashpot_engine == "python"

    @property
    def uses_compiled_laws(self):
        """The compiled dashpot laws (yade_scripts/plugin/) replace the stock ones in this variant."""
        return self.has_dashpots and self.dashpot_engine == "compiled"

    def as_dict(self):
        return {f.name: getattr(self, f.name) for f in fields(self)}


def read_toml(path):
    path = Path(path)
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise ParameterError(f"{path}: file not found") from None
    except IsADirectoryError:
        raise ParameterError(f"{path}: is a directory, not a TOML file") from None
    except OSError as error:
        raise ParameterError(f"{path}: cannot be read ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise ParameterError(f"{path}: not UTF-8 text (byte {error.start}); a TOML file must be UTF-8") from None
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(f"{path}: not valid TOML ({error})") from None


def check_table(path, where, table, schema, numeric=True):
    """Reject unknown and missing keys and out-of-range values of one table."""
    unknown = sorted(set(table) - set(schema))
    if unknown:
        raise ParameterError(f"{path}: unknown key '{where}{unknown[0]}' (allowed: {', '.join(schema)})")
    for key, (check, allowed) in schema.items():
        if key not in table:
            raise ParameterError(f"{path}: missing key '{where}{key}' (must be {allowed})")
        value = table[key]
        if numeric and not _is_number(value):
            raise ParameterError(f"{path}: key '{where}{key}' = {value!r} is not a number (must be {allowed})")
        if not check(value):
            raise ParameterError(f"{path}: key '{where}{key}' = {value!r} is out of range (must be {allowed})")


def load_material(path=PAPER_MATERIAL):
    """Read a material file such as materials/paper.toml into a Material."""
    data = read_toml(path)
    unknown = sorted(set(data) - set(MATERIAL_SCHEMA))
    if unknown:
        raise ParameterError(f"{path}: unknown section '[{unknown[0]}]' (allowed: {', '.join(MATERIAL_SCHEMA)})")
    values = {}
    for section, schema in MATERIAL_SCHEMA.items():
        table = data.get(section)
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: missing section '[{section}]'")
        check_table(path, f"{section}.", table, schema)
        values.update({key: float(value) for key, value in table.items()})
    return Material(source=str(path), **values)


def preset_disks(preset, path=SCENE_PRESETS):
    """The disk count of a scene preset of materials/scenes.toml."""
    p = read_toml(path)[preset]
    return p["n_small"] * p["N_small"] + p["n_large"] * p["N_large"]


def default_dt():
    """run_defaults.toml's dt: the time step of a run whose variant, table line and run file set none."""
    return float(read_toml(RUN_DEFAULTS)["dt"])


def load_variant(name=None, path=VARIANTS):
    """Read one named variant of materials/variants.toml (its default if name is None)."""
    data = read_toml(path)
    default = data.get("default")
    tables = {key: value for key, value in data.items() if isinstance(value, dict)}
    if default not in tables:
        raise ParameterError(f"{path}: key 'default' = {default!r} must name one of its variants ({', '.join(tables)})")
    name = default if name is None else name
    if name not in tables:
        raise ParameterError(f"{path}: unknown variant '{name}' (known: {', '.join(tables)})")
    table = dict(VARIANT_DEFAULTS, **tables[name])
    for key, (is_of_type, kind) in VARIANT_TYPES.items():
        if key in table and not is_of_type(table[key]):
            allowed = VARIANT_SCHEMA[key][1]
            raise ParameterError(f"{path}: key '{name}.{key}' = {table[key]!r} is not {kind} (must be {allowed})")
    check_table(path, f"{name}.", table, VARIANT_SCHEMA, numeric=False)
    if table["contact_dashpot"] and table["unbonded_law"] != "frictvisco":
        raise ParameterError(f"{path}: key '{name}.contact_dashpot' = true needs unbonded_law = 'frictvisco' "
                             f"(the tangential dashpot is added to its contacts), not {table['unbonded_law']!r}")
    if table["breakage_criterion"] == "total" and not table["bond_dashpots"]:
        raise ParameterError(f"{path}: key '{name}.breakage_criterion' = 'total' needs bond_dashpots = true "
                             "(without a bond dashpot the total force is the spring force)")
    if table["bonds"] != "breakable" and (table["bond_dashpots"] or table["breakage_criterion"] != "spring"):
        raise ParameterError(f"{path}: key '{name}.bonds' = {table['bonds']!r} takes neither bond_dashpots nor "
                             "breakage_criterion (the bond dashpots and their criterion are those of breakable bonds)")
    if table["dashpot_engine"] == "compiled" and not (table["bond_dashpots"] or table["contact_dashpot"]):
        raise ParameterError(f"{path}: key '{name}.dashpot_engine' = 'compiled' needs bond_dashpots or "
                             "contact_dashpot = true (without dashpots the compiled laws are the stock ones)")
    return Variant(name=name, **table)


def variant_names(path=VARIANTS, pair_checked=False):
    """The variants' names; with pair_checked, only those the pair-level checks of the
    paper's contact law apply to (not the ablations that change it by design)."""
    return [key for key, value in read_toml(path).items()
            if isinstance(value, dict) and (not pair_checked or value.get("pair_checks", True))]
