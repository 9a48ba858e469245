"""A study's archive (postproc/archive.py) on a tiny synthetic study: deterministic bytes,
what it keeps, the figures and report from it, the budget, and unpacking into a sweep.

The study comes from postproc/synthetic_study.py: two rates x seeds 0, 1 finished, plus a
running (partial, usable) run and a failed one, which must not be packed.
"""
import gzip
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import uuid
import zipfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402
from test_readings import ARMS, K_FACTOR, relabel  # noqa: E402

from postproc import accuracy, archive, cli, report  # noqa: E402
from postproc.base import paths  # noqa: E402
from postproc.base.runfolder import FIELD_KEYS, RUN_JSON_ARCHIVED, TIMESERIES_ARCHIVED, RunFolder  # noqa: E402
from postproc.figures import all as all_figures, fig2_snapshots, fig5_stress_field  # noqa: E402
from postproc.runs import open_study, read_run  # noqa: E402
from postproc.stress_field import smoothed_field  # noqa: E402
from postproc.studies import readings  # noqa: E402
from yade_scripts.lib.sweeps import executors  # noqa: E402
from yade_scripts.lib.sweeps import tables  # noqa: E402

RATES = (-3.0, -2.5)
SMALL = dict(log_rates=RATES, seeds=(0, 1), n_disks=200, n_clusters=4, n_rows=501, gamma_max=5.0,
             snapshot_strains=(0.0, 0.5, 1.0, 5.0), stress_noise=0.0)
N_BOOT = 50
# float32 keeps 24 significant bits: each stored value is within 2^-24 of itself
# relatively, so a sum of n float32 values is within 2^-24 sum|x_i| of the float64 sum;
# twice that bounds the float64 summation's own rounding, which differs between the two
FLOAT32_BOUND = 2.0 ** -23


def files_of(folder):
    """{relative path: bytes} of every file under folder."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runs") / "tiny_archive"
    write_synthetic_study(folder, **SMALL)
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-3.0,), "seeds": (2,), "status": "running"})
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-2.5,), "seeds": (3,), "status": "failed: overlap"})
    run = folder / "synthetic_rate-3_seed00"
    # what a real run folder holds beside the outputs: never packed
    RunFolder(run).checkpoint(100).write_bytes(b"checkpoint")
    RunFolder(run).checkpoint_json.write_text("{}")
    RunFolder(run).vtk.mkdir()
    RunFolder(run).vtk_file(0.0).write_text("vtk")
    (folder / paths.STUDY_LOGS).mkdir()
    return folder


@pytest.fixture(scope="module")
def archive_dir(study_dir, tmp_path_factory):
    target = tmp_path_factory.mktemp("results") / study_dir.name
    archive.pack(study_dir, target)
    return target


def test_pack_twice_gives_the_same_bytes_and_rewrites_nothing(study_dir, archive_dir, tmp_path):
    again = tmp_path / study_dir.name
    archive.pack(study_dir, again)
    first, second = files_of(archive_dir), files_of(again)
    assert list(first) == list(second)
    assert [name for name in first if first[name] != second[name]] == []
    stamps = {p: p.stat().st_mtime_ns for p in again.rglob("*") if p.is_file()}
    result = archive.pack(study_dir, again)
    assert result["repacked"] == [] and result["files_written"] == 0
    assert {p: p.stat().st_mtime_ns for p in again.rglob("*") if p.is_file()} == stamps


def test_the_archive_keeps_what_the_readers_need_and_no_more(study_dir, archive_dir):
    names = sorted(p.name for p in archive_dir.iterdir())
    assert names == ["synthetic_rate-2.5_seed00", "synthetic_rate-2.5_seed01", "synthetic_rate-3_seed00",
                     "synthetic_rate-3_seed01", "synthetic_rate-3_seed02"]      # the failed seed 3 is not packed
    run = archive_dir / "synthetic_rate-3_seed00"
    assert sorted(str(p.relative_to(run)) for p in run.rglob("*") if p.is_file()) == [
        RUN_JSON_ARCHIVED, "snapshots/gamma_0.5.npz", "snapshots/gamma_0.npz", "snapshots/gamma_1.npz",
        "snapshots/gamma_5.npz", TIMESERIES_ARCHIVED]
    assert gzip.decompress((run / RUN_JSON_ARCHIVED).read_bytes()) == (study_dir / run.name / "run.json").read_bytes()
    for packed in (TIMESERIES_ARCHIVED, RUN_JSON_ARCHIVED):
        assert (run / packed).read_bytes()[4:8] == b"\0\0\0\0"                   # gzip mtime 0
    with zipfile.ZipFile(run / "snapshots/gamma_1.npz") as npz:
        assert {i.date_time for i in npz.infolist()} == {archive.ZIP_DATE}
    for name in names:
        seed = int(name[-2:])
        with np.load(archive_dir / name / "snapshots/gamma_1.npz") as snap:
            assert snap["radii"].dtype == np.float32 and snap["bonds"].dtype == np.uint8   # 200 disks
            assert snap["cluster_id"].dtype == np.int8 and snap["gamma"].shape == ()
            # fields only in the lowest seed of each rate (one variant here)
            assert all(k in snap.files for k in FIELD_KEYS) == (seed == 0), name
            if seed == 0:
                assert snap["positions"].dtype == np.float32 and snap["disk_stress"].dtype == np.float32
        with np.load(study_dir / name / "snapshots/gamma_1.npz") as original, \
                np.load(archive_dir / name / "snapshots/gamma_1.npz") as packed:
            assert np.array_equal(original["bonds"], packed["bonds"])
            assert np.array_equal(original["cluster_id"], packed["cluster_id"])


def test_a_carrier_keeps_only_the_fields_the_field_figures_draw(archive_dir):
    """Fig. 2 draws positions at gamma 0 and 1 and at the last snapshot (5 here), Fig. 5 positions and
    disk_stress at gamma 1: the lowest seed of each rate keeps those and nothing at gamma 0.5, the
    other seeds keep no field, and both figures still find what they draw."""
    wanted = {0.0: ["positions"], 0.5: [], 1.0: list(FIELD_KEYS), 5.0: ["positions"]}
    for run in sorted(archive_dir.iterdir()):
        seed = int(run.name[-2:])
        for strain, keys in wanted.items():
            with np.load(run / f"snapshots/gamma_{strain:g}.npz") as snap:
                assert [k for k in FIELD_KEYS if k in snap.files] == (keys if seed == 0 else []), (run.name, strain)
    by_rate = open_study(archive_dir).by_rate
    panels = fig2_snapshots.panels(by_rate)
    assert [(letter, run.seed, strain) for letter, _, run, strain in panels] == [
        ("a", 0, 0.0), ("b", 0, 1.0), ("c", 0, 1.0), ("d", 0, 5.0)]
    assert all(by_rate[rate][0].has_fields(1.0) for rate in RATES)


def test_a_study_that_reads_every_scene_keeps_every_runs_fields_at_its_strains(study_dir, tmp_path):
    """cluster_fraction dates each run's first cluster touches from its gamma-0 positions: packed under
    that name, every run keeps its fields at gamma 0, and only the lowest seed elsewhere."""
    target = tmp_path / "cluster_fraction"
    archive.pack(study_dir, target)
    assert archive.EVERY_RUN_FIELDS["cluster_fraction"] == ((0.0,), ("positions",))
    for run in sorted(target.iterdir()):
        seed = int(run.name[-2:])
        with np.load(run / "snapshots/gamma_0.npz") as at_0, np.load(run / "snapshots/gamma_1.npz") as at_1:
            # every run keeps the positions at gamma 0 (the lowest seed too: Fig. 2 draws no stress there)
            assert [k for k in FIELD_KEYS if k in at_0.files] == ["positions"]
            assert all(k in at_1.files for k in FIELD_KEYS) == (seed == 0), run.name
    # packing it again writes nothing: what it keeps is what it would keep
    assert archive.pack(study_dir, target)["files_written"] == 0


FAILED_RUN = "synthetic_rate-2.5_seed03"


def test_a_study_whose_reports_read_no_snapshot_keeps_none_and_reads_the_same(study_dir, tmp_path):
    """The constant-pressure studies' reports read run.json and the time series only: packed under such
    a name, no run keeps a snapshot, every run reads back with the same record and rows as from its
    folder, and packing again writes nothing."""
    name = archive.WITHOUT_SNAPSHOTS[0]
    target = tmp_path / name
    archive.pack(study_dir, target)
    assert not list(target.rglob("*.npz")) and not list(target.glob("*/snapshots"))
    for run in open_study(target).used:
        original = read_run(study_dir / run.name)
        assert run.info == original.info and run.timeseries.equals(original.timeseries)
        assert run.snapshot_strains() == []
    assert archive.pack(study_dir, target)["files_written"] == 0


def test_a_time_step_study_keeps_no_field_and_its_readings_are_the_same(study_dir, archive_dir, tmp_path):
    """A time-step study's readings take each snapshot's bonds and radii, never a field: packed under
    such a name (accuracy_dt*), no snapshot keeps positions or disk_stress, every snapshot keeps its
    bonds and cluster ids as the full archive does, the accuracy readings read the same, and packing
    again writes nothing. The fields are ~80 % of a carrier's bytes: what the rule frees."""
    target = tmp_path / "accuracy_dt_tiny"
    archive.pack(study_dir, target)
    assert archive.keeps_no_fields(target.name) and not archive.keeps_no_fields(archive_dir.name)
    packed = list(target.rglob("*.npz"))
    assert packed and len(packed) == len(list(archive_dir.rglob("*.npz")))
    for path in packed:
        with np.load(path) as lean, np.load(archive_dir / path.relative_to(target)) as full:
            assert not any(k in lean.files for k in FIELD_KEYS), path
            for key in ("bonds", "cluster_id", "radii"):
                assert np.array_equal(lean[key], full[key]), (path, key)
    lean, full = open_study(target).used, open_study(archive_dir).used
    assert [r.name for r in lean] == [r.name for r in full]
    for rate in RATES:
        got, want = (accuracy.observables([r for r in runs if r.log_rate == rate], k_readings=True)
                     for runs in (lean, full))
        # the same sizes give the same alpha bit for bit (powerlaw's logs are libm's)
        assert got == want, rate
    assert archive.pack(study_dir, target)["files_written"] == 0


def test_an_archive_packed_with_run_json_as_is_reads_alike_and_is_rewritten_once(study_dir, archive_dir, tmp_path):
    """An archive packed before run.json.gz holds run.json as is: it reads as the new one does, unpacks to
    the same run folders, and its next pack writes run.json.gz in place of each run.json."""
    old = tmp_path / "old" / archive_dir.name
    shutil.copytree(archive_dir, old)
    for packed in old.glob(f"*/{RUN_JSON_ARCHIVED}"):
        (packed.parent / "run.json").write_bytes(gzip.decompress(packed.read_bytes()))
        packed.unlink()
    assert [r.info for r in open_study(old).used] == [r.info for r in open_study(archive_dir).used]
    archive.unpack(old, tmp_path / "from_old")
    archive.unpack(archive_dir, tmp_path / "from_new")
    assert files_of(tmp_path / "from_old") == files_of(tmp_path / "from_new")
    result = archive.pack(study_dir, old)
    assert len(result["repacked"]) == result["runs"] and files_of(old) == files_of(archive_dir)


def test_packing_an_unpacked_study_gives_the_archive_back(archive_dir, tmp_path):
    archive.unpack(archive_dir, tmp_path / "runs" / archive_dir.name)
    again = tmp_path / "results" / archive_dir.name
    archive.pack(tmp_path / "runs" / archive_dir.name, again)
    assert files_of(again) == files_of(archive_dir)


def masked(text, figures):
    """A report's lines without what names its inputs (the header line, the figure folder),
    the failed run (read in the runs, absent from the archive) and the blank lines."""
    text = text.replace(str(figures.name), "FIGURES").replace(", scenes/synthetic_seed03.npz", "")
    return [line for line in text.splitlines()
            if line.strip() and not line.startswith("Made by ") and FAILED_RUN not in line
            and "runs read" not in line and "stress rows skip" not in line]


def consistency(text):
    """{quantity: largest relative difference} of the report's consistency table."""
    found = {}
    for line in text.splitlines():
        match = re.match(r"^\| (sum\(disk_stress[^|]*|<k> from snapshot bonds[^|]*) \| ([^|]+) \|", line)
        if match:
            found[match[1].strip()] = float(match[2])
    return found


def float32_relative_bound(study_dir, archive_dir):
    """The largest float32 bound on sum(disk_stress)/L^2 relative to the sum, over the
    snapshots the archive keeps disk_stress for and the three components."""
    worst = 0.0
    for run in open_study(archive_dir).used:
        for strain in run.snapshot_strains():
            if run.has_fields(strain, ("disk_stress",)):
                with np.load(RunFolder(study_dir / run.name).snapshot(strain)) as snap:
                    shares = snap["disk_stress"]
                worst = max(worst, np.max(FLOAT32_BOUND * np.abs(shares).sum(axis=0) / np.abs(shares.sum(axis=0))))
    return worst


@pytest.mark.slow
def test_report_and_figures_from_the_archive_equal_those_from_the_runs(study_dir, archive_dir, tmp_path):
    out = {}
    for kind, source in (("runs", study_dir), ("archive", archive_dir)):
        figures = tmp_path / f"figures_{kind}"
        written = all_figures.main([str(source), "--figures", str(figures)])
        assert len(written) == 10, written                                  # five figures, png and pdf
        output = tmp_path / f"{kind}.md"
        _, claims = report.main([str(source), "--figures", str(figures), "--output", str(output),
                                 "--n-boot", str(N_BOOT)])
        out[kind] = (claims, output.read_text(), figures)
    (claims, text, figures), (claims_a, text_a, figures_a) = out["runs"], out["archive"]
    # redrawn later, the archive's report is the same bytes: it is dated by its runs, not the clock
    again = tmp_path / "again.md"
    report.main([str(archive_dir), "--figures", str(figures_a), "--output", str(again), "--n-boot", str(N_BOOT)])
    assert again.read_text() == text_a
    # the claims read time series (gzipped losslessly) and bonds (integers, exact): equal exactly
    assert [c.__dict__ for c in claims] == [c.__dict__ for c in claims_a]
    # 5 runs x 4 snapshots, of which the lowest seed's gamma-1 snapshot of each rate keeps disk_stress
    assert "stress rows skip 18 snapshot(s) without disk_stress" in text_a and "stress rows skip" not in text
    assert "6 runs read, 5 used" in text and "5 runs read, 5 used" in text_a   # the failed run is not packed
    lines, lines_a = masked(text, figures), masked(text_a, figures_a)
    assert len(lines) == len(lines_a)
    # the stress consistency rows read float32 shares: their numbers differ, all else is equal
    different = [(a, b) for a, b in zip(lines, lines_a) if a != b]
    assert different and all(a.startswith("| sum(disk_stress") for a, _ in different), different
    original, packed = consistency(text), consistency(text_a)
    assert original.keys() == packed.keys() and len(original) == 4
    assert packed["<k> from snapshot bonds vs mean_fragment_size"] == original[
        "<k> from snapshot bonds vs mean_fragment_size"]
    bound = float32_relative_bound(study_dir, archive_dir)
    for quantity in original:
        # the report rounds to 2 digits: 5 % of slack for that
        assert packed[quantity] <= 1.05 * (original[quantity] + bound), (quantity, packed, original, bound)


def test_the_field_figures_pick_the_same_runs_and_agree_to_float32(study_dir, archive_dir):
    runs, packed = open_study(study_dir), open_study(archive_dir)
    chosen = [(letter, run.name) for letter, _, run, _ in fig2_snapshots.panels(runs.by_rate)]
    assert chosen == [(letter, run.name) for letter, _, run, _ in fig2_snapshots.panels(packed.by_rate)]
    for study in (runs, packed):
        assert fig5_stress_field.main([str(study.path), "--figures", str(study.path.parent / "fig5")])
    keys = ("positions", "disk_stress", "L", "gamma")
    original = runs.by_rate[-3.0][0].snapshot(1.0, keys=keys)
    reduced = packed.by_rate[-3.0][0].snapshot(1.0, keys=keys)
    field, n_cells, total = fig5_stress_field.shear_field(original, 3.0, 1.0)
    field_a, n_cells_a, total_a = fig5_stress_field.shear_field(reduced, 3.0, 1.0)
    assert n_cells == n_cells_a
    # per grid cell, the float32 bound of its disks' shares (smoothing has positive weights);
    # a disk that float32 moved across a cell edge would show here, none does
    bound, _ = smoothed_field(original["positions"], np.abs(original["disk_stress"]), original["L"], n_cells, 1.0)
    assert np.all(np.abs(field - field_a) <= FLOAT32_BOUND * bound[:, :, 2]), np.max(np.abs(field - field_a))
    total_bound = FLOAT32_BOUND * np.abs(original["disk_stress"][:, 2]).sum() / original["L"] ** 2
    assert abs(total - total_a) <= total_bound, (total, total_a, total_bound)


def test_a_research_studys_json_from_the_archive_is_the_runs_one(tmp_path):
    """The readings study (arms relabelled as in tests/test_readings.py) reads time series and
    bonds only: its json is the same from the archive, to the byte."""
    folders = write_synthetic_study(tmp_path / "runs" / "readings", seeds=range(2), n_disks=200, n_clusters=4,
                                    n_rows=201, gamma_max=1.0, snapshot_strains=(0.0, 1.0))
    for folder in folders:
        relabel(folder, "variant", readings.BASELINE_VARIANT, 1.0)
        relabel(folder, "start", readings.BASELINE_START, 1.0)
        for arm, (key, value) in ARMS.items():
            copy = folder.with_name(folder.name + "_" + arm.replace(" ", "_"))
            shutil.copytree(folder, copy)
            relabel(copy, key, value, K_FACTOR)
    archive.pack(tmp_path / "runs" / "readings", tmp_path / "results" / "readings")
    for kind in ("runs", "results"):
        readings.main([str(tmp_path / kind / "readings"), "--figures", str(tmp_path / f"figures_{kind}")])
    written = [readings.result_file(tmp_path / f"figures_{kind}") for kind in ("runs", "results")]
    assert written[0].read_bytes() == written[1].read_bytes()


def test_outputs_of_an_archive_go_where_those_of_its_runs_go(tmp_path):
    assert cli.figures_dir(tmp_path / "results" / "paper") == paths.FIGURES / "paper" == cli.figures_dir(
        tmp_path / "runs" / "paper")
    assert report.study_name(tmp_path / "results" / "paper") == "paper"


def test_over_the_budget_pack_exits_2_with_one_line_and_writes_nothing(study_dir, tmp_path):
    target = tmp_path / "results" / study_dir.name
    result = subprocess.run([sys.executable, "-m", "postproc.archive", "pack", str(study_dir), str(target),
                             "--max-mb", "0.01"], capture_output=True, text=True, cwd=paths.ROOT, timeout=120)
    assert result.returncode == 2, result.stdout + result.stderr
    assert result.stdout == "" and len(result.stderr.splitlines()) == 1, result.stderr
    assert "over the budget of 0.01 MB" in result.stderr
    assert not target.exists() and not target.parent.exists()


def test_a_run_that_becomes_unusable_leaves_the_archive(study_dir, tmp_path):
    source = tmp_path / "runs" / "study"
    shutil.copytree(study_dir, source)
    target = tmp_path / "results" / "study"
    archive.pack(source, target)
    run_json = RunFolder(source / "synthetic_rate-3_seed02").run_json
    run_json.write_text(json.dumps({**json.loads(run_json.read_text()), "status": "failed: overlap"}))
    result = archive.pack(source, target)
    assert result["dropped"] == ["synthetic_rate-3_seed02"] and not (target / "synthetic_rate-3_seed02").exists()


def test_with_a_table_only_its_runs_are_packed_and_kept(study_dir, tmp_path):
    # a table line whose dt changed names a new run: the old one must leave the archive,
    # or a report would read both in one cell
    source = tmp_path / "runs" / "study"
    shutil.copytree(study_dir, source)
    target = tmp_path / "results" / "study"
    archive.pack(source, target)
    old, absent = "synthetic_rate-3_seed02", "synthetic_rate-2.5_seed01"
    shutil.rmtree(source / absent)  # archived, its folder gone: kept only if the table names it
    listed = {p.name for p in source.iterdir() if (p / "run.json").exists()} - {old}
    result = archive.pack(source, target, only=listed | {absent})
    assert result["unlisted"] == [old] and not (target / old).exists()
    assert result["absent"] == [absent] and (target / absent).is_dir()
    result = archive.pack(source, target, only=listed)
    assert result["unlisted"] == [absent] and not (target / absent).exists()
    shutil.copytree(study_dir / absent, source / absent)
    result = archive.pack(source, target, only=listed)
    assert result["left_out"] == [absent, old] and not (target / absent).exists()
    failed = "synthetic_rate-2.5_seed03"  # never packed
    assert {p.name for p in target.iterdir() if p.is_dir()} == listed - {failed}


def test_a_run_under_way_behind_its_archived_copy_leaves_that_copy_in_place(study_dir, tmp_path):
    """A line run again from gamma 0 (a raised gamma_max on a machine without its checkpoint)
    must not replace the archived run that reached further until it passes it: packing while
    it runs would otherwise lose the recorded strain."""
    source = tmp_path / "runs" / "study"
    shutil.copytree(study_dir, source)
    target = tmp_path / "results" / "study"
    archive.pack(source, target)
    name = "synthetic_rate-3_seed02"  # running (partial) in the fixture
    before = files_of(target / name)
    series = RunFolder(source / name).timeseries
    rows = series.read_text().splitlines(keepends=True)
    series.write_text("".join(rows[:len(rows) // 2]))  # the run again, halfway to where it was
    result = archive.pack(source, target)
    assert result["behind"] == [name] and name in result["absent"] and name not in result["dropped"]
    assert files_of(target / name) == before
    assert "reached further than their run under way: " + name in archive.describe_pack(target, result, 50)
    series.write_text("".join(rows))  # as far as the archived copy again: packed as usual
    result = archive.pack(source, target)
    assert result["behind"] == [] and name not in result["absent"]


@pytest.fixture
def sweep_table(tmp_path):
    """A table of two tiny lines whose study folder (runs/<stem>) is removed afterwards."""
    table = tmp_path / f"test_archive_{uuid.uuid4().hex[:8]}.table"
    table.write_text("preset  log_rate  seed  gamma_max\ntiny  -2.0  0  0.02\ntiny  -2.5  0  0.02\n")
    yield table
    shutil.rmtree(tables.study_dir(table), ignore_errors=True)


def finished_run_of(line, folder, template):
    """A run folder that the sweep's run_status takes for line's finished run."""
    shutil.copytree(template, folder)
    config = dict(tables.run_defaults(), **line.run_config())
    info = json.loads(RunFolder(folder).run_json.read_text())
    info.update(config=config, identity=line.identity, physics=line.physics, status="finished",
                gamma_reached=line.gamma_max)
    RunFolder(folder).run_json.write_text(json.dumps(info, indent=1))


def test_unpacked_runs_are_stamped_done_and_left_out_of_the_sweep(study_dir, sweep_table, tmp_path):
    done_line, missing_line = tables.parse_table(sweep_table)
    source = tmp_path / "runs" / sweep_table.stem
    finished_run_of(done_line, source / done_line.name, study_dir / "synthetic_rate-3_seed01")
    shutil.copytree(study_dir / "synthetic_rate-3_seed02", source / "partial_run")
    target = tmp_path / "results" / sweep_table.stem
    archive.pack(source, target)
    study = tables.study_dir(sweep_table)
    copied, present, stamped = archive.unpack(target, study)
    assert sorted(copied) == sorted([done_line.name, "partial_run"]) and present == []
    assert stamped == [done_line.done_stamp] and done_line.done_stamp.exists()
    unpacked = RunFolder(done_line.run_dir)
    assert unpacked.timeseries.read_bytes() == RunFolder(source / done_line.name).timeseries.read_bytes()
    assert not unpacked.timeseries_archived.exists()
    assert executors.run_status(done_line) == "done" and executors.run_status(missing_line) == "missing"
    makefile = executors.write_makefile(sweep_table).read_text()
    (all_line,) = [line for line in makefile.splitlines() if line.startswith("all:")]
    assert all_line.split()[1:] == [tables.relative(missing_line.done_stamp)], all_line
    assert f"{tables.relative(done_line.done_stamp)}:" in makefile       # its rule stays, made by name only
    # a second unpack leaves the present folders alone
    unpacked.timeseries.write_text("edited\n")
    copied, present, _ = archive.unpack(target, study)
    assert copied == [] and sorted(present) == sorted([done_line.name, "partial_run"])
    assert unpacked.timeseries.read_text() == "edited\n"


def test_a_run_another_study_shares_unpacks_alone_and_is_done_for_a_shorter_line(study_dir, sweep_table, tmp_path):
    """make study-slow unpacks the slow studies' runs (gamma 5) into their time-step studies (gamma 1):
    --only copies just the named runs, and a run that went further is done for the shorter line."""
    short_line, _ = tables.parse_table(sweep_table)
    longer = tmp_path / "longer.table"
    longer.write_text("preset  log_rate  seed  gamma_max\ntiny  -2.0  0  0.04\n")
    (long_line,) = tables.parse_table(longer)
    assert long_line.name == short_line.name and long_line.gamma_max > short_line.gamma_max
    source = tmp_path / "runs" / "longer"
    finished_run_of(long_line, source / long_line.name, study_dir / "synthetic_rate-3_seed01")
    shutil.copytree(study_dir / "synthetic_rate-3_seed02", source / "not_in_the_table")
    target = tmp_path / "results" / "longer"
    archive.pack(source, target)
    names = tmp_path / "names"
    names.write_text(short_line.name + "\n")
    assert archive.main(["unpack", str(target), str(tables.study_dir(sweep_table)), "--only", str(names)]) == 0
    assert sorted(p.name for p in tables.study_dir(sweep_table).iterdir() if not p.name.startswith(".")) \
        == [short_line.name]
    assert executors.run_status(short_line) == "done"
