"""The run-folder format: every file name and column a shear run writes and the readers read.

The writer (yade_scripts/lib/run/shear_run.py) and every reader (postproc.runs, the
sweep summary, the tests) take names from here; nothing else spells them.

    <run>/run.json            frozen resolved configuration, status, versions
    <run>/timeseries.csv      one row per record_interval of strain (TIMESERIES_COLUMNS)
    <run>/snapshots/gamma_<g>.npz   per-disk state at the snapshot strains (SNAPSHOT_KEYS)
    <run>/cluster_id.npy      initial cluster of each disk
    <run>/checkpoint.json     the last checkpoint (the commit point of a resume)
    <run>/checkpoint_<iter>.yade.gz
    <run>/vtk/gamma_<g>.vtk   optional (vtk = true), for ParaView
    <run>/.done-gamma<g>      stamp of a sweep line finished to gamma_max = g

The archived form of a run folder (postproc/archive.py, results/<study>/<run>/)
holds run.json.gz (run.json, gzipped; run.json as is in archives packed before
it), timeseries.csv.gz (the csv, gzipped) and snapshots reduced to
ARCHIVED_KEYS, with the FIELD_KEYS only in some runs (no cluster_id.npy: the
snapshots carry cluster_id; no snapshots in the studies whose reports read
none). The readers take either form.
"""
import gzip
import json
import re
from pathlib import Path

RUN_JSON = "run.json"
RUN_JSON_ARCHIVED = RUN_JSON + ".gz"
TIMESERIES = "timeseries.csv"
TIMESERIES_ARCHIVED = TIMESERIES + ".gz"
SNAPSHOTS = "snapshots"
CLUSTER_ID = "cluster_id.npy"
CHECKPOINT_JSON = "checkpoint.json"
CHECKPOINT_GLOB = "checkpoint_*"
VTK = "vtk"
DONE_STAMP = ".done-gamma{gamma_max:g}"

TIMESERIES_COLUMNS = (
    "step", "gamma", "time", "Pxx", "Pyy", "Pxy", "Pxy_kinetic", "intact_bonds", "fragments",
    "mean_fragment_size", "largest_fragment", "kinetic_energy", "contact_number", "bonds_broken",
    "max_overlap",
)
# A constant-pressure run's rows (pressure > 0) add these after TIMESERIES_COLUMNS; a constant-volume
# run's rows are TIMESERIES_COLUMNS alone. mu = -Pxy / Pyy (nan while Pyy <= 0), phi the disks' area
# over the cell's, height the cell's (d), inertial_number gamma_dot d_mean sqrt(rho / P) of the target
# P, strain_rate_yy the servo's velGrad[1][1], stiffness the K its gain used (kn; pressure_servo.py).
PRESSURE_COLUMNS = ("mu", "phi", "height", "inertial_number", "strain_rate_yy", "stiffness")
SNAPSHOT_KEYS = (
    "target_gamma", "gamma", "time", "L", "cell_shear", "positions", "positions_raw", "radii", "masses",
    "cluster_id", "fragment_id", "velocities", "fluctuation_velocities", "angular_velocities",
    "disk_stress", "bonds",
)
# A constant-pressure run's snapshots add its cell's height (d): positions then lie in [0, L) x [0, height)
# (L the fixed width), with the Lees-Edwards offset of the cell's image one height up (cell_shear x L).
PRESSURE_SNAPSHOT_KEYS = ("height",)
# what an archived snapshot keeps: the scalars and per-disk arrays the figures and report read
ARCHIVED_SCALARS = ("target_gamma", "gamma", "time", "L", "cell_shear")
FIELD_KEYS = ("positions", "disk_stress")
ARCHIVED_KEYS = ARCHIVED_SCALARS + ("radii", "bonds", "cluster_id") + FIELD_KEYS
SNAPSHOT_NAME = re.compile(r"^gamma_(?P<gamma>[0-9.eE+-]+)\.npz$")


def timeseries_columns(constant_pressure):
    """The header of a run's timeseries.csv."""
    return TIMESERIES_COLUMNS + PRESSURE_COLUMNS if constant_pressure else TIMESERIES_COLUMNS


def snapshot_name(gamma):
    return f"gamma_{gamma:g}.npz"


def checkpoint_name(iteration):
    return f"checkpoint_{iteration}.yade.gz"


def readable(plain, packed):
    """The file to read of a run folder's plain file and its archived (gzipped) form: the plain one
    where it exists or neither does."""
    return plain if plain.is_file() or not packed.is_file() else packed


def plain_bytes(path):
    """A file's bytes, decompressed where it is a gzipped archived file (.gz)."""
    data = path.read_bytes()
    return gzip.decompress(data) if path.suffix == ".gz" else data


class RunFolder:
    """The paths of one run folder."""

    def __init__(self, path):
        self.path = Path(path)

    @property
    def run_json(self):
        return self.path / RUN_JSON

    @property
    def run_json_archived(self):
        return self.path / RUN_JSON_ARCHIVED

    @property
    def readable_run_json(self):
        """The run.json to read: run.json, else the archive's run.json.gz."""
        return readable(self.run_json, self.run_json_archived)

    def run_json_bytes(self):
        """run.json's bytes, from run.json or (decompressed) the archive's run.json.gz; OSError if neither."""
        return plain_bytes(self.readable_run_json)

    def info(self):
        """run.json, parsed (from either form)."""
        return json.loads(self.run_json_bytes())

    @property
    def timeseries(self):
        return self.path / TIMESERIES

    @property
    def timeseries_archived(self):
        return self.path / TIMESERIES_ARCHIVED

    @property
    def readable_timeseries(self):
        """The time series to read: timeseries.csv, else the archive's timeseries.csv.gz."""
        return readable(self.timeseries, self.timeseries_archived)

    def timeseries_bytes(self):
        """timeseries.csv's bytes, from the csv or (decompressed) the archive's .gz; OSError if neither."""
        return plain_bytes(self.readable_timeseries)

    @property
    def snapshots(self):
        return self.path / SNAPSHOTS

    def snapshot(self, gamma):
        return self.snapshots / snapshot_name(gamma)

    @property
    def cluster_id(self):
        return self.path / CLUSTER_ID

    @property
    def checkpoint_json(self):
        return self.path / CHECKPOINT_JSON

    def checkpoint(self, iteration):
        return self.path / checkpoint_name(iteration)

    @property
    def vtk(self):
        return self.path / VTK

    def vtk_file(self, gamma):
        return self.vtk / f"gamma_{gamma:g}.vtk"

    def done_stamp(self, gamma_max):
        """The sweep's stamp of this folder's run finished to gamma_max (a make target)."""
        return self.path / DONE_STAMP.format(gamma_max=gamma_max)
