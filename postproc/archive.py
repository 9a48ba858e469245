"""A study's compact, committed form (results/<study>/) and its way back into runs/<study>/.

    python3 -m postproc.archive pack runs/<study> results/<study> [--max-mb 50]
    python3 -m postproc.archive unpack results/<study> runs/<study> [--only FILE]

Run outputs (runs/) are git-ignored and a paper-scene study is tens of GB with
its checkpoints; its archive is what the figures and the report read, small
enough to commit, so that the study survives a move to a fresh machine.

pack writes, for every usable run (postproc.runs: finished, or running with
rows; a failed run is not packed), a folder of the same name with
- run.json.gz: run.json's bytes, gzipped with mtime 0 (lossless; a
  consolidated run's record of its consolidation, a row per inertial time,
  makes its run.json 130 kB; an archive packed before this holds run.json as
  is, read alike and rewritten at its next pack);
- timeseries.csv.gz: the csv's bytes, gzipped with mtime 0 (lossless);
- snapshots/gamma_<g>.npz (but in WITHOUT_SNAPSHOTS: studies whose reports
  read none) reduced to runfolder.ARCHIVED_KEYS: the scalars,
  radii as float32, bonds in the smallest unsigned and cluster_id in the
  smallest signed integer type that holds them. No cluster_id.npy: every
  snapshot carries cluster_id, which Run.cluster_id reads when the file is
  absent. The fields (positions, disk_stress: float32) are kept only in
  field_carriers: per rate, variant and snapshot strain, the lowest seed that
  has that snapshot, which is the run fig2_snapshots and fig5_stress_field
  pick (they take the lowest seed whose snapshot holds the fields), and there
  only what those figures draw (figure_fields: the positions at Fig. 2's
  strains and at the run's last snapshot, both fields at Fig. 5's); kept
  where the snapshot has them, so that packing an unpacked study gives its
  archive back. A study of WITHOUT_FIELDS (the time-step studies, whose
  readings take the snapshots' bonds and never a field) keeps none. A study of EVERY_RUN_FIELDS keeps the fields it names in every
  run at the strains it names (its report reads each run's scene from them).
Checkpoints, logs, run files, vtk and the other snapshot arrays are not
packed. Every file is byte-deterministic (gzip mtime 0; npz members with a
fixed date and mode, in a fixed order), so packing twice gives the same
bytes, and a file is written only when its bytes change. A run whose
archived run.json and time series match its folder's, with the same
snapshots carrying the same fields, is not read again. The archive's total
size is printed; over --max-mb (10^6 bytes) nothing is written and pack
exits 2 with one line.

unpack copies every archived run absent from runs/<study>/ there (a present
folder is never touched), with run.json and timeseries.csv decompressed (the run-folder
format, which the Makefile's figure target watches), and writes the sweep's
stamp (.done-gamma<gamma_max>) of each finished run, so that `make sweep`
sees it done and leaves it out (yade_scripts/lib/sweeps/). An unpacked run
has no checkpoint: a larger gamma_max cannot extend it, and an unpacked
partial run would be started again from gamma = 0 by the sweep. With --only
(a file of run names) it copies just those: another study's runs that a table
shares (the slow studies' runs are their time-step studies' largest dt).
"""
import argparse
import fnmatch
import gzip
import io
import math
import shutil
import sys
import zipfile
from pathlib import Path

import numpy as np

from postproc.base import paths
from postproc.estimates import FIELD_STRAIN, PANEL_STRAINS
from postproc.base.runfolder import (ARCHIVED_KEYS, ARCHIVED_SCALARS, FIELD_KEYS, RUN_JSON_ARCHIVED, SNAPSHOTS,
                                TIMESERIES_ARCHIVED, RunFolder)
from postproc.runs import SkippedFolder, read_run, scan_study, usable_runs

DEFAULT_MAX_MB = 50.0
MB = 1e6
KB = 1e3
FLOAT_KEYS = ("radii",) + FIELD_KEYS        # stored as float32: drawn and summed, not integrated further
# {study: ({snapshot strain, ...}, fields)}: every run of the study keeps these fields there
# (cluster_fraction: each run's disk positions at gamma 0, from which postproc.first_contact dates the
# clusters' first touches)
EVERY_RUN_FIELDS = {"cluster_fraction": ((0.0,), ("positions",))}
# studies whose reports and figures read the time series and run.json only (postproc.studies.pressure):
# their archives keep no snapshot
WITHOUT_SNAPSHOTS = ("pressure_anchor", "pressure_anchor_arms", "pressure_crushable")
# study-name patterns whose reports read the snapshots' bonds, radii and cluster ids but no field (the
# time-step studies: postproc.accuracy's readings; no figure of theirs draws a scene): no run keeps fields
WITHOUT_FIELDS = ("accuracy_dt*",)
# the zip members' date and mode: fixed, so that the bytes depend on the arrays only
ZIP_DATE = (1980, 1, 1, 0, 0, 0)
ZIP_MODE = 0o644 << 16
COMPRESS_LEVEL = 9
# written as each npz's zip comment: an archive packed by another version of this module is repacked
FORMAT_TAG = b"postproc.archive snapshot format 1"


class ArchiveError(ValueError):
    """Input that cannot be packed or unpacked (one line, exit 2)."""


# ---------------------------------------------------------------- deterministic files

def smallest_integer_type(values, unsigned):
    """The smallest integer dtype holding every value (uint8/16/32/64 or int8/16/32/64)."""
    values = np.asarray(values)
    low, high = (int(values.min()), int(values.max())) if values.size else (0, 0)
    if unsigned and low < 0:
        raise ArchiveError(f"negative value {low} where indices are expected")
    kinds = (np.uint8, np.uint16, np.uint32, np.uint64) if unsigned else (np.int8, np.int16, np.int32, np.int64)
    return next(k for k in kinds if np.iinfo(k).min <= low and high <= np.iinfo(k).max)


def reduced_snapshot(arrays, with_fields):
    """The archived arrays of one snapshot, in ARCHIVED_KEYS order (of the fields, those named in
    with_fields: a tuple, or True for all of them)."""
    fields = FIELD_KEYS if with_fields is True else tuple(with_fields or ())
    out = {}
    for key in ARCHIVED_KEYS:
        if key in FIELD_KEYS and key not in fields:
            continue
        value = np.asarray(arrays[key])
        if key in FLOAT_KEYS:
            value = value.astype(np.float32)
        elif key == "bonds":
            value = value.astype(smallest_integer_type(value, unsigned=True))
        elif key == "cluster_id":
            value = value.astype(smallest_integer_type(value, unsigned=False))
        elif key not in ARCHIVED_SCALARS:
            raise ArchiveError(f"no archived type for snapshot key {key}")
        out[key] = np.array(value, order="C")  # not ascontiguousarray: it makes scalars 1-d
    return out


def npz_bytes(arrays):
    """An .npz (readable by np.load) whose bytes depend only on the arrays and their order."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for key, value in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, value, allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = ZIP_MODE
            archive.writestr(info, member.getvalue(), compresslevel=COMPRESS_LEVEL)
        archive.comment = FORMAT_TAG
    return buffer.getvalue()


def gzip_bytes(data):
    """gzip of data with mtime 0 and no file name in its header: the same bytes every time."""
    return gzip.compress(data, compresslevel=COMPRESS_LEVEL, mtime=0)


# ---------------------------------------------------------------- pack

def field_carriers(runs, every_run=((), ())):
    """{(run name, snapshot strain): the fields the archive keeps there}.

    Per (log_rate, variant, snapshot strain), the first run in (seed, name)
    order that has the snapshot keeps the fields the field figures draw there
    (figure_fields): the run they pick. With every run holding every snapshot,
    that is the lowest seed of each rate and variant. every_run = (strains,
    fields): at those strains every other run keeps those fields.
    """
    strains, fields = every_run
    carriers, taken = {}, set()
    for run in sorted(runs, key=lambda r: (r.rate, r.seed, r.name)):
        own = run.snapshot_strains()
        for strain in own:
            group = (run.log_rate, run.config.get("variant"), strain)
            if group not in taken:
                taken.add(group)
                kept = figure_fields(strain, own[-1])
            elif any(same_strain(strain, s) for s in strains):
                kept = tuple(k for k in FIELD_KEYS if k in fields)
            else:
                continue
            if kept:
                carriers[run.name, strain] = kept
    return carriers


def same_strain(a, b):
    return abs(a - b) < 1e-9


def figure_fields(strain, last):
    """The fields a carrier keeps of its snapshot at this strain (its last snapshot's: last), in
    FIELD_KEYS order: Fig. 2 draws the positions at estimates.PANEL_STRAINS and at the last
    snapshot, Fig. 5 the positions and disk_stress at estimates.FIELD_STRAIN (the report's stress
    consistency rows read disk_stress where it is kept)."""
    keys = set()
    if any(same_strain(strain, s) for s in PANEL_STRAINS) or same_strain(strain, last):
        keys.add("positions")
    if same_strain(strain, FIELD_STRAIN):
        keys.update(("positions", "disk_stress"))
    return tuple(k for k in FIELD_KEYS if k in keys)


def keeps_no_fields(study):
    """Whether the archive of this study (its folder name) keeps no field in any run."""
    return any(fnmatch.fnmatchcase(study, pattern) for pattern in WITHOUT_FIELDS)


def keeps_fields(run, strain, carriers):
    """The fields the archive keeps of this snapshot (a tuple, () for none): a carrier's, when it has
    them (a study unpacked from an archive has them only where the archive kept them)."""
    keys = carriers.get((run.name, strain), ())
    return keys if keys and run.has_fields(strain, keys) else ()


def archived_snapshots(run, snapshots):
    """{strain: path} of the run's snapshots its archive keeps ({} where the study keeps none)."""
    return run.snapshot_files() if snapshots else {}


def archived_files(run, carriers, snapshots=True):
    """{relative path: bytes} of a run's archived folder (snapshots: whether it keeps them)."""
    files = {RUN_JSON_ARCHIVED: gzip_bytes(run.folder.run_json_bytes()),
             TIMESERIES_ARCHIVED: gzip_bytes(run.folder.timeseries_bytes())}
    for strain, path in archived_snapshots(run, snapshots).items():
        with_fields = keeps_fields(run, strain, carriers)
        with np.load(path) as npz:
            missing = [k for k in ARCHIVED_KEYS if k not in npz.files and (k in with_fields or k not in FIELD_KEYS)]
            if missing:
                raise ArchiveError(f"{path}: lacks {missing}")
            arrays = reduced_snapshot(npz, with_fields)
        files[f"{SNAPSHOTS}/{path.name}"] = npz_bytes(arrays)
    return files


def up_to_date(run, target, carriers, snapshots=True):
    """Whether target already holds this run as pack would write it, judged without reading
    the run's snapshots: same run.json and time series, same snapshots with the same fields,
    written in this module's format (FORMAT_TAG), and no file pack would not write."""
    archived = RunFolder(target)
    if archived.run_json.is_file() or not archived.run_json_archived.is_file() or \
            archived.run_json_archived.read_bytes() != gzip_bytes(run.folder.run_json_bytes()):
        return False
    if not archived.timeseries_archived.is_file() or \
            archived.timeseries_archived.read_bytes() != gzip_bytes(run.folder.timeseries_bytes()):
        return False
    present = sorted(p.name for p in archived.snapshots.glob("*.npz")) if archived.snapshots.is_dir() else []
    if present != sorted(p.name for p in archived_snapshots(run, snapshots).values()):
        return False
    for strain, path in archived_snapshots(run, snapshots).items():
        try:
            with zipfile.ZipFile(archived.snapshots / path.name) as npz:
                names = [Path(n).stem for n in npz.namelist()]
                comment = npz.comment
        except zipfile.BadZipFile:
            return False                     # a damaged archived file is written again
        if comment != FORMAT_TAG or tuple(k for k in FIELD_KEYS if k in names) != keeps_fields(run, strain, carriers):
            return False
    return True


def folder_bytes(folder):
    return sum(p.stat().st_size for p in Path(folder).rglob("*") if p.is_file())


def reached(folder):
    """The last strain an archived (or any) run folder recorded; -inf if it cannot be read."""
    run = read_run(folder)
    return -math.inf if isinstance(run, SkippedFolder) else run.gamma_end


def archived_runs(archive_dir):
    """The run folders of an archive (sub-folders holding a run.json), by name."""
    archive_dir = Path(archive_dir)
    if not archive_dir.is_dir():
        return {}
    return {p.name: p for p in sorted(archive_dir.iterdir()) if RunFolder(p).readable_run_json.is_file()}


def write_if_changed(path, data):
    """Write bytes unless the file already holds them; True if written."""
    if path.is_file() and path.read_bytes() == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    tmp.replace(path)
    return True


def pack(study_dir, archive_dir, max_mb=DEFAULT_MAX_MB, only=None):
    """Pack the usable runs of study_dir into archive_dir; returns the summary dict.

    Raises ArchiveError, having written nothing, when the archive would exceed max_mb.
    Archived runs whose folder is in the study but no longer usable (failed) are
    removed; archived runs absent from the study are kept and listed, and so is an archived run
    that reached further than its folder's run under way (a line run again from gamma 0, e.g. to a
    raised gamma_max on a machine without its checkpoint), until that run passes it. With only (a set
    of run names: the study's table lines), a run not named is neither packed nor kept:
    a table line whose parameters changed names a new run, and its old run must not
    stand in the archive beside it.
    """
    study_dir, archive_dir = Path(study_dir), Path(archive_dir)
    if study_dir.resolve() == archive_dir.resolve():
        raise ArchiveError(f"{archive_dir}: the archive cannot be the study folder itself")
    try:
        runs, _ = scan_study(study_dir)
    except FileNotFoundError as error:
        raise ArchiveError(str(error)) from None
    existing = archived_runs(archive_dir)
    not_listed = set() if only is None else ({r.name for r in runs} | set(existing)) - set(only)
    runs = [r for r in runs if r.name not in not_listed]
    used = usable_runs(runs)
    if not used:
        raise ArchiveError(f"{study_dir}: no usable run to pack (of {len(runs)} read)")
    behind = sorted(r.name for r in used if not r.finished and r.name in existing
                    and reached(existing[r.name]) > r.gamma_end)
    used = [r for r in used if r.name not in behind]
    carriers = {} if keeps_no_fields(archive_dir.name) else \
        field_carriers(used, EVERY_RUN_FIELDS.get(archive_dir.name, ((), ())))
    snapshots = archive_dir.name not in WITHOUT_SNAPSHOTS
    source_names = {p.name for p in study_dir.iterdir() if p.is_dir()} - not_listed
    used_names = {r.name for r in used}
    dropped = sorted(n for n in existing if n in source_names and n not in used_names and n not in behind)
    unlisted = sorted(n for n in existing if n in not_listed)
    absent = sorted(n for n in existing if (n not in source_names or n in behind) and n not in not_listed)
    planned, sizes, snapshot_sizes, with_fields = {}, {}, {True: [], False: []}, set()
    for run in used:
        target = archive_dir / run.name
        if up_to_date(run, target, carriers, snapshots):
            files = {str(p.relative_to(target)): p.stat().st_size for p in target.rglob("*") if p.is_file()}
        else:
            planned[run.name] = archived_files(run, carriers, snapshots)
            files = {name: len(data) for name, data in planned[run.name].items()}
        sizes[run.name] = sum(files.values())
        for strain, path in archived_snapshots(run, snapshots).items():
            kept = keeps_fields(run, strain, carriers)
            snapshot_sizes[bool(kept)].append(files[f"{SNAPSHOTS}/{path.name}"])
            if kept:
                with_fields.add(run.name)
    total = sum(sizes.values()) + sum(folder_bytes(existing[n]) for n in absent)
    if total > max_mb * MB:
        raise ArchiveError(f"{archive_dir}: the archive would be {total / MB:.1f} MB, over the budget of "
                           f"{max_mb:g} MB (--max-mb); nothing written")
    written = 0
    for name, files in planned.items():
        target = archive_dir / name
        keep = set(files)
        for stale in (p for p in target.rglob("*") if p.is_file()) if target.is_dir() else ():
            if str(stale.relative_to(target)) not in keep:
                stale.unlink()
        if (target / SNAPSHOTS).is_dir() and not any((target / SNAPSHOTS).iterdir()):
            (target / SNAPSHOTS).rmdir()
        written += sum(write_if_changed(target / rel, data) for rel, data in files.items())
    for name in dropped + unlisted:
        shutil.rmtree(existing[name])
    return dict(runs=len(used), with_fields=len(with_fields), repacked=sorted(planned),
                files_written=written, dropped=dropped, absent=absent, total_bytes=total,
                unlisted=unlisted, left_out=sorted(not_listed - set(existing)), behind=behind,
                run_bytes=sizes, snapshot_bytes=snapshot_sizes, skipped=len(runs) - len(used))


def describe_pack(archive_dir, result, max_mb):
    n_runs = result["runs"]
    lines = [f"{paths.display(archive_dir)}: {n_runs} runs packed ({result['skipped']} not usable, not packed), "
             f"{len(result['repacked'])} (re)written ({result['files_written']} files), "
             f"{n_runs - len(result['repacked'])} unchanged"]
    for with_fields, label in ((True, "with fields (positions, disk_stress)"), (False, "without fields")):
        found = result["snapshot_bytes"][with_fields]
        if found:
            lines.append(f"  snapshots {label}: {len(found)}, {np.mean(found) / KB:.1f} kB each on average")
    lines.append(f"  per run: {np.mean(list(result['run_bytes'].values())) / KB:.1f} kB on average "
                 f"({result['with_fields']} runs carry fields)")
    if result["dropped"]:
        lines.append(f"  removed {len(result['dropped'])} archived run(s) no longer usable: "
                     f"{', '.join(result['dropped'])}")
    if result.get("unlisted"):
        lines.append(f"  removed {len(result['unlisted'])} archived run(s) no line of the table names: "
                     f"{', '.join(result['unlisted'])}")
    if result.get("left_out"):
        lines.append(f"  left out {len(result['left_out'])} run folder(s) no line of the table names: "
                     f"{', '.join(result['left_out'])}")
    behind = set(result.get("behind", ()))
    if behind:
        lines.append(f"  kept {len(behind)} archived run(s) that reached further than their run under way: "
                     f"{', '.join(sorted(behind))}")
    elsewhere = [n for n in result["absent"] if n not in behind]
    if elsewhere:
        lines.append(f"  kept {len(elsewhere)} archived run(s) absent from the study folder: {', '.join(elsewhere)}")
    lines.append(f"archive total: {result['total_bytes'] / MB:.2f} MB (budget {max_mb:g} MB)")
    return "\n".join(lines)


# ---------------------------------------------------------------- unpack

def unpack(archive_dir, study_dir, only=None):
    """Copy the archived runs absent from study_dir there (with only, a set of names: just those);
    stamp the finished ones done.

    Returns (copied, present, stamped): run names copied, names left alone, stamps written.
    """
    archive_dir, study_dir = Path(archive_dir), Path(study_dir)
    runs = archived_runs(archive_dir)
    if not runs:
        raise ArchiveError(f"{archive_dir}: no archived run")
    runs = {name: source for name, source in runs.items() if only is None or name in only}
    study_dir.mkdir(parents=True, exist_ok=True)
    copied, present, stamped = [], [], []
    for name, source in runs.items():
        target = study_dir / name
        if target.exists():
            present.append(name)
            continue
        tmp = study_dir / f".{name}.unpacking"  # renamed at the end: never a half-copied run folder
        shutil.rmtree(tmp, ignore_errors=True)
        shutil.copytree(source, tmp)
        archived = RunFolder(tmp)
        for packed, plain in ((archived.run_json_archived, archived.run_json),
                              (archived.timeseries_archived, archived.timeseries)):
            if packed.is_file():
                plain.write_bytes(gzip.decompress(packed.read_bytes()))
                packed.unlink()
        tmp.rename(target)
        copied.append(name)
    for name in copied:
        run = read_run(study_dir / name)
        if isinstance(run, SkippedFolder):
            raise ArchiveError(f"{run.path}: {run.reason}")
        if run.finished:
            stamp = run.folder.done_stamp(run.gamma_max)
            stamp.touch()
            stamped.append(stamp)
    return copied, present, stamped


# ---------------------------------------------------------------- command line

def read_names(path):
    """The run names of a file, one per line (sweep.py names TABLE writes it)."""
    try:
        return {line.strip() for line in Path(path).read_text().splitlines() if line.strip()}
    except OSError as error:
        raise ArchiveError(f"--only {path}: {error.strerror}") from None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = p.add_subparsers(dest="command", required=True)
    pk = commands.add_parser("pack", help="runs/<study> -> results/<study>")
    pk.add_argument("study", help="the study folder, runs/<study>")
    pk.add_argument("archive", help="the archive folder, results/<study>")
    pk.add_argument("--max-mb", type=float, default=DEFAULT_MAX_MB,
                    help="refuse (exit 2, nothing written) above this size in 10^6 bytes (default %(default)s)")
    pk.add_argument("--only", metavar="FILE",
                    help="a file of run names, one per line (the study table's: sweep.py names TABLE): "
                         "other runs are not packed, and archived ones are removed")
    up = commands.add_parser("unpack", help="results/<study> -> runs/<study> (only runs absent there)")
    up.add_argument("archive", help="the archive folder, results/<study>")
    up.add_argument("study", help="the study folder, runs/<study>")
    up.add_argument("--only", metavar="FILE",
                    help="a file of run names, one per line (another table's: sweep.py names TABLE): "
                         "only these are unpacked")
    args = p.parse_args(argv)
    try:
        only = read_names(args.only) if args.only else None
        if args.command == "pack":
            result = pack(args.study, args.archive, args.max_mb, only)
            print(describe_pack(args.archive, result, args.max_mb))
        else:
            copied, present, stamped = unpack(args.archive, args.study, only)
            partial = len(copied) - len(stamped)
            print(f"{paths.display(args.study)}: {len(copied)} run(s) unpacked, {len(stamped)} stamped done, "
                  f"{len(present)} already present (left alone)"
                  + (f"; {partial} partial run(s) unpacked without a checkpoint: a sweep starts them again"
                     if partial else ""))
    except ArchiveError as error:
        print(f"archive: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
