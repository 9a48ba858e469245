"""Model variants against cost: python3 -m postproc.studies.accuracy_variants runs/accuracy_variants --default-variant V

Reads a study whose runs differ in the model variant (materials/sweeps/accuracy_variants.table;
each run's variant is the one its run.json records) and, per rate, compares each variant's
ensemble with that of the reference variant (the most faithful one) on the observables of
postproc/accuracy.py. Cost is the wall time per unit strain on one core. The choice is the
cheapest variant (cost summed over the rates) that is adequate at every rate, unless the
default (--default-variant: the default of materials/variants.toml, passed in by the Makefile,
since postproc does not read materials/) is adequate and the saving is not resolved. Writes
figures/<study>/speed_accuracy_variants.json (the chart is postproc/figures/
speed_accuracy_variants.py); report_section() turns it into the Markdown of reports/<study>.md.
"""
import json
import math

import numpy as np

from postproc import cli
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM, OBSERVABLES, TEXT_LABELS, compare_row, error_text, observables
from postproc.base import paths
from postproc.runs import group_by
from postproc.studies import onset
from postproc.text import fmt, link, rate_text, table

STUDY = "accuracy_variants"
STEM = "speed_accuracy_variants"
# The most faithful variant: a bond broken in shear becomes an ordinary contact (mu, the
# dashpot) at the next step, as in the paper (materials/variants.toml).
REFERENCE_VARIANT = "frictvisco_check1"


def result_file(figures_dir=None):
    """figures/accuracy_variants/speed_accuracy_variants.json (or in the given figures folder)."""
    return cli.result_file(STEM, figures_dir, STUDY)


def runs_by_variant(runs):
    """{variant: [runs]}, the variant each run.json records."""
    return group_by(runs, lambda r: r.config["variant"])


def wall_per_strain_se(runs):
    """Seed-to-seed standard error of the wall time per unit strain (nan for one run)."""
    values = np.array([r.wall_time_s / r.gamma_reached for r in runs])
    return float(np.std(values, ddof=1) / math.sqrt(len(values))) if len(values) > 1 else math.nan


def onset_over_runs(runs):
    """(mean, SE) over the runs of the strain where <k> first falls below 90 % of <k>(0)
    (the report's onset; shown beside the observables, not part of the adequacy test)."""
    value, stderr, _ = onset.start_measurements(runs)["onset"]
    return value, stderr


def variant_observables(runs):
    """postproc.accuracy.observables plus the SE of the cost and the onset of fragmentation."""
    return dict(observables(runs), wall_s_per_strain_se=wall_per_strain_se(runs), onset=onset_over_runs(runs))


def failures_by_variant(runs):
    """{variant: [status of each failed run]}: a run that stopped on a numerical failure."""
    failed = {}
    for run in runs:
        if run.failed:
            failed.setdefault(run.config["variant"], []).append(run.status)
    return failed


def compare(by_variant, reference, failed=None):
    """One rate: each variant's errors against the reference variant, with their verdicts.

    failed ({variant: [status]}) lists runs that stopped on a numerical failure: a variant with
    any is not adequate, whatever its finished runs give."""
    failed = failed or {}
    if reference not in by_variant:
        raise SystemExit(f"the reference variant {reference} has no runs at this rate "
                         f"(variants: {', '.join(sorted(by_variant))})")
    rows = []
    for name in sorted(by_variant, key=lambda v: by_variant[v]["wall_s_per_strain"]):
        obs = by_variant[name]
        row = compare_row(obs, by_variant[reference], name == reference)
        row["failed_runs"] = len(failed.get(name, []))
        row["adequate"] = row["adequate"] and not row["failed_runs"]
        rows.append(dict(variant=name, wall_s_per_strain_se=obs.get("wall_s_per_strain_se", math.nan),
                         onset=obs.get("onset"), **row))
    return {"rows": rows, "failed": failed}


def cheapest_adequate(by_rate):
    """The variant adequate at every rate with the least wall time per unit strain summed over the rates.

    Only variants measured at every rate, and with no failed run, compete; the reference is
    adequate by definition.
    """
    per_rate = [{r["variant"]: r for r in comparison["rows"]} for comparison in by_rate.values()]
    everywhere = set.intersection(*(set(rows) for rows in per_rate))
    everywhere -= {v for comparison in by_rate.values() for v in comparison.get("failed", {})}
    adequate = [v for v in everywhere if all(rows[v]["adequate"] for rows in per_rate)]
    return min(adequate, key=lambda v: sum(rows[v]["wall_s_per_strain"] for rows in per_rate))


def saving_against(by_rate, chosen, default):
    """Per rate: the wall time per unit strain the chosen variant saves against the default, with
    the combined SE of the two costs (wall times vary with the machine's load: a saving within
    2 SE is not resolved)."""
    saving = {}
    for log_rate, comparison in by_rate.items():
        rows = {r["variant"]: r for r in comparison["rows"]}
        a, b = rows[default], rows[chosen]
        saving[str(log_rate)] = {"saving": a["wall_s_per_strain"] - b["wall_s_per_strain"],
                                 "uncertainty": math.hypot(a["wall_s_per_strain_se"], b["wall_s_per_strain_se"])}
    return saving


def choose(by_rate, cheapest, default, saving):
    """(choice, reason): the cheapest adequate variant, unless the default is adequate too and
    the saving against it is not resolved (within 2 SE of the costs at some rate): wall times
    vary with the machine's load, and a default is not changed for noise."""
    default_adequate = all({r["variant"]: r for r in c["rows"]}.get(default, {}).get("adequate", False)
                           for c in by_rate.values())
    if cheapest == default:
        return default, "the default is the cheapest adequate variant"
    if not default_adequate:
        return cheapest, "the default is not adequate at every rate"
    unresolved = [k for k, s in saving.items() if not s["saving"] > ADEQUATE_SIGMAS * s["uncertainty"]]
    if unresolved:
        return default, (f"the default is adequate, and the cheapest adequate variant {cheapest} saves no more "
                         f"than {ADEQUATE_SIGMAS:g} SE of the cost at 10^{', 10^'.join(f'{float(k):g}' for k in unresolved)}")
    return cheapest, f"it saves more than {ADEQUATE_SIGMAS:g} SE of the cost against the default at every rate"


def summarise(by_rate, reference, default):
    """The json's content: per rate the rows, the reference, the default and the choice."""
    cheapest = cheapest_adequate(by_rate)
    cost = {v: sum({r["variant"]: r for r in c["rows"]}[v]["wall_s_per_strain"] for c in by_rate.values())
            for v in (cheapest, default, reference)}
    saving = saving_against(by_rate, cheapest, default)
    choice, reason = choose(by_rate, cheapest, default, saving)
    return {"reference": reference, "default": default, "cheapest_adequate": cheapest, "choice": choice,
            "choice_reason": reason, "wall_s_per_strain_summed_over_rates": cost, "saving_against_default": saving,
            "adequate_sigmas": ADEQUATE_SIGMAS, "gamma_from": GAMMA_FROM,
            "rates": {str(k): v for k, v in by_rate.items()}}


def measure(study, default, reference=REFERENCE_VARIANT):
    """The json's content for a study (see summarise)."""
    by_rate = {}
    for log_rate, runs in sorted(study.by_rate.items()):
        failed = failures_by_variant(r for r in study.runs if r.log_rate == log_rate)
        by_rate[log_rate] = compare({v: variant_observables(rs) for v, rs in runs_by_variant(runs).items()},
                                    reference, failed)
    return summarise(by_rate, reference, default)


def main(argv=None):
    def add_arguments(p):
        p.add_argument("--default-variant", required=True,
                       help="the runs' default variant (the default of materials/variants.toml)")
    args, study = cli.start(argv, __doc__.splitlines()[0], add_arguments)
    result = measure(study, args.default_variant)
    cli.write_result(result_file(cli.figures_dir(study.path, args.figures)), result)
    for log_rate, comparison in result["rates"].items():
        print(f"{rate_text(float(log_rate))}: adequate: "
              + ", ".join(r["variant"] for r in comparison["rows"] if r["adequate"]))
        for variant, statuses in comparison["failed"].items():
            print(f"  {variant}: {len(statuses)} failed run(s), e.g. {statuses[0]}")
    print(f"cheapest variant adequate at every rate: {result['cheapest_adequate']} (default {result['default']})")
    print(f"choice: {result['choice']} ({result['choice_reason']})")
    return 0


def saving_text(data):
    """', which it saves 1.2 +- 0.4 s per unit strain at 10^-3, ...' (nothing if it is the default)."""
    if data["cheapest_adequate"] == data["default"]:
        return ""
    parts = [f"{fmt(s['saving'], 2)} +- {fmt(s['uncertainty'], 2)} s at 10^{float(k):g}"
             for k, s in data["saving_against_default"].items()]
    return ", against which it saves " + ", ".join(parts) + " per unit strain (mean +- SE)"


def report_section(output, source=None):
    """The report's section on the model variants (written at output), from the json (default result_file())."""
    lines = ["## Model variants against cost", ""]
    source = result_file() if source is None else source
    if not source.exists():
        return "\n".join(lines + ["Model variants against cost: not measured yet (`make study-accuracy`).", ""])
    data = json.loads(source.read_text())
    rows, failures = [], []
    for log_rate, comparison in data["rates"].items():
        for r in comparison["rows"]:
            reference = r["variant"] == data["reference"]
            rows.append([f"10^{float(log_rate):g}", r["variant"] + (" (reference)" if reference else "")
                         + (" (default)" if r["variant"] == data["default"] else ""), r["runs"],
                         f"{fmt(r['wall_s_per_strain'])} +- {fmt(r['wall_s_per_strain_se'], 2)}",
                         *(("-" if reference else error_text(r[k]))
                           for k in OBSERVABLES),
                         "-" if reference else ("yes" if r["adequate"] else "no"),
                         "-" if not r.get("onset") else f"{fmt(r['onset'][0])} +- {fmt(r['onset'][1], 2)}"])
    for log_rate, comparison in data["rates"].items():
        for variant, statuses in comparison.get("failed", {}).items():
            failures.append(f"`{variant}` at 10^{float(log_rate):g}: {len(statuses)} run(s) stopped "
                            f"({statuses[0].removeprefix('failed: ')})")
    png = source.with_suffix(".png")
    lines += [f"Each variant of `materials/variants.toml` in the ablation ({paths.display(source)}) "
              f"against the most faithful one, `{data['reference']}`, per rate: errors of ln<k> and -Pxy "
              f"(averaged over gamma >= {fmt(data['gamma_from'])}), of the P(k) exponent at the last "
              f"snapshot and of the bond onset, with {fmt(data['adequate_sigmas'])} combined seed-to-seed standard errors; a variant "
              f"is adequate where every error stays within them. Cost: wall time per unit strain on one core "
              f"(mean +- SE over the runs). The last column, beside the test, is the strain where <k> first "
              f"falls below 90 % of <k>(0) (mean +- SE over the runs). The cheapest variant adequate at every rate is "
              f"`{data['cheapest_adequate']}`; the default is `{data['default']}`{saving_text(data)}. "
              f"Choice: `{data['choice']}` ({data['choice_reason']}).", "",
              table(["gamma_dot*", "variant", "runs", "wall s per unit strain",
                     *(f"error of {TEXT_LABELS[k]}" for k in OBSERVABLES), "adequate", "onset strain"], rows), "",
              *([("Failed runs (a variant with any is not adequate): " + "; ".join(failures) + "."), ""]
                if failures else []),
              f"![model variants against cost]({link(png, output)})", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
