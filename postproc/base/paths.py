"""Every folder of the project, built from the repository root.

No other module spells a project path: import the constant from here.
"""
from pathlib import Path

# the parameter files are materials/params.py's own; here so that one module names every path
from materials.params import (CONTACT_CHECKS, MATERIALS, PACKING, PAPER_MATERIAL,  # noqa: F401
                              RUN_DEFAULTS, SCENE_PRESETS, STABILITY_CONFIG, SWEEP_SPECS, SWEEPS, VARIANTS)

ROOT = Path(__file__).resolve().parents[2]
YADE_SCRIPTS = ROOT / "yade_scripts"
RESULTS = ROOT / "results"
CONTACT_LAW_RESULTS = RESULTS / "contact_law.json"
STABILITY_RESULTS = RESULTS / "stability.json"
PAIR_TIME_STEP_RESULTS = RESULTS / "pair_time_step.json"
CLUSTER_LIBRARY = ROOT / "library" / "clusters"
SCENES = ROOT / "scenes"
# Debian libjemalloc2 (make deps): the Makefile preloads it into every YADE it starts
# (a step up to 1.25x faster on the larger scenes, results identical: make bench-alloc)
JEMALLOC = Path("/usr/lib/x86_64-linux-gnu/libjemalloc.so.2")
RUNS = ROOT / "runs"
# the optional compiled law's shadow prefix (make plugin; the Makefile's PLUGIN_PREFIX, checked by
# tests/test_plugin.py): YADE booted with YADE_PREFIX set to it registers the plugin's classes
PLUGIN_PREFIX = ROOT / "build" / "plugin" / "prefix"
FIGURES = ROOT / "figures"
# one report per study: reports/<study>.md, beside figures/<study>/
REPORTS = ROOT / "reports"
# A study folder (runs/<study>/) holds its run folders and these two of the sweep's.
STUDY_CONFIGS = "configs"
STUDY_LOGS = "logs"


def report_file(study):
    """The report of a study: reports/<study>.md."""
    return REPORTS / f"{study}.md"


def stability_results(variant=None):
    """Where make stability writes (stability.json, pair_time_step.json): results/ for the
    default variant, results/stability_<variant>/ for another one."""
    folder = RESULTS if variant is None else RESULTS / f"stability_{variant}"
    return folder / STABILITY_RESULTS.name, folder / PAIR_TIME_STEP_RESULTS.name


def scene_file(preset, seed):
    """The scene file built from a preset and a seed."""
    return SCENES / f"{preset}_seed{seed:02d}.npz"


def display(path):
    """A path as reports show it: relative to the repository root when inside it."""
    path = Path(path)
    return path.relative_to(ROOT) if path.is_absolute() and path.is_relative_to(ROOT) else path
