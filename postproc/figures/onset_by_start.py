"""The onset of fragmentation against the start of shear:
python3 -m postproc.figures.onset_by_start runs/onset_start

Reads a study whose runs differ in the start option (materials/sweeps/
onset_start.table: rigid_clusters, affine, rest) and gives, per rate and
start, over the seeds (mean +- SE): the onset strain (first strain where <k>
falls below 90 % of <k>(0), the report's criterion), <k>/<k>(0) at the
paper's onset strain 0.5, and the fraction of bonds broken by gamma 0.3 (the
strain over which DESIGN.md section 4 says the start decides breakage).
Runs that stopped on a numerical failure are counted, not used.

Writes figures/<study>/onset_by_start.png|pdf and .json; report_section(output)
turns the json into REPORT.md's Markdown.
"""
import json
import os

import numpy as np

from postproc import paths
from postproc.figures import common

STEM = "onset_by_start"
STUDY = "onset_start"
EARLY_STRAIN = 0.3  # DESIGN.md section 4: the start decides how much breaks in the first 0.3
STARTS = ("rigid_clusters", "affine", "rest")  # the options of yade_scripts/run_config.py, default first


def paper_onset():
    """The strain where the paper sees <k> start to fall (postproc/report.py's PAPER)."""
    from postproc.report import PAPER  # deferred: report imports this module
    return PAPER["onset"]["value"]


def result_file(figures_dir=None):
    """figures/onset_start/onset_by_start.json (or in the given figures folder)."""
    return (paths.FIGURES / STUDY if figures_dir is None else figures_dir) / f"{STEM}.json"


def by_start(runs):
    groups = {}
    for run in runs:
        groups.setdefault(run.config["start"], []).append(run)
    return groups


def at_strain(run, column, strain):
    """The column at strain, relative to its first row (nan if the run stops before)."""
    gamma, values = run.column("gamma"), run.column(column)
    return float(np.interp(strain, gamma, values) / values[0]) if gamma[-1] >= strain else float("nan")


def start_measurements(runs):
    """Onset, <k>/<k>(0) at the paper's onset and broken fraction by EARLY_STRAIN over the runs."""
    estimates = {
        "onset": [common.onset_strain(r.column("gamma"), common.mean_fragment_size(r)) for r in runs],
        "k_ratio_at_paper_onset": [at_strain(r, "mean_fragment_size", paper_onset()) for r in runs],
        "broken_by_early_strain": [1.0 - at_strain(r, "intact_bonds", EARLY_STRAIN) for r in runs],
    }
    result = {"runs": len(runs)}
    for key, values in estimates.items():
        e = common.estimate_over_runs(values)
        result[key] = [e.value, e.stderr, e.n]
    return result


def measure(study):
    """{log_rate: {start: measurements and the count of failed runs}} of a study."""
    failed = [r for r in study.runs if r.failed]
    rates = {}
    for log_rate, runs in sorted(study.by_rate.items()):
        groups = by_start(runs)
        rates[str(log_rate)] = {
            start: dict(start_measurements(groups[start]),
                        failed=sum(1 for r in failed if r.log_rate == log_rate and r.config["start"] == start))
            for start in STARTS if start in groups}
    return {"paper_onset": paper_onset(), "early_strain": EARLY_STRAIN, "onset_fraction": common.ONSET_FRACTION,
            "rates": rates}


def plot(study, output):
    import matplotlib.pyplot as plt
    rates = sorted(study.by_rate)
    fig, axes = plt.subplots(2, len(rates), figsize=(4.2 * len(rates), 6.4), squeeze=False, sharex=True)
    for column, log_rate in enumerate(rates):
        groups = by_start(study.by_rate[log_rate])
        for start in STARTS:
            if start not in groups:
                continue
            for row, name in enumerate(("mean_fragment_size", "intact_bonds")):
                curve = common.ensemble(groups[start], lambda r, c=name: r.column(c) / r.column(c)[0])
                ax = axes[row, column]
                line, = ax.plot(curve.gamma, curve.mean, label=f"{start} ({curve.n_runs} runs)")
                ax.fill_between(curve.gamma, curve.mean - curve.sem, curve.mean + curve.sem,
                                color=line.get_color(), alpha=0.25, linewidth=0)
        for row, label in enumerate((r"$\langle k\rangle / \langle k\rangle(0)$", "intact bonds / initial")):
            ax = axes[row, column]
            ax.set_yscale("log")
            ax.axvline(paper_onset(), color="0.5", linestyle=":", linewidth=1)
            if column == 0:
                ax.set_ylabel(label)
        axes[0, column].axhline(common.ONSET_FRACTION, color="0.5", linestyle="--", linewidth=1)
        axes[0, column].set_title(common.rate_label(log_rate))
        axes[1, column].set_xlabel(r"$\gamma$")
    widest = max(range(len(rates)), key=lambda c: len(by_start(study.by_rate[rates[c]])))
    axes[0, widest].legend(fontsize=8)  # the panel with the most starts
    common.add_caption(fig, common.caption(
        study, "gamma 0-1", study.by_rate,
        f"mean +- SE over seeds; dashed: {common.ONSET_FRACTION:g} of <k>(0) (the onset criterion); "
        f"dotted: gamma = {paper_onset():g}, where the paper sees <k> start to fall"))
    return common.save(fig, study.path, STEM, output)


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0])
    data = measure(study)
    target = result_file(common.figures_dir(study.path, args.figures))
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(json.dumps(data, indent=1))
    plot(study, args.figures)
    print(f"wrote {target}")
    return 0


def fmt_estimate(entry, digits=2):
    from postproc.report import fmt
    value, stderr, n = entry
    return "-" if n == 0 else f"{fmt(value)} +- {fmt(stderr, digits)}"


def report_section(output):
    """REPORT.md's section on the start of shear, from the json of main()."""
    from postproc.report import fmt, table  # deferred: report imports this module
    source = result_file()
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
    lines += [f"Each start option over the same scenes and seeds ({os.path.relpath(source, paths.ROOT)}), "
              f"mean +- SE over the runs: the onset strain (<k> below {fmt(100 * data['onset_fraction'])} % "
              f"of <k>(0), over the runs that fell that far), <k>/<k>(0) at gamma = {fmt(data['paper_onset'])} (the paper's onset), and the "
              f"fraction of bonds broken by gamma = {fmt(data['early_strain'])}. Failed runs (a numerical "
              f"failure) are counted, not used.", "",
              table(["gamma_dot*", "start", "runs", "failed", "onset strain",
                                     f"<k>/<k>(0) at {fmt(data['paper_onset'])}",
                                     f"bonds broken by {fmt(data['early_strain'])}"], rows), "",
              f"![onset against the start]({os.path.relpath(png, output.parent)})", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
