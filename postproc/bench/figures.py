"""Benchmark of every figure and the report on a synthetic study of paper-sized runs (make bench-figures).

Run: python3 -m postproc.bench.figures [--runs-per-rate 10] [--disks 30000] [--rows 1000] [--keep DIR]
Builds, in a temporary folder, 3 rates x 10 seeds = 30 run folders with the
synthetic study of postproc/synthetic_study.py (run.json, timeseries.csv of 1000 rows
to gamma = 10, five compressed snapshots of 30 000 disks at gamma = 0, 0.5,
1, 5 and 10), then times postproc.figures.all and postproc.report on it. The
target is under 60 s.
"""
import argparse
import tempfile
import time
from pathlib import Path

from postproc import report
from postproc.figures import all as all_figures
from postproc.synthetic_study import write_synthetic_study


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs-per-rate", type=int, default=10)
    p.add_argument("--disks", type=int, default=30_000)
    p.add_argument("--rows", type=int, default=1000)
    p.add_argument("--keep", default=None, help="build the study here and keep it (default: a temp folder)")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(args.keep) if args.keep else Path(tmp)
        study = base / "bench"
        start = time.perf_counter()
        folders = write_synthetic_study(study, seeds=range(args.runs_per_rate), n_disks=args.disks, n_rows=args.rows)
        built = time.perf_counter() - start
        print(f"built {len(folders)} runs ({args.disks} disks, {args.rows} rows, 5 snapshots each) in {built:.1f} s")
        start = time.perf_counter()
        all_figures.main([str(study), "--figures", str(base / "figures")])
        figures_s = time.perf_counter() - start
        start = time.perf_counter()
        report.main([str(study), "--figures", str(base / "figures"), "--output", str(base / "reports" / "bench.md")])
        report_s = time.perf_counter() - start
    print(f"figures {figures_s:.1f} s + report {report_s:.1f} s = {figures_s + report_s:.1f} s (target < 60 s)")
    return figures_s + report_s


if __name__ == "__main__":
    main()
