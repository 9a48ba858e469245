"""Reading a study: the run folders written by yade_scripts/shear_run.py.

A study is a folder (runs/<study>/) whose sub-folders are runs; each run folder
is in the format of postproc/base/runfolder.py (run.json: frozen configuration and
status; timeseries.csv: one row per 0.01 of strain; snapshots/gamma_<g>.npz),
whose names are taken from there, or in its archived form (results/<study>/:
timeseries.csv.gz, snapshots without some arrays; see Run.has_fields).
Nothing here writes into a run folder: raw outputs are only read.

Which runs a figure may use (see Run.usable):
- status "finished": used;
- status "running" with at least two rows: used and marked partial (a study
  still in progress; figures and the report say how many were partial);
- status "failed: ...": not used (a run is declared failed when its overlaps
  or kinetic energy blew up, so its last rows are not trustworthy).
"""
import json
import math
import re
import warnings
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

import numpy as np
import pandas as pd

from postproc.base import paths
from postproc.base.runfolder import FIELD_KEYS, PRESSURE_COLUMNS, RUN_JSON, SNAPSHOT_NAME, TIMESERIES_COLUMNS, RunFolder
# a snapshot file is named after its target strain; a request matches it when
# closer than this (the targets of one run are at least 0.1 apart)
SNAPSHOT_TOLERANCE = 0.05
# a partial run needs this many rows to give a strain range at all
MIN_PARTIAL_ROWS = 2


class RunFolderWarning(UserWarning):
    """A folder of a study that is not a readable run (it is skipped)."""


@dataclass(frozen=True)
class SkippedFolder:
    """A sub-folder of a study that load_study could not read, and why."""
    path: Path
    reason: str


@dataclass
class Run:
    """One run folder: its configuration and status (run.json), time series and snapshots."""
    name: str
    path: Path
    info: dict
    timeseries: pd.DataFrame
    timeseries_notes: list = field(default_factory=list)

    @property
    def config(self):
        return self.info["config"]

    @property
    def status(self):
        return str(self.info.get("status", "unknown"))

    @property
    def finished(self):
        return self.status == "finished"

    @property
    def failed(self):
        return self.status.startswith("failed")

    @property
    def partial(self):
        """Used although not finished (a study in progress)."""
        return self.usable and not self.finished

    @property
    def usable(self):
        if self.finished:
            return len(self.timeseries) > 0
        return not self.failed and len(self.timeseries) >= MIN_PARTIAL_ROWS

    @property
    def rate(self):
        """The reduced shear rate gamma_dot* of the run."""
        return float(self.config["shear_rate"])

    @property
    def log_rate(self):
        return round(math.log10(self.rate), 2)

    @property
    def seed(self):
        return int(self.config.get("seed", self.info.get("seed", -1)))

    @property
    def scene(self):
        return str(self.config.get("scene", ""))

    @property
    def preset(self):
        """The scene preset, from the scene file name <preset>_seed<NN>.npz."""
        return scene_preset(self.scene)

    @property
    def gamma_end(self):
        """The last strain recorded in the time series (nan with no row)."""
        return float(self.timeseries["gamma"].iloc[-1]) if len(self.timeseries) else float("nan")

    @property
    def gamma_reached(self):
        return float(self.info.get("gamma_reached", self.gamma_end))

    @property
    def gamma_max(self):
        return float(self.config.get("gamma_max", float("nan")))

    @property
    def wall_time_s(self):
        return float(self.info.get("wall_time_s", float("nan")))

    @property
    def record_interval(self):
        return float(self.config.get("record_interval", 0.01))

    def column(self, name):
        """A time-series column as a float array."""
        return self.timeseries[name].to_numpy(dtype=float)

    @property
    def folder(self):
        """The paths of the run folder (postproc/base/runfolder.py)."""
        return RunFolder(self.path)

    @cached_property
    def cluster_id(self):
        """Initial cluster of each disk (cluster_id.npy, else from the first snapshot)."""
        path = self.folder.cluster_id
        if path.exists():
            return np.load(path)
        strains = self.snapshot_strains()
        if strains:
            return self.snapshot(strains[0], keys=("cluster_id",))["cluster_id"]
        return None

    @property
    def n_disks(self):
        ids = self.cluster_id
        return None if ids is None else int(len(ids))

    @property
    def n_clusters(self):
        ids = self.cluster_id
        return None if ids is None else int(np.unique(ids).size)

    def snapshot_files(self):
        """{target strain: path} of the complete snapshot files (temporary files ignored)."""
        folder = self.folder.snapshots
        found = {}
        if folder.is_dir():
            for path in folder.iterdir():
                match = SNAPSHOT_NAME.match(path.name)
                if match:
                    try:
                        found[float(match["gamma"])] = path
                    except ValueError:
                        continue
        return dict(sorted(found.items()))

    def snapshot_strains(self):
        """Target strains of the available snapshots, increasing."""
        return list(self.snapshot_files())

    def nearest_snapshot_strain(self, gamma, tolerance=SNAPSHOT_TOLERANCE):
        """The available snapshot target nearest to gamma, or None if none is within tolerance."""
        strains = self.snapshot_strains()
        if not strains:
            return None
        best = min(strains, key=lambda g: abs(g - gamma))
        return best if abs(best - gamma) <= tolerance else None

    def snapshot(self, gamma, keys=None, tolerance=SNAPSHOT_TOLERANCE):
        """The snapshot nearest to the target strain gamma as a dict of arrays, or None.

        None when the run has no snapshot within `tolerance` of gamma (pass
        math.inf for the nearest one whatever its strain). keys: load only
        these arrays (all by default); 0-d arrays come back as floats.
        """
        target = self.nearest_snapshot_strain(gamma, tolerance)
        if target is None:
            return None
        with np.load(self.snapshot_files()[target]) as npz:
            names = npz.files if keys is None else list(keys)
            missing = [k for k in names if k not in npz.files]
            if missing:
                raise KeyError(f"{self.path}: snapshot gamma={target:g} lacks {missing}")
            data = {k: npz[k] for k in names}
        data = {k: (float(v) if v.ndim == 0 and v.dtype.kind == "f" else v) for k, v in data.items()}
        data.setdefault("target_gamma", target)
        return data

    def snapshot_keys(self, gamma, tolerance=SNAPSHOT_TOLERANCE):
        """The array names of the snapshot nearest to gamma (empty if none within tolerance)."""
        target = self.nearest_snapshot_strain(gamma, tolerance)
        if target is None:
            return ()
        with np.load(self.snapshot_files()[target]) as npz:  # reads the zip directory only
            return tuple(npz.files)

    def has_fields(self, gamma, keys=FIELD_KEYS, tolerance=SNAPSHOT_TOLERANCE):
        """Whether the snapshot nearest to gamma holds these per-disk fields: every snapshot
        of a run folder does, an archived one only in the runs the archive keeps them for."""
        found = self.snapshot_keys(gamma, tolerance)
        return bool(found) and all(k in found for k in keys)

    @property
    def disk_stress_without_dashpots(self):
        """Whether the snapshots' disk_stress lacks the dashpots' share of the stress the time series has:
        the compiled dashpot laws (variant dashpot_engine = "compiled", make plugin) keep no per-pair
        forces (yade_scripts/lib/law/dashpots.py, CompiledDashpots). False for a run without that record."""
        variant = self.info.get("physics", {}).get("variant", {})
        return (variant.get("dashpot_engine") == "compiled"
                and bool(variant.get("bond_dashpots") or variant.get("contact_dashpot")))

    def describe(self):
        """One line for logs: name, rate, seed, status, rows, strain reached."""
        return (f"{self.name}: rate 10^{self.log_rate:g}, seed {self.seed}, {self.status}, "
                f"{len(self.timeseries)} rows, gamma {self.gamma_end:.3g}")


def scene_preset(scene_path):
    """'scenes/demo_seed00.npz' -> 'demo' (the stem without its _seed<NN> tail)."""
    stem = Path(scene_path).stem
    return re.sub(r"_seed\d+$", "", stem) if stem else "unknown"


def read_timeseries(path):
    """timeseries.csv (or its .gz) as a DataFrame of complete rows with strictly increasing strain.

    A run still being written may end in a half-written line, and a resumed
    run rewrites its file; such rows are dropped here (in memory only, the
    file is not touched). Returns (frame, notes) with a note per kind of
    dropped row.
    """
    frame = pd.read_csv(path, on_bad_lines="skip")
    missing = [c for c in TIMESERIES_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"columns {missing} missing")
    notes = []
    # a constant-pressure run's columns ride along; its mu is nan while Pyy <= 0, so only today's decide
    extra = [c for c in PRESSURE_COLUMNS if c in frame.columns]
    numeric = frame[list(TIMESERIES_COLUMNS) + extra].apply(pd.to_numeric, errors="coerce")
    complete = numeric[list(TIMESERIES_COLUMNS)].notna().all(axis=1)
    if not complete.all():
        notes.append(f"{int((~complete).sum())} incomplete row(s) dropped")
    numeric = numeric[complete]
    # keep rows whose strain exceeds every earlier one
    gamma = numeric["gamma"].to_numpy()
    increasing = gamma > np.maximum.accumulate(np.concatenate([[-np.inf], gamma[:-1]]))
    if not increasing.all():
        notes.append(f"{int((~increasing).sum())} row(s) with non-increasing strain dropped")
    numeric = numeric[increasing].reset_index(drop=True)
    for name in ("step", "intact_bonds", "fragments", "largest_fragment", "bonds_broken"):
        numeric[name] = numeric[name].astype(np.int64)
    return numeric, notes


def read_run(folder):
    """A Run from a folder, or a SkippedFolder saying why it cannot be read."""
    folder = Path(folder)
    files = RunFolder(folder)
    absent = [p.name for p in (files.readable_run_json, files.readable_timeseries) if not p.is_file()]
    if absent:
        return SkippedFolder(folder, "no " + " and no ".join(absent))
    try:
        info = files.info()
        float(info["config"]["shear_rate"])
    except (json.JSONDecodeError, KeyError, TypeError, ValueError, EOFError, OSError) as error:
        return SkippedFolder(folder, f"{RUN_JSON} unreadable ({type(error).__name__}: {error})")
    try:
        frame, notes = read_timeseries(files.readable_timeseries)
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, EOFError, OSError) as error:
        # EOFError, OSError: a truncated or corrupt timeseries.csv.gz
        return SkippedFolder(folder, f"{files.readable_timeseries.name} unreadable ({error})")
    return Run(folder.name, folder, info, frame, notes)


def scan_study(study_dir):
    """(runs, skipped): every sub-folder of the study read as a Run or set aside.

    Files beside the run folders and the sweep's own folders (run files,
    logs) are ignored silently; other sub-folders that are not runs are
    returned in `skipped`. Runs are sorted by rate, then seed.
    """
    study_dir = Path(study_dir)
    if not study_dir.is_dir():
        raise FileNotFoundError(f"no study folder {study_dir}")
    runs, skipped = [], []
    sweep_folders = {paths.STUDY_CONFIGS, paths.STUDY_LOGS}
    for folder in sorted(p for p in study_dir.iterdir() if p.is_dir() and p.name not in sweep_folders):
        result = read_run(folder)
        (skipped if isinstance(result, SkippedFolder) else runs).append(result)
    runs.sort(key=lambda r: (r.rate, r.seed, r.name))
    return runs, skipped


def load_study(study_dir):
    """Every readable run of a study (sorted by rate and seed), warning about the rest.

    One RunFolderWarning lists all the skipped folders and their reasons.
    """
    runs, skipped = scan_study(study_dir)
    if skipped:
        listing = "; ".join(f"{s.path.name}: {s.reason}" for s in skipped)
        warnings.warn(f"{study_dir}: skipped {len(skipped)} folder(s) that are not runs: {listing}",
                      RunFolderWarning, stacklevel=2)
    return runs


def usable_runs(runs, finished_only=False):
    """The runs figures may use: finished ones, plus partial ones unless finished_only."""
    return [r for r in runs if r.usable and (r.finished or not finished_only)]


def group_by(runs, key):
    """{key(run): [runs]} in the order the runs come (e.g. key = lambda r: r.config["variant"])."""
    groups = {}
    for run in runs:
        groups.setdefault(key(run), []).append(run)
    return groups


def group_by_rate(runs):
    """{log_rate: [runs]} with rates increasing (slowest first) and runs sorted by seed."""
    groups = {}
    for run in sorted(runs, key=lambda r: (r.rate, r.seed, r.name)):
        groups.setdefault(run.log_rate, []).append(run)
    return dict(sorted(groups.items()))


@dataclass
class Study:
    """A study folder read for analysis: all runs, the skipped folders, the used runs by rate."""
    path: Path
    runs: list
    skipped: list
    used: list
    by_rate: dict
    finished_only: bool = False

    @property
    def name(self):
        return study_name(self.path)


def study_name(study_dir):
    """The study's name: its folder's name (runs/demo -> demo)."""
    return Path(study_dir).resolve().name


def open_study(study_dir, finished_only=False):
    """The study's runs and the usable ones grouped by rate (see usable_runs); skipped folders printed."""
    runs, skipped = scan_study(study_dir)
    for s in skipped:
        print(f"warning: {s.path} skipped: {s.reason}")
    used = usable_runs(runs, finished_only)
    return Study(Path(study_dir), runs, skipped, used, group_by_rate(used), finished_only)


def one_scene(study, preset=None):
    """(the study narrowed to one scene preset, the presets left out): a study of rates is read
    scene by scene, since pooling a 9000- and a 30 000-disk scene per rate mixes two systems.
    preset names the scene; without it a study of one scene is kept whole, and one of several
    reads the scene with the most usable runs (ties: the first by name)."""
    by_preset = group_by(study.used, lambda r: r.preset)
    if preset is None:
        if len(by_preset) <= 1:
            return study, []
        preset = max(sorted(by_preset), key=lambda p: len(by_preset[p]))
    elif preset not in {r.preset for r in study.runs}:
        raise SystemExit(f"{study.path}: no run of the scene preset {preset!r} "
                         f"(it holds {', '.join(sorted({r.preset for r in study.runs})) or 'none'})")
    elif preset not in by_preset:
        # fail here, not deep in a figure that finds no rows
        raise SystemExit(f"{study.path}: no usable run of the scene preset {preset!r} "
                         f"({'none finished' if study.finished_only else 'none has a usable record'})")
    used = by_preset[preset]
    narrowed = replace(study, runs=[r for r in study.runs if r.preset == preset], used=used, by_rate=group_by_rate(used))
    return narrowed, sorted(set(by_preset) - {preset})


def newest_finish(study):
    """When the study's last run finished, from the runs' records: the report's date, the same
    whenever and wherever it is redrawn (an archived study's report equals the committed one)."""
    stamps = [r.info.get("finished") for r in study.runs if isinstance(r.info.get("finished"), str)]
    return max(stamps) if stamps else "never"
