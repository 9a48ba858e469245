"""The onset of fragmentation against the start of shear: python3 -m postproc.studies.onset runs/onset_start

Reads a study whose runs differ in the start option (materials/sweeps/
onset_start.table: rigid_clusters, affine, rest) and gives, per rate and
start, over the seeds (mean +- SE): the onset strain (first strain where <k>
falls below 90 % of <k>(0), the report's criterion), <k>/<k>(0) at the
paper's onset strain 0.5, and the fraction of bonds broken by gamma 0.3 (the
early window where the start of shear can decide breakage; docs/running.md, "How the shear starts").
Runs that stopped on a numerical failure are counted, not used.

Writes figures/<study>/onset_by_start.json; report_section(output) turns it
into the Markdown of reports/<study>.md. The figure is
postproc/figures/onset_by_start.py.
"""
import json

from postproc import cli, estimates
from postproc.base import paths
from postproc.paper import PAPER
from postproc.runs import group_by
from postproc.text import fmt, fmt_estimate, link, table

STEM = "onset_by_start"
STUDY = "onset_start"
EARLY_STRAIN = 0.3  # the early window where the start of shear can decide breakage (this study's choice)
STARTS = ("rigid_clusters", "affine", "rest")  # the options of yade_scripts/run_config.py, default first


def paper_onset():
    """The strain where the paper sees <k> start to fall (postproc.paper.PAPER)."""
    return PAPER["onset"]["value"]


def result_file(figures_dir=None):
    """figures/onset_start/onset_by_start.json (or in the given figures folder)."""
    return cli.result_file(STEM, figures_dir, STUDY)


def by_start(runs):
    """{start option: [runs]}, the start each run.json records."""
    return group_by(runs, lambda r: r.config["start"])


def start_measurements(runs):
    """Onset, <k>/<k>(0) at the paper's onset and broken fraction by EARLY_STRAIN over the runs."""
    values = {
        "onset": [estimates.onset_strain(r.column("gamma"), estimates.mean_fragment_size(r)) for r in runs],
        "k_ratio_at_paper_onset": [estimates.at_strain(r, estimates.k_ratio, paper_onset()) for r in runs],
        "broken_by_early_strain": [estimates.at_strain(r, estimates.broken_fraction, EARLY_STRAIN) for r in runs],
    }
    result = {"runs": len(runs)}
    for key, per_run in values.items():
        e = estimates.estimate_over_runs(per_run)
        result[key] = [e.value, e.stderr, e.n]
    return result


def measure(study):
    """The json's content: {log_rate: {start: measurements and the count of failed runs}} and the criteria."""
    failed = [r for r in study.runs if r.failed]
    rates = {}
    for log_rate, runs in sorted(study.by_rate.items()):
        groups = by_start(runs)
        rates[str(log_rate)] = {
            start: dict(start_measurements(groups[start]),
                        failed=sum(1 for r in failed if r.log_rate == log_rate and r.config["start"] == start))
            for start in STARTS if start in groups}
    return {"paper_onset": paper_onset(), "early_strain": EARLY_STRAIN, "onset_fraction": estimates.ONSET_FRACTION,
            "rates": rates}


def main(argv=None):
    args, study = cli.start(argv, __doc__.splitlines()[0])
    data = measure(study)
    cli.write_result(result_file(cli.figures_dir(study.path, args.figures)), data)
    return 0


def report_section(output, source=None):
    """The report's section on the start of shear (written at output), from the json (default result_file())."""
    source = result_file() if source is None else source
    lines = ["## The onset of fragmentation against the start of shear", ""]
    if not source.exists():
        return "\n".join(lines + ["Not measured yet (`make study-onset`).", ""])
    data = json.loads(source.read_text())
    rows = []
    for log_rate, starts in data["rates"].items():
        for start, m in starts.items():
            fell = m["onset"][2]
            onset = fmt_estimate(m["onset"]) + (f" ({fell} of {m['runs']} fell)" if fell < m["runs"] else "")
            rows.append([f"10^{float(log_rate):g}", start, m["runs"], m["failed"], onset,
                         fmt_estimate(m["k_ratio_at_paper_onset"]), fmt_estimate(m["broken_by_early_strain"])])
    png = source.with_suffix(".png")
    lines += [f"Each start option over the same scenes and seeds ({paths.display(source)}), "
              f"mean +- SE over the runs: the onset strain (<k> below {fmt(100 * data['onset_fraction'])} % "
              f"of <k>(0), over the runs that fell that far), <k>/<k>(0) at gamma = {fmt(data['paper_onset'])} (the paper's onset), and the "
              f"fraction of bonds broken by gamma = {fmt(data['early_strain'])}. Failed runs (a numerical "
              f"failure) are counted, not used.", "",
              table(["gamma_dot*", "start", "runs", "failed", "onset strain",
                     f"<k>/<k>(0) at {fmt(data['paper_onset'])}",
                     f"bonds broken by {fmt(data['early_strain'])}"], rows), "",
              f"![onset against the start]({link(png, output)})", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
