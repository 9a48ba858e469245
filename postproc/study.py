"""One study from its run folders (or its archive) to its report: measure -> json -> figures -> report.

    python3 -m postproc.study STUDY [--archive] [--step measure|figures|report ...]

STUDY is a study's name (runs/<study>/, results/<study>/ with --archive); its kind, and so its
steps, come from postproc/studies/registry.py. Each step is the module's own command, run from
the repository root in a process of its own (python3 -m <module> ...), so a step that fails stops
the pipeline with its exit status. YADE-free.
"""
import argparse
import subprocess
import sys

from materials import params
from postproc.base import paths
from postproc.studies import registry

STEPS = ("measure", "figures", "report")


def options(module):
    """What a step needs from the parameter files beyond the study folder."""
    if module == "postproc.figures.speed_accuracy_dt":
        return ["--default-dt", str(params.default_dt())]
    if module == "postproc.studies.accuracy_variants":
        return ["--default-variant", params.load_variant().name]
    return []


def folders(study):
    """The study folders' names a study reads (its own, or its kind's reads; none for one of archives)."""
    kind = registry.KINDS[registry.kind_of(study)]
    return (kind.reads or (study,)) if kind.runs else ()


def steps(study, archive=False, only=STEPS):
    """[(step, command)] of a study, in order; commands are argv lists run from the repository root."""
    kind_name = registry.kind_of(study)
    kind = registry.KINDS[kind_name]
    root = "results" if archive else "runs"
    source = [f"{root}/{name}" for name in folders(study)] + [
        f"{root}/{name}" for name in kind.optional if (paths.ROOT / root / name).is_dir()]
    planned = ([("measure", kind.measure)] if kind.measure else []) + [("figures", m) for m in kind.figures]
    # a figure of a study that reads other folders draws from the study's json alone
    commands = [(step, [sys.executable, "-m", module, *(source if step == "measure" or not kind.reads else []),
                        *options(module)]) for step, module in planned]
    if kind.report:
        commands.append(("report", [sys.executable, "-m", "postproc.report", *source, "--kind", kind_name]))
    return [(step, command) for step, command in commands if step in only]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", help="the study's name (its folder under runs/ or results/)")
    p.add_argument("--archive", action="store_true", help="read results/<study>/ (its committed archive), not runs/")
    p.add_argument("--step", action="append", choices=STEPS, help="only these steps (default: all, in order)")
    args = p.parse_args(argv)
    name = args.study.rstrip("/").rpartition("/")[2]
    for folder in ((paths.RESULTS if args.archive else paths.RUNS) / f for f in folders(name)):
        if not folder.is_dir():
            print(f"study: {paths.display(folder)} is not a study folder ({'make unpack' if args.archive else 'make sweep'} "
                  f"makes it)", file=sys.stderr)
            return 2
    for step, command in steps(name, args.archive, tuple(args.step or STEPS)):
        print(f"study {name}: {step}: {' '.join(command[1:])}", flush=True)
        done = subprocess.run(command, cwd=paths.ROOT)
        if done.returncode:
            print(f"study {name}: {step} failed (exit {done.returncode})", file=sys.stderr)
            return done.returncode
    return 0


if __name__ == "__main__":
    sys.exit(main())
