"""Sweep tables and their executors: the parser, the Make rules, failure reporting, SLURM."""
import json
import re
import shutil
import subprocess
import uuid

import pytest

import slurm_cluster
from materials import params
from postproc.archive import archived_runs
from postproc.base import paths
from postproc.base.runfolder import RunFolder
from yade_scripts.lib.cli import sweep
from yade_scripts.lib.sweeps import executors, planner, tables

HEADER = "preset  log_rate  seed  gamma_max\n"


@pytest.fixture
def study_table(tmp_path):
    """A table whose study folder (runs/<stem>) is removed afterwards."""
    made = []

    def make(text):
        table = tmp_path / f"test_{uuid.uuid4().hex[:8]}.table"
        table.write_text(text)
        made.append(tables.study_dir(table))
        return table
    yield make
    for folder in made:
        shutil.rmtree(folder, ignore_errors=True)


@pytest.mark.parametrize("text, message", [
    (HEADER + "demo -2.5 0\n", ":2: 3 values for 4 columns"),
    (HEADER + "demo fast 0 5\n", ":2: column 'log_rate' = 'fast' is not a number"),
    (HEADER + "demo -2.5 0 5\nhuge -2.5 0 5\n", ":3: unknown preset 'huge'"),
    (HEADER + "demo -2.5 0 5\ndemo -2.5 0 5\n", ":3: same run as line 2"),
    ("preset log_rate seed gamma_max colour\ndemo -2.5 0 5 red\n", ":1: unknown column 'colour'"),
    ("preset log_rate gamma_max\ndemo -2.5 5\n", ":1: missing column 'seed'"),
    (HEADER + "= -2.5 0 5\n", ":2: '=' in column 'preset' but there is no line above"),
    (HEADER + "demo -2.5 -1 5\n", ":2: seed must be >= 0"),
    ("preset log_rate seed gamma_max local\ndemo -2.5 0 5 maybe\n", ":2: local 'maybe' must be yes or no"),
])
def test_bad_table_lines_are_named(tmp_path, text, message):
    table = tmp_path / "bad.table"
    table.write_text(text)
    with pytest.raises(tables.TableError, match=message.replace("(", r"\(").replace(")", r"\)")):
        tables.parse_table(table)


def test_table_lines_are_numbered_as_in_the_file(tmp_path):
    table = tmp_path / "ok.table"
    table.write_text("# a comment\n\n" + HEADER + "demo -2.5 0 5   # first\n= -3.0 = =\n")
    first, second = tables.parse_table(table)
    assert (first.lineno, second.lineno) == (4, 5)
    assert (second.preset, second.seed, second.gamma_max) == ("demo", 0, 5.0)
    assert second.name.startswith("demo_rate-3.0_seed00_frictvisco_dt0.1_rigid_clusters_")
    assert abs(second.shear_rate - 1e-3) < 1e-15


def test_lines_for_a_cluster_are_left_out_of_the_local_makefile_only(study_table):
    """local = no (the paper study's slow rates): make sweep's `all` skips the line, which keeps its
    rule; the SLURM array has every line."""
    table = study_table("preset log_rate seed gamma_max local\ndemo -2.5 0 5 yes\ndemo -5.0 0 5 no\n")
    fast, slow = tables.parse_table(table)
    assert fast.local and not slow.local
    makefile = executors.write_makefile(table).read_text()
    (all_line,) = [line for line in makefile.splitlines() if line.startswith("all:")]
    assert fast.name in all_line and slow.name not in all_line
    assert f"{slow.name}/.done-gamma5:" in makefile
    assert "--array=0-1" in executors.write_sbatch(table).read_text()


def test_a_folder_name_carries_every_physics_key_and_the_identity_hash(tmp_path):
    """Each key of a line and every resolved default that changes the run changes the name;
    gamma_max does not (a larger one extends the same run)."""
    table = tmp_path / "names.table"
    table.write_text("preset log_rate seed gamma_max dt variant start\n"
                     "demo -2.5 0 5 0.05 frictvisco rigid_clusters\n"
                     "demo -2.5 0 5 0.1 frictvisco rigid_clusters\n"
                     "demo -2.5 0 5 0.05 viscel rigid_clusters\n"
                     "demo -2.5 0 5 0.05 frictvisco affine\n"
                     "demo -2.5 1 5 0.05 frictvisco rigid_clusters\n"
                     "demo -3.0 0 5 0.05 frictvisco rigid_clusters\n"
                     "lite -2.5 0 5 0.05 frictvisco rigid_clusters\n")
    lines = tables.parse_table(table)
    assert len({line.identity for line in lines}) == len(lines)
    assert [line.name.rsplit("_", 1)[1] for line in lines] == [line.identity for line in lines]
    table.write_text("preset log_rate seed gamma_max dt\ndemo -2.5 0 10 0.05\n")
    (longer,) = tables.parse_table(table)
    assert longer.name == lines[0].name, "gamma_max must not change the run's identity"
    changed = dict(lines[0].physics)
    changed["material"] = dict(changed["material"], eta_n=0.5)
    assert tables.run_config.identity_hash(changed) != lines[0].identity


def test_a_line_without_dt_takes_its_variants_then_the_run_default(tmp_path, monkeypatch):
    """With run_defaults' dt at 0.2, a default-variant line gets 0.2, a bond-dashpot line its
    variant's 0.05, and a dt column wins over both; the variant's dt is not in the identity, so a
    line that states the same dt is the same run."""
    defaults = dict(tables.run_defaults(), dt=0.2)
    monkeypatch.setattr(tables, "run_defaults", lambda: defaults)
    table = tmp_path / "dt.table"
    table.write_text("preset log_rate seed gamma_max variant\n"
                     "demo -2.5 0 5 frictvisco\ndemo -2.5 0 5 bond_dashpots\n")
    plain, damped = tables.parse_table(table)
    assert (plain.dt, damped.dt) == (0.2, 0.05)
    assert "_dt0.2_" in plain.name and "_dt0.05_" in damped.name
    assert "dt" not in damped.physics["variant"]
    table.write_text("preset log_rate seed gamma_max variant dt\n"
                     "demo -2.5 0 5 frictvisco 0.1\ndemo -2.5 0 5 bond_dashpots 0.05\n")
    stated, damped_stated = tables.parse_table(table)
    assert stated.dt == 0.1
    assert damped_stated.name == damped.name


def make_sweep(table, *extra):
    return subprocess.run(["make", "--no-print-directory", "sweep", f"TABLE={table}", *extra], cwd=paths.ROOT,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.yade
def test_make_sweep_runs_what_is_missing_reports_failures_and_never_redoes(study_table):
    """Two tiny runs and one bad one (a variant the run refuses): the good ones finish,
    the bad one is reported failed with its log; a second make does nothing."""
    table = study_table(HEADER.replace("gamma_max", "gamma_max  dt") +
                        "tiny  -2.0  0  0.05  0.05\ntiny  -2.5  0  0.05  0.05\ntiny  -2.0  0  0.05  5.0\n")
    first = make_sweep(table, "-j2")
    assert "2 done, 0 short, 0 started, 1 failed, 0 missing, 0 differs" in first.stdout, first.stdout + first.stderr
    lines = tables.parse_table(table)
    assert f"failed   {lines[2].name}  (log runs/" in first.stdout
    stamps = [line.done_stamp for line in lines[:2]]
    assert all(stamp.exists() for stamp in stamps)
    mtimes = [stamp.stat().st_mtime for stamp in stamps]
    second = make_sweep(table)
    assert [stamp.stat().st_mtime for stamp in stamps] == mtimes, "a finished run must not be redone"
    # only the failed line is tried again
    assert second.stdout.count("yade_scripts/sweep_run.py") == 1, second.stdout
    assert f"sweep_run.py {table.relative_to(paths.ROOT) if table.is_relative_to(paths.ROOT) else table}" in second.stdout


@pytest.mark.yade
def test_slurm_array_runs_two_lines(study_table, tmp_path):
    reason = slurm_cluster.ensure_installed()
    if reason:
        pytest.skip(reason)
    table = study_table(HEADER + "tiny  -2.0  1  0.05\ntiny  -2.5  1  0.05\n")
    script = executors.write_sbatch(table)
    cluster = slurm_cluster.LocalCluster(tmp_path / "slurm")
    try:
        cluster.start()
        result = cluster.sbatch_wait(script, timeout=600)
    finally:
        cluster.stop()
    assert result.returncode == 0, result.stdout + result.stderr
    for line in tables.parse_table(table):
        assert executors.run_status(line) == "done", (line.name, list(line.run_dir.iterdir()))


@pytest.mark.yade
def test_yade_batch_runs_the_same_table(study_table, tmp_path):
    """yade-batch passes TABLE:LINE in YADE_BATCH (inside an HTML link); sweep_run reads it."""
    table = study_table(HEADER + "tiny  -2.0  0  0.02\n")
    result = subprocess.run(["yade-batch", "-j", "1", "--log", str(tmp_path / "batch.%.log"), str(table),
                             "yade_scripts/sweep_run.py"], cwd=paths.ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    (line,) = tables.parse_table(table)
    assert executors.run_status(line) == "done", result.stdout


def test_plan_without_a_throughput_prints_the_usage(tmp_path, capsys):
    table = tmp_path / "t.table"
    table.write_text(HEADER + "demo -2.5 0 5\n")
    assert sweep.main(["plan", str(table)]) == 2
    assert "usage:" in capsys.readouterr().err


def throughput_file(tmp_path, presets):
    path = tmp_path / "throughput.json"
    path.write_text(json.dumps({"presets": {
        p: {"disks": tables.disks_of(p), "run_loop_disk_steps_per_s": rate, "bare_disk_steps_per_s": 10 * rate,
            "measured": "today", "load": [[1.0, 1.0, 1.0], [1.0, 1.0, 1.0]]} for p, rate in presets.items()}}))
    return path


def test_plan_uses_each_presets_own_run_loop_number(tmp_path, capsys):
    table = tmp_path / "t.table"
    table.write_text(HEADER + "demo -2.5 0 5\nlite -2.5 0 5\n")
    path = throughput_file(tmp_path, {"demo": 2.0e6, "lite": 1.0e6})
    assert sweep.main(["plan", str(table), str(path)]) == 0
    out = capsys.readouterr().out
    assert "throughput for demo: 2e+06 disk-steps/s (demo's run loop per core" in out
    assert "throughput for lite: 1e+06 disk-steps/s (lite's run loop per core" in out
    hours, _ = planner.plan(table, path)
    demo, lite = tables.parse_table(table)
    expected = (demo.steps * tables.disks_of("demo") / 2.0e6 + lite.steps * tables.disks_of("lite") / 1.0e6) / 3600
    assert abs(hours - expected) < 1e-12 * expected


def test_plan_costs_a_threaded_line_at_the_measured_core_efficiency(tmp_path, monkeypatch, capsys):
    """A line of cpus = 2 runs on two threads at the json's core efficiency (make bench-threads): its
    core-hours are the one-thread ones over it; the paper line, not measured, takes lite's, said so."""
    threads = tmp_path / "threads.json"
    threads.write_text(json.dumps({"presets": {"lite": {"threads": {"1": {"efficiency": 1.0},
                                                                     "2": {"efficiency": 0.8}}}}}))
    assert planner.read_thread_efficiency(threads) == {"lite": {1: 1.0, 2: 0.8}}
    monkeypatch.setattr(planner, "read_thread_efficiency", lambda: {"lite": {1: 1.0, 2: 0.8}})
    table = tmp_path / "t.table"
    table.write_text("preset  log_rate  seed  gamma_max  cpus\nlite -2.5 0 1 2\nlite -2.5 1 1 1\npaper -2.5 0 1 4\n")
    path = throughput_file(tmp_path, {"lite": 1.0e6, "paper": 5.0e5})
    hours, _ = planner.plan(table, path)
    two, one, paper = tables.parse_table(table)
    single = (two.steps * tables.disks_of("lite") / 1.0e6, paper.steps * tables.disks_of("paper") / 5.0e5)
    expected = (single[0] / 0.8 + single[0] + single[1] / 0.8) / 3600
    assert abs(hours - expected) < 1e-12 * expected
    out = capsys.readouterr().out
    assert "threads for lite at cpus = 2: core efficiency 0.8 (lite's measured efficiency at 2 threads)" in out
    assert "at 2 threads, paper not measured (none measured at 4))" in out
    assert planner.thread_efficiency("lite", 2, {}) == (1.0, "2 threads: efficiency not measured (make bench-threads), "
                                                           "costed as 1")


@pytest.fixture
def exact_resume(monkeypatch):
    """Run defaults with exact_resume true: runs reload their scene at every sync point."""
    defaults = dict(tables.run_defaults(), exact_resume=True)
    monkeypatch.setattr(tables, "run_defaults", lambda: dict(defaults))


def plan_with_a_slower_reload(tmp_path):
    """(make plan's core-hours, the line) for a lite line at 10^-3.5 to gamma 5 (more steps than
    sync_steps) with the json's run loop at 1e6 disk-steps/s and 0.5e6 after a reload."""
    table = tmp_path / "t.table"
    table.write_text(HEADER + "lite -3.5 0 5\n")
    path = throughput_file(tmp_path, {"lite": 1.0e6})
    data = json.loads(path.read_text())
    data["presets"]["lite"]["reloaded_disk_steps_per_s"] = 0.5e6
    path.write_text(json.dumps(data))
    hours, _ = planner.plan(table, path)
    (line,) = tables.parse_table(table)
    assert line.steps > 2 * tables.run_defaults()["sync_steps"]
    return hours, line


def test_plan_costs_a_default_run_at_the_built_scenes_rate_throughout(tmp_path):
    """A default run keeps its scene between checkpoints: every step at the run loop's rate, though
    the json has a slower rate after a reload and the line has more steps than sync_steps."""
    assert tables.run_defaults()["exact_resume"] is False
    hours, line = plan_with_a_slower_reload(tmp_path)
    expected = line.steps / 1.0e6 * tables.disks_of("lite") / 3600
    assert abs(hours - expected) < 1e-12 * expected


def test_plan_costs_the_steps_after_the_first_reload_at_the_reloaded_rate(tmp_path, exact_resume):
    """exact_resume: a run's first sync_steps run on the built scene, the rest after a reload, slower
    (the json's reloaded_disk_steps_per_s)."""
    hours, line = plan_with_a_slower_reload(tmp_path)
    sync = tables.run_defaults()["sync_steps"]
    expected = (sync / 1.0e6 + (line.steps - sync) / 0.5e6) * tables.disks_of("lite") / 3600
    assert abs(hours - expected) < 1e-12 * expected


def lite_slow_plan(tmp_path, built, reloaded, **rates):
    """make plan's core-hours for a lite line at 10^-3.5 to gamma 5 with the json's lite entry
    given `rates`, and those the plan must give at `built` disk-steps/s before the first reload
    and `reloaded` after it."""
    table = tmp_path / "t.table"
    table.write_text(HEADER + "lite -3.5 0 5\n")
    path = throughput_file(tmp_path, {"lite": 1.0e6})
    data = json.loads(path.read_text())
    data["presets"]["lite"].update(rates)
    path.write_text(json.dumps(data))
    hours, _ = planner.plan(table, path)
    (line,) = tables.parse_table(table)
    sync = tables.run_defaults()["sync_steps"]
    return hours, (sync / built + (line.steps - sync) / reloaded) * tables.disks_of("lite") / 3600


def test_plan_takes_the_compacted_reload_rate_where_the_benchmark_timed_it(tmp_path, capsys, exact_resume):
    """Where the plugin's SceneCompactor was loaded, bench-throughput times reloaded_compacted too, and
    that machine's runs compact after every reload: the plan costs their steps at that rate."""
    hours, expected = lite_slow_plan(tmp_path, 1.0e6, 0.8e6, reloaded_disk_steps_per_s=0.5e6,
                                     reloaded_compacted_disk_steps_per_s=0.8e6)
    assert abs(hours - expected) < 1e-12 * expected
    assert "after a reload 8e+05 (compacted: the plugin)" in capsys.readouterr().out


def test_plan_takes_the_plugins_trigger_rate_for_the_built_scene_where_the_benchmark_timed_it(tmp_path, capsys,
                                                                                             exact_resume):
    """Where the plugin's ShearFrameSortTrigger was loaded, bench-throughput times run_loop_plugin too,
    and that machine's runs use the trigger: the plan costs the steps before the first reload at it."""
    hours, expected = lite_slow_plan(tmp_path, 1.25e6, 0.8e6, run_loop_plugin_disk_steps_per_s=1.25e6,
                                     reloaded_compacted_disk_steps_per_s=0.8e6)
    assert abs(hours - expected) < 1e-12 * expected
    assert "(the plugin's trigger)" in capsys.readouterr().out


def test_plan_falls_back_to_the_nearest_measured_preset_and_says_so(tmp_path, capsys):
    table = tmp_path / "t.table"
    table.write_text(HEADER + "paper -2.5 0 5\n")
    path = throughput_file(tmp_path, {"demo": 2.0e6, "lite": 1.0e6})
    planner.plan(table, path)
    out = capsys.readouterr().out
    assert "paper not measured: lite's number (9000 disks, against 30000)" in out
    assert "paper 1e+06 (from lite)" in out


def dashpot_plan(tmp_path, presets, ratios, table_lines):
    """make plan's core-hours and output for table_lines (preset, log_rate, variant) with the json's
    run-loop numbers `presets` and, per preset, the in-round ratios `ratios` of bench-throughput."""
    table = tmp_path / "t.table"
    table.write_text("preset  log_rate  seed  gamma_max  variant\n"
                     + "".join(f"{p} {r} 0 5 {v}\n" for p, r, v in table_lines))
    path = throughput_file(tmp_path, presets)
    data = json.loads(path.read_text())
    for preset, mine in ratios.items():
        data["presets"][preset]["ratios"] = mine
    path.write_text(json.dumps(data))
    hours, _ = planner.plan(table, path)
    return hours, tables.parse_table(table)


def test_plan_costs_a_dashpot_variant_by_its_measured_ratio_to_the_stock_run_loop(tmp_path, capsys):
    """A compiled-dashpot line runs at the preset's rate times bench-throughput's in-round ratio of
    the compiled dashpots' run loop to the trigger's (the Python engine's by its own ratio); a stock
    line of the same table keeps the preset's rate: the plan sees a variant's own cost per step."""
    hours, (stock, compiled, python) = dashpot_plan(
        tmp_path, {"lite": 1.0e6},
        {"lite": {"bond_dashpots_compiled_over_run_loop_plugin": 0.8, "bond_dashpots_over_run_loop": 0.05}},
        [("lite", -2.5, "frictvisco"), ("lite", -2.5, "bond_dashpots_compiled"), ("lite", -2.5, "bond_dashpots")])
    assert compiled.steps == python.steps and abs(compiled.steps - 2 * stock.steps) <= 1  # their variants' dt 0.05
    disks = tables.disks_of("lite")
    expected = (stock.steps / 1.0e6 + compiled.steps / 0.8e6 + python.steps / 0.05e6) * disks / 3600
    assert abs(hours - expected) < 1e-12 * expected
    out = capsys.readouterr().out
    assert "variant bond_dashpots_compiled on lite: 0.8 x the stock run loop's rate" in out
    assert "variant frictvisco" not in out


def test_plan_takes_a_dashpot_ratio_from_the_nearest_preset_or_says_it_has_none(tmp_path, capsys):
    hours, (line,) = dashpot_plan(tmp_path, {"demo": 2.0e6, "lite": 1.0e6},
                                  {"demo": {"bond_dashpots_compiled_over_run_loop_plugin": 0.5}},
                                  [("lite", -2.5, "bond_dashpots_compiled")])
    expected = line.steps * tables.disks_of("lite") / (0.5 * 1.0e6) / 3600
    assert abs(hours - expected) < 1e-12 * expected
    assert "demo's in-round ratio, lite not measured" in capsys.readouterr().out
    hours, (line,) = dashpot_plan(tmp_path, {"lite": 1.0e6}, {}, [("lite", -2.5, "bond_dashpots_compiled")])
    expected = line.steps * tables.disks_of("lite") / 1.0e6 / 3600
    assert abs(hours - expected) < 1e-12 * expected
    assert "not measured (make bench-throughput times it where the plugin is built)" in capsys.readouterr().out


def test_plan_with_a_number_or_an_unusable_file(tmp_path, capsys):
    table = tmp_path / "t.table"
    table.write_text(HEADER + "demo -2.5 0 5\n")
    assert sweep.main(["plan", str(table), "1.5e6"]) == 0
    assert "1.5e+06 disk-steps/s (given on the command line)" in capsys.readouterr().out
    assert sweep.main(["plan", str(table), str(tmp_path / "missing.json")]) == 2
    assert "make bench-throughput writes it" in capsys.readouterr().err
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps({"presets": {"demo": {"lammps_disk_steps_per_s": None}}}))
    assert sweep.main(["plan", str(table), str(empty)]) == 2
    assert "holds no run-loop throughput" in capsys.readouterr().err


@pytest.mark.yade
def test_a_raised_gamma_max_extends_the_finished_run(study_table):
    """Edit gamma_max in a table: make sweep extends the finished run in its own folder
    (never 'done' without running, never a new run from gamma 0)."""
    table = study_table(HEADER + "tiny  -2.0  0  0.02\n")
    first = make_sweep(table)
    (short,) = tables.parse_table(table)
    assert executors.run_status(short) == "done", first.stdout + first.stderr
    rows_before = len(RunFolder(short.run_dir).timeseries.read_text().splitlines())
    table.write_text(HEADER + "tiny  -2.0  0  0.04\n")
    (longer,) = tables.parse_table(table)
    assert longer.run_dir == short.run_dir
    assert executors.run_status(longer) == "short"
    second = make_sweep(table)
    assert "1 done, 0 short" in second.stdout, second.stdout + second.stderr
    recorded = json.loads(RunFolder(longer.run_dir).run_json.read_text())
    assert recorded["config"]["gamma_max"] == 0.04 and len(recorded["extensions"]) == 1
    assert abs(recorded["gamma_reached"] - 0.04) < 1e-9
    rows = RunFolder(longer.run_dir).timeseries.read_text().splitlines()
    # the header plus one row per 0.01 of strain from 0: the extension continued the rows
    assert len(rows) == 1 + 5 and rows_before == 1 + 3, rows


@pytest.mark.yade
def test_a_run_that_stopped_while_running_is_started_not_failed(study_table):
    # a run being extended, or one killed mid-run, records status "running": the next
    # sweep resumes it, so summary must not call it failed
    table = study_table(HEADER + "tiny  -2.0  0  0.02\n")
    make_sweep(table)
    (line,) = tables.parse_table(table)
    run_json = RunFolder(line.run_dir).run_json
    run_json.write_text(json.dumps({**json.loads(run_json.read_text()), "status": "running"}))
    assert executors.run_status(line) == "started"
    run_json.write_text(json.dumps({**json.loads(run_json.read_text()), "status": "failed: overlap"}))
    assert executors.run_status(line) == "failed"


@pytest.mark.yade
def test_a_run_copied_into_another_study_is_that_studys_run_and_extends_there(study_table):
    """Two tables with a line of the same identity share a run: its folder copied into the
    other study counts there (not 'differs'), and a larger gamma_max there extends the copy,
    which then records its own folder; the original is left as it was."""
    first_table = study_table(HEADER + "tiny  -2.0  0  0.02\n")
    make_sweep(first_table)
    (first,) = tables.parse_table(first_table)
    other_table = study_table(HEADER + "tiny  -2.0  0  0.04\n")
    (other,) = tables.parse_table(other_table)
    assert other.run_dir != first.run_dir and other.identity == first.identity
    shutil.copytree(first.run_dir, other.run_dir)
    assert executors.run_status(other) == "short"
    extended = make_sweep(other_table)
    assert "1 done, 0 short" in extended.stdout, extended.stdout + extended.stderr
    recorded = json.loads(RunFolder(other.run_dir).run_json.read_text())
    assert recorded["config"]["output"] == tables.relative(other.run_dir)
    assert len(RunFolder(other.run_dir).timeseries.read_text().splitlines()) == 1 + 5
    assert len(RunFolder(first.run_dir).timeseries.read_text().splitlines()) == 1 + 3
    assert executors.run_status(first) == "done"


@pytest.mark.parametrize("table", sorted((paths.MATERIALS / "sweeps").glob("*.table")), ids=lambda p: p.stem)
def test_every_committed_table_parses(table):
    # a typo in a table line (an unknown preset or variant, a duplicate run) would
    # otherwise surface only when its study is started, hours into a sweep
    assert tables.parse_table(table)


ARCHIVES = sorted(p for p in paths.RESULTS.iterdir() if p.is_dir() and archived_runs(p)) \
    if paths.RESULTS.is_dir() else []


@pytest.mark.parametrize("archive", ARCHIVES, ids=lambda p: p.name)
def test_every_committed_archive_holds_only_runs_its_table_names(archive):
    # a report reads every archived run of a cell: a run left from a line whose parameters
    # changed (make archive leaves it out) would be read beside the line's new run
    table = paths.MATERIALS / "sweeps" / f"{archive.name}.table"
    assert table.is_file(), f"{archive.name}: no table of that name"
    assert set(archived_runs(archive)) <= {line.name for line in tables.parse_table(table)}


def test_names_prints_each_lines_run_folder(study_table, capsys):
    table = study_table(HEADER + "demo -2.5 0 5\ndemo -3.0 1 5\n")
    assert sweep.main(["names", str(table)]) == 0
    names = capsys.readouterr().out.split()
    assert names == [line.name for line in tables.parse_table(table)] and len(set(names)) == 2


def test_the_compiled_readings_table_mirrors_the_python_one():
    # make study-readings swaps one for the other when the plugin is built: the same
    # runs, each dashpot arm by its compiled twin and nothing else changed
    def key(line):
        return line.preset, line.log_rate, line.seed, line.gamma_max, line.dt, line.start
    python = tables.parse_table(paths.MATERIALS / "sweeps" / "readings.table")
    compiled = tables.parse_table(paths.MATERIALS / "sweeps" / "readings_compiled.table")
    assert [key(a) for a in python] == [key(b) for b in compiled]
    twins = {(a.variant, b.variant) for a, b in zip(python, compiled) if a.variant != b.variant}
    assert twins == {(v, f"{v}_compiled") for v in ("bond_dashpots", "bond_dashpots_total", "paper_dashpots")}


def test_plan_reads_measured_runs_and_costs_what_is_left_at_their_cells_rate(tmp_path, monkeypatch, capsys):
    """A run of the table (here in the study's archive) gives its recorded core-hours and its cell's
    rate (steps x disks / core seconds), which then costs the cell's unrun line; another cell keeps
    the plan's throughput."""
    monkeypatch.setattr(tables.paths, "RUNS", tmp_path / "runs")
    monkeypatch.setattr(tables.paths, "RESULTS", tmp_path / "results")
    table = tmp_path / "t.table"
    table.write_text(HEADER + "demo -2.5 0 1\ndemo -2.5 1 1\ndemo -3.0 0 1\n")
    ran, same_cell, other_cell = tables.parse_table(table)
    archived = tmp_path / "results" / "t" / ran.name
    archived.mkdir(parents=True)
    disks, throughput = tables.disks_of("demo"), 2.0e6
    core_s = ran.steps * disks / (throughput / 4)  # this cell runs at a quarter of the plan's rate
    (archived / "run.json").write_text(json.dumps({"identity": ran.identity, "steps_done": ran.steps,
                                                   "wall_time_s": core_s / 2, "threads": 2}))
    planner.plan(table, throughput)
    out = capsys.readouterr().out
    rows = {line.split()[0]: line.split() for line in out.splitlines() if line.startswith("demo_")}
    assert float(rows[ran.name][6]) == pytest.approx(core_s / 3600, abs=0.005)
    assert float(rows[ran.name][7]) == 0.0
    assert rows[same_cell.name][6] == "-"
    assert float(rows[same_cell.name][7]) == pytest.approx(same_cell.steps * disks / (throughput / 4) / 3600, abs=0.005)
    assert float(rows[other_cell.name][7]) == pytest.approx(other_cell.steps * disks / throughput / 3600, abs=0.005)
    assert "1 runs measured" in out and "(4.00x)" in out


def test_plan_costs_a_consolidated_run_with_its_consolidation_steps(tmp_path, monkeypatch, capsys):
    """A constant-pressure run's recorded wall time holds its consolidation, whose steps its run.json
    keeps beside the shear's: the cell's rate counts both, so its unrun line is costed at the real rate
    (counting the shear's steps alone made a consolidation-long run look 50 times slower per step)."""
    monkeypatch.setattr(tables.paths, "RUNS", tmp_path / "runs")
    monkeypatch.setattr(tables.paths, "RESULTS", tmp_path / "results")
    table = tmp_path / "t.table"
    table.write_text("preset log_rate seed gamma_max pressure consolidation\n"
                     "demo -2.0 0 5 0.0025 1e-05\ndemo -2.0 1 5 0.0025 1e-05\n")
    ran, unrun = tables.parse_table(table)
    assert ran.consolidation_steps > 10 * ran.steps
    disks, throughput = tables.disks_of("demo"), 2.0e6
    consolidated = ran.consolidation_steps
    core_s = (ran.steps + consolidated) * disks / (throughput / 2)   # half the plan's rate, both phases
    ran.run_dir.mkdir(parents=True)
    (ran.run_dir / "run.json").write_text(json.dumps({"identity": ran.identity, "steps_done": ran.steps,
                                                      "wall_time_s": core_s, "consolidation": {"steps": consolidated}}))
    planner.plan(table, throughput)
    out = capsys.readouterr().out
    rows = {line.split()[0]: line.split() for line in out.splitlines() if line.startswith("demo_")}
    assert float(rows[ran.name][7]) == 0.0
    assert float(rows[unrun.name][7]) == pytest.approx((unrun.steps + unrun.consolidation_steps) * disks
                                                       / (throughput / 2) / 3600, abs=0.005)
    assert "(2.00x)" in out


def test_plan_ignores_a_folder_of_another_identity(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(tables.paths, "RUNS", tmp_path / "runs")
    monkeypatch.setattr(tables.paths, "RESULTS", tmp_path / "results")
    table = tmp_path / "t.table"
    table.write_text(HEADER + "demo -2.5 0 1\n")
    (line,) = tables.parse_table(table)
    line.run_dir.mkdir(parents=True)
    (line.run_dir / "run.json").write_text(json.dumps({"identity": "other", "steps_done": 5, "wall_time_s": 9.0}))
    planner.plan(table, 2.0e6)
    assert "runs measured" not in capsys.readouterr().out


def test_a_pressure_column_makes_a_constant_pressure_run_of_its_own(tmp_path):
    """A line with pressure > 0 is another run (identity and folder name), its run file says so; 0 (or
    no column) is today's constant-volume run, whose run file has no pressure key."""
    table = tmp_path / "p.table"
    table.write_text("preset log_rate seed gamma_max pressure\ndemo -3.0 0 1 0\ndemo -3.0 0 1 0.001\n")
    volume, pressure = tables.parse_table(table)
    plain = tmp_path / "v.table"
    plain.write_text("preset log_rate seed gamma_max\ndemo -3.0 0 1\n")
    (today,) = tables.parse_table(plain)
    assert volume.identity == today.identity and volume.name == today.name and "pressure" not in volume.run_config()
    assert pressure.identity != volume.identity and "_p0.001_" in pressure.name
    assert pressure.run_config()["pressure"] == 0.001
    bad = tmp_path / "b.table"
    bad.write_text("preset log_rate seed gamma_max pressure\ndemo -3.0 0 1 -1\n")
    with pytest.raises(tables.TableError, match=r"b.table:2: pressure -1 must be >= 0"):
        tables.parse_table(bad)


def test_a_consolidation_column_makes_a_run_of_its_own_and_needs_a_pressure(tmp_path):
    """consolidation > 0 on a constant-pressure line: another identity, _c<rate> in the folder name, the
    consolidation_rate key in its run file; 0 keeps the constant-pressure run it was; without a
    pressure it is refused."""
    table = tmp_path / "c.table"
    table.write_text("preset log_rate seed gamma_max pressure start consolidation\n"
                     "demo -3.0 0 1 0.001 affine 0\ndemo -3.0 0 1 0.001 affine 1e-4\n")
    plain, consolidated = tables.parse_table(table)
    assert "consolidation_rate" not in plain.run_config() and "_c" not in plain.name.split("_p0.001")[1][:3]
    assert consolidated.identity != plain.identity and "_p0.001_c0.0001_" in consolidated.name
    assert consolidated.run_config()["consolidation_rate"] == 1e-4
    # the plan's consolidation: CONSOLIDATION_STRAIN at the clamp, then the hold of consolidation_hold t_i
    inertial = params.load_material().inertial_time(0.001)
    hold = tables.run_defaults()["consolidation_hold"]
    assert consolidated.consolidation_steps == round((tables.CONSOLIDATION_STRAIN / 1e-4 + hold * inertial) / 0.1)
    assert plain.consolidation_steps == 0
    bad = tmp_path / "b.table"
    bad.write_text("preset log_rate seed gamma_max consolidation\ndemo -3.0 0 1 1e-4\n")
    with pytest.raises(tables.TableError, match=r"b.table:2: consolidation 0.0001 must be >= 0 .*only with a pressure"):
        tables.parse_table(bad)


def test_a_consolidation_test_column_each_keeps_the_run_and_mean_makes_another(tmp_path):
    """consolidation_test each (the test before the column): the folder name, identity and run file of
    the line without it; mean: _mean in the name, the key in the run file, another identity; an
    unknown test, or mean on a line without a consolidation, is refused naming the line."""
    table = tmp_path / "t.table"
    table.write_text("preset log_rate seed gamma_max pressure start consolidation consolidation_test\n"
                     "demo -3.0 0 1 0.001 affine 1e-4 each\ndemo -3.0 0 1 0.001 affine 1e-4 mean\n")
    (tmp_path / "before").mkdir()
    untested = tmp_path / "before" / "t.table"
    untested.write_text("preset log_rate seed gamma_max pressure start consolidation\ndemo -3.0 0 1 0.001 affine 1e-4\n")
    each, mean = tables.parse_table(table)
    (before,) = tables.parse_table(untested)
    assert each.name == before.name and each.identity == before.identity
    assert each.run_config() == before.run_config() and "consolidation_test" not in each.run_config()
    assert mean.identity != each.identity and "_c0.0001_mean_affine_" in mean.name
    assert mean.run_config()["consolidation_test"] == "mean"
    for row, message in (("demo -3.0 0 1 0.001 affine 1e-4 median", "consolidation_test 'median' must be one of each, mean"),
                         ("demo -3.0 0 1 0.001 affine 0 mean", "consolidation_test 'mean' only with a consolidation")):
        bad = tmp_path / "b.table"
        bad.write_text("preset log_rate seed gamma_max pressure start consolidation consolidation_test\n" + row + "\n")
        with pytest.raises(tables.TableError, match="b.table:2: " + re.escape(message)):
            tables.parse_table(bad)


def test_a_material_column_names_another_material_file_and_the_default_is_the_default(tmp_path):
    """material = a file stem of materials/: another identity, _m<stem> in the folder name, the material
    key in the run file; the default material's own stem is the line without the column (one run, one
    folder); a stem with no file is refused."""
    table = tmp_path / "m.table"
    table.write_text("preset log_rate seed gamma_max pressure material\n"
                     "demo -3.0 0 1 0.001 paper\ndemo -3.0 0 1 0.001 anchor_mu04\n")
    default, other = tables.parse_table(table)
    plain = tmp_path / "p.table"
    plain.write_text("preset log_rate seed gamma_max pressure\ndemo -3.0 0 1 0.001\n")
    (today,) = tables.parse_table(plain)
    assert default.name == today.name and "material" not in default.run_config()
    assert other.identity != today.identity
    assert "_p0.001_manchor_mu04_" in other.name and other.run_config()["material"] == "materials/anchor_mu04.toml"
    bad = tmp_path / "b.table"
    bad.write_text("preset log_rate seed gamma_max material\ndemo -3.0 0 1 nothing\n")
    with pytest.raises(tables.TableError, match=r"b.table:2: material 'nothing': no file materials/nothing.toml"):
        tables.parse_table(bad)
