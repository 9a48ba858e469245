"""The command line every study, figure and report command shares: a study folder and where its outputs go."""
import argparse
import json
from pathlib import Path

from postproc.base import paths
from postproc.runs import one_scene, open_study, study_name

DEFAULT_STUDY = paths.RUNS / "demo"


def parser(description):
    """The arguments every command takes; commands add their own parameters."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("study", nargs="?", default=str(DEFAULT_STUDY),
                   help="study folder holding the run folders (default runs/demo)")
    p.add_argument("--figures", default=None,
                   help="output folder (default figures/<study>)")
    p.add_argument("--finished-only", action="store_true",
                   help="use only finished runs (default: also running ones, marked partial)")
    p.add_argument("--preset", default=None,
                   help="read only the runs of this scene preset (a paper figure of a study of several scenes "
                        "reads the one with the most runs by default)")
    return p


def figures_dir(study_dir, override=None):
    """figures/<study> (or the override): a study's figures and its json."""
    return Path(override) if override else paths.FIGURES / study_name(study_dir)


def start(argv, description, add_arguments=None, study=None, scene_by_scene=False):
    """Parse the command line and load the study: (args, study). Exits if no run is usable.

    A study given (a cross-archive selection, e.g. postproc.studies.paper_rates) is used as it is.
    A study read from its folder keeps the runs of --preset; scene_by_scene (the paper's figures
    of a study of rates) reads one scene even without it (runs.one_scene).
    """
    p = parser(description)
    if add_arguments:
        add_arguments(p)
    args = p.parse_args(argv)
    if study is None:
        study = open_study(args.study, args.finished_only)
        if scene_by_scene or args.preset:
            study, _ = one_scene(study, args.preset)
    if not study.used:
        raise SystemExit(f"{args.study}: no usable run (of {len(study.runs)} read)")
    return args, study


def result_file(stem, figures_dir=None, default_study=None):
    """A study's json: <figures_dir>/<stem>.json (figures/<default_study>/ without a folder)."""
    folder = paths.FIGURES / default_study if figures_dir is None else Path(figures_dir)
    return folder / f"{stem}.json"


def write_result(target, data):
    """Write a study's json (its numbers and decisions) and say so."""
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(json.dumps(data, indent=1))
    print(f"wrote {target}")
    return target


def read_result(source, study_module, study_dir):
    """A study's json for a figure, or exit naming the command that writes it."""
    if not source.exists():
        raise SystemExit(f"{source}: not found (run python3 -m {study_module} {study_dir} first)")
    return json.loads(source.read_text())


def write_result_and_report(name, data, figures_override, output_override, report_text):
    """A cross-study's json (figures/<name>/<name>.json) and its report (reports/<name>.md, or the
    override), report_text(data, figures, output) giving the text; returns the report's path."""
    figures = figures_dir(name, figures_override)
    write_result(result_file(name, figures), data)
    output = Path(output_override) if output_override else paths.report_file(name)
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(report_text(data, figures, output))
    print(f"wrote {output}")
    return output
