"""Scene size against accuracy: python3 -m postproc.studies.accuracy_scene runs/accuracy_scene

Reads a study whose runs differ in scene preset (materials/sweeps/
accuracy_scene.table: demo, lite, paper) and, per rate, compares each
preset's ensemble with that of the largest scene (the paper's, when present:
the reference) on the observables of postproc/accuracy.py: ln <k> and -Pxy
averaged over the transient, alpha of P(k) at the last snapshot. Cost is the
wall time per unit strain on one core, next to the disk count.

What the comparison can resolve. The uncertainty of an error is the combined
seed-to-seed SE of the two ensembles. A scene of n clusters averages over n
of them, so its SE shrinks roughly as 1 / sqrt(n x seeds): the paper scene
(40 clusters) is ~3x less noisy than demo (4) and ~1.8x less than lite (12).
The combined SE is therefore set by the small scene, and an error below
twice that SE is "not resolved", not "absent". With three seeds the SE itself
is uncertain by ~50 %, so a verdict near the 2-SE line is borderline.

<k> and cluster size. ln <k> is compared as in every accuracy study, but the
presets do not start at the same <k>. Nominally it is the mean cluster size,
(N_small + N_large) / 2 for equal numbers of both: 750 for lite and paper,
375 for demo (250/500-disk clusters); the first row (gamma = 0, after one
step) is lower, because bonds created beyond their strength break at once and
every disk they release counts as a fragment (measured at 10^-2.5: demo
350 +- 25, lite 614 +- 69, paper 547 +- 34, SE over 3 seeds). The figure and
json therefore also give ln(<k> / <k>_0), the transient mean of ln <k> less
that of its first row, with the same 2-SE test (beside the verdict of the
three standard observables, not in it). Which of the two is the fair one
depends on the rate: where clusters are ground to a few disks by gamma 0.5
(10^-2.5: transient <k> ~ 1.5 in every scene) ln <k> no longer remembers <k>_0
and ln(<k>/<k>_0) measures mostly ln <k>_0; where <k> stays near <k>_0 (slow
rates) ln <k> measures mostly ln <k>_0 and the normalised one is fair.

Writes figures/<study>/speed_accuracy_scene.json (the numbers; the chart is
postproc/figures/speed_accuracy_scene.py); report_section(output) turns it
into the Markdown of reports/<study>.md.
"""
import json
import math

import numpy as np

from postproc import cli, estimates
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM, OBSERVABLES, compare_row, error_text, observables, transient_mean
from postproc.base import paths
from postproc.runs import group_by
from postproc.studies import onset
from postproc.text import fmt, fmt_estimate, link, rate_text, table

STEM = "speed_accuracy_scene"
STUDY = "accuracy_scene"
NORMALISED = "ln_k_over_k0"


def result_file(figures_dir=None):
    """figures/accuracy_scene/speed_accuracy_scene.json (or in the given figures folder)."""
    return cli.result_file(STEM, figures_dir, STUDY)


# ---------------------------------------------------------------- measurements

def by_preset(runs):
    """{preset: [runs]} of one rate."""
    return group_by(runs, lambda r: r.preset)


def normalised_log_size(runs):
    """(mean, SE) over runs of the transient mean of ln(<k> / <k> at gamma = 0)."""
    per_run = []
    for run in runs:
        size = estimates.mean_fragment_size(run)
        per_run.append(transient_mean(run, np.log(size / size[0])))
    estimate = estimates.estimate_over_runs(per_run)
    return estimate.value, estimate.stderr


def disk_steps_per_s(run):
    """The run's throughput: disks x steps done / wall time."""
    steps_per_strain = 1.0 / (run.rate * run.config["dt"])
    return run.n_disks * run.gamma_reached * steps_per_strain / run.wall_time_s


def scene_measurements(runs):
    """Observables of one preset's ensemble plus its scene size and throughput."""
    obs = observables(runs)
    initial = estimates.estimate_over_runs([estimates.mean_fragment_size(r)[0] for r in runs])
    obs.update(
        disks=int(np.median([r.n_disks for r in runs])),
        clusters=int(np.median([r.n_clusters for r in runs])),
        initial_mean_k=(initial.value, initial.stderr),
        disk_steps_per_s=float(np.mean([disk_steps_per_s(r) for r in runs])),
        seeds=sorted(r.seed for r in runs), partial=sum(r.partial for r in runs),
        gamma_reached=float(min(r.gamma_reached for r in runs)),
    )
    obs[NORMALISED] = normalised_log_size(runs)
    early = onset.start_measurements(runs)  # beside the comparison, not part of it
    obs.update(onset=early["onset"], k_ratio_at_paper_onset=early["k_ratio_at_paper_onset"])
    return obs


# ---------------------------------------------------------------- comparison

def reference_preset(measured):
    """The preset with the most disks: the scene closest to the paper's (the paper's, when present)."""
    return max(measured, key=lambda p: measured[p]["disks"])


def normalised_comparison(obs, ref):
    """The ln(<k>/<k>_0) error with its uncertainty and whether it is within ADEQUATE_SIGMAS of it."""
    (value, se), (ref_value, ref_se) = obs[NORMALISED], ref[NORMALISED]
    error, sigma = abs(value - ref_value), math.hypot(se, ref_se)
    return {"value": value, "reference": ref_value, "error": error, "uncertainty": sigma,
            "within": bool(error <= ADEQUATE_SIGMAS * sigma)}


def relative_errors(row):
    """Each observable's error over |reference| (nan for a zero reference)."""
    return {k: (row[k]["error"] / abs(row[k]["reference"]) if row[k]["reference"] else math.nan)
            for k in OBSERVABLES}


def compare(measured):
    """Per preset (fewest disks first): errors against the largest scene, its uncertainty, cost."""
    reference = reference_preset(measured)
    ref = measured[reference]
    rows = []
    for preset in sorted(measured, key=lambda p: measured[p]["disks"]):
        obs = measured[preset]
        row = dict(preset=preset, **compare_row(obs, ref, preset == reference))
        row.update({k: obs[k] for k in ("disks", "clusters", "initial_mean_k", "disk_steps_per_s", "seeds",
                                        "partial", "gamma_reached", "alpha_strain")})
        row.update({k: obs.get(k) for k in ("onset", "k_ratio_at_paper_onset")})
        row["relative_error"] = relative_errors(row)
        row[NORMALISED] = normalised_comparison(obs, ref)
        row["own_se"] = {k: obs[k][1] for k in OBSERVABLES}
        row["alpha_strain_matches"] = obs["alpha_strain"] == ref["alpha_strain"]
        row["cost_vs_reference"] = obs["wall_s_per_strain"] / ref["wall_s_per_strain"]
        rows.append(row)
    return {"reference_preset": reference, "rows": rows}


def verdict_text(result):
    return "; ".join(f"{rate_text(k)}: " + ", ".join(
        f"{r['preset']} {'adequate' if r['adequate'] else 'not adequate'}"
        for r in v["rows"] if r["preset"] != v["reference_preset"]) for k, v in result.items())


def measure(study):
    """{log_rate: the comparison of that rate's presets}."""
    return {log_rate: compare({p: scene_measurements(rs) for p, rs in by_preset(runs).items()})
            for log_rate, runs in sorted(study.by_rate.items())}


def main(argv=None):
    args, study = cli.start(argv, __doc__.splitlines()[0])
    result = measure(study)
    cli.write_result(result_file(cli.figures_dir(study.path, args.figures)), {str(k): v for k, v in result.items()})
    for log_rate, comparison in result.items():
        print(f"{rate_text(log_rate)}: reference {comparison['reference_preset']}; {verdict_text({log_rate: comparison})}")
    return 0


# ---------------------------------------------------------------- report

def report_headers():
    """The columns of report_rows, in its order (the paper-scene report's scale rungs use them too)."""
    return ["gamma_dot*", "preset", "disks", "runs", "wall s per unit strain", "ln<k>", "-Pxy", "alpha",
            "error of ln<k>", "error of ln(<k>/<k>_0)", "error of -Pxy", "error of alpha",
            "error of the bond onset", "adequate", "onset strain", f"<k>/<k>(0) at {fmt(onset.paper_onset())}"]


def report_rows(data):
    rows = []
    for log_rate, comparison in data.items():
        for r in comparison["rows"]:
            is_reference = r["preset"] == comparison["reference_preset"]
            errors = ["reference" if is_reference else
                      error_text(r[k])
                      for k in ("ln_k", NORMALISED, "shear_stress", "alpha", "bond_onset")]
            rows.append([f"10^{float(log_rate):g}", r["preset"], r["disks"], r["runs"],
                         fmt(r["wall_s_per_strain"]), fmt(r["ln_k"]["value"]), fmt(r["shear_stress"]["value"]),
                         fmt(r["alpha"]["value"]), *errors,
                         "-" if is_reference else ("yes" if r["adequate"] else "no"),
                         *(fmt_estimate(r[k]) if r.get(k) else "-"
                           for k in ("onset", "k_ratio_at_paper_onset"))])
    return rows


def initial_size_text(data):
    """'initial <k>: demo 375, lite 750, paper 750' (means over the runs of the first rate)."""
    rows = next(iter(data.values()))["rows"]
    return "initial <k>: " + ", ".join(f"{r['preset']} {fmt(r['initial_mean_k'][0])}" for r in rows)


def report_section(output, source=None):
    """The scene-size study as Markdown for its report (written at output), from its json (default result_file())."""
    source = result_file() if source is None else source
    if not source.exists():
        return "Scene size against accuracy: not measured yet (`make study-accuracy`).\n"
    data = json.loads(source.read_text())
    references = ", ".join(sorted({v["reference_preset"] for v in data.values()}))
    png = source.with_suffix(".png")
    text = [f"Scene size against accuracy ({paths.display(source)}): each preset's transient means "
            f"(gamma >= {GAMMA_FROM}) and alpha at the last snapshot against the largest scene ({references}), "
            f"with twice the combined seed-to-seed standard error; a preset is adequate when ln<k>, -Pxy, "
            f"alpha and the bond onset ({fmt(100 * estimates.ONSET_BROKEN_FRACTION)} % of the bonds broken) all stay within it. A scene's seed spread falls roughly as one over the root of its "
            f"clusters, so the small scenes set that uncertainty, and with three seeds the standard errors "
            f"themselves are uncertain by about half: an error within it is not resolved, not shown absent. The presets' clusters differ in size ({initial_size_text(data)}), an "
            f"offset in ln<k> that ln(<k>/<k>_0) removes; which of the two is fair depends on the rate (see "
            f"the docstring of postproc/studies/{STUDY}.py): where the clusters are ground to a few disks "
            f"by gamma {GAMMA_FROM:g}, ln<k> has forgotten <k>_0 and the normalised one is not the fair one. "
            f"The last two columns, beside the test, are the onset strain (<k> first below "
            f"{fmt(100 * estimates.ONSET_FRACTION)} % of <k>(0)) and <k>/<k>(0) at gamma = "
            f"{fmt(onset.paper_onset())}, the paper's onset (mean +- SE over the runs).", "",
            table(report_headers(), report_rows(data)), "",
            f"![scene size against accuracy]({link(png, output)})", ""]
    return "\n".join(text)


if __name__ == "__main__":
    raise SystemExit(main())
