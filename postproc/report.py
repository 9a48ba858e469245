"""The report of a study: python3 -m postproc.report runs/<study> -> reports/<study>.md

Run: python3 -m postproc.report runs/<study> [--kind KIND] [--output FILE] [--figures DIR] [--finished-only]

One report per study, beside its figures (figures/<study>/, embedded by
relative path). A study of shear rates (demo, ensemble, lite, paper) gets
its scenes, runs, the paper's claims against ours (postproc/studies/
claims.py) with the verdict rule of postproc/paper.py, the like-for-like
readings behind the like-for-like claims (claims.readings_section), a consistency check of
snapshots against the time series and the figures. A research study gets the
section of its own study module from that study's json (written first by
python3 -m postproc.studies.<module> runs/<study>): onset (onset_start),
accuracy_dt (accuracy_dt, accuracy_dt_lite), accuracy_scene,
accuracy_variants. --kind names the kind; by default it is the kind of the
study's name (postproc/studies/registry.py), else a study of rates. Another
study's results appear only as a reference to its own report. Every number
is computed from the run folders through postproc.estimates, with the
figures' default parameters; the only typed-in numbers are the paper's
(postproc/paper.py).
"""
import argparse
from pathlib import Path

import numpy as np

from postproc import cli, estimates
from postproc.base import paths
from postproc.base.fragments import fragment_stats
from postproc.paper import PAPER, TOLERANCES, VERDICT_RULE
from postproc.runs import newest_finish, one_scene, open_study, study_name
from postproc.studies import (accuracy_dt, accuracy_scene, accuracy_variants, claims, onset, onset_rate, paper_scene,
                              readings, registry)
from postproc.text import fmt, link, rate_text, seeds_text, table

# The research studies: kind -> (its module, the title of its report). A module has
# result_file(figures_dir) and report_section(output, source).
RESEARCH = {
    "onset": (onset, "the onset of fragmentation against the start of shear"),
    "accuracy_dt": (accuracy_dt, "time step against accuracy"),
    "accuracy_scene": (accuracy_scene, "scene size against accuracy"),
    "accuracy_variants": (accuracy_variants, "model variants against cost"),
    "readings": (readings, "what explains each disagreement with the paper"),
}
RATES = registry.RATES
KINDS = (RATES, *RESEARCH)
# Studies a report of rates refers to (by a link to their report, when it exists).
RELATED = (("onset_start", "onset"), ("accuracy_dt", "accuracy_dt"), ("accuracy_dt_lite", "accuracy_dt"),
           ("accuracy_scene", "accuracy_scene"), ("accuracy_variants", "accuracy_variants"), ("readings", "readings"))


def scene_rows(study):
    rows = []
    for preset in sorted({r.preset for r in study.runs}):
        runs = [r for r in study.runs if r.preset == preset]
        lengths = set()
        for r in runs[:1]:
            strains = r.snapshot_strains()
            if strains:
                lengths.add(fmt(r.snapshot(strains[0], keys=("L",))["L"], 4))
        rows.append([preset, ", ".join(sorted({r.scene for r in runs})),
                     ", ".join(sorted({str(r.n_disks) for r in runs})),
                     ", ".join(sorted({str(r.n_clusters) for r in runs})), ", ".join(sorted(lengths)) or "n/a"])
    return rows


def rate_rows(study):
    rows = []
    for log_rate, runs in study.by_rate.items():
        reached = [r.gamma_end for r in runs]
        wall = [r.wall_time_s for r in runs if np.isfinite(r.wall_time_s)]
        rows.append([rate_text(log_rate), len(runs), sum(r.partial for r in runs),
                     seeds_text(r.seed for r in runs), f"{fmt(min(reached))}..{fmt(max(reached))}",
                     fmt(sum(wall) / 3600.0), fmt(np.mean(wall) / 60.0) if wall else "n/a"])
    return rows


def run_rows(study):
    used = {id(r) for r in study.used}
    rows = []
    for r in study.runs:
        use = ("partial" if r.partial else "yes") if id(r) in used else "no"
        rows.append([r.name, rate_text(r.log_rate), r.seed, r.scene, r.status, len(r.timeseries),
                     fmt(r.gamma_end, 4), fmt(r.gamma_max), fmt(r.wall_time_s / 60.0), use,
                     "; ".join(r.timeseries_notes)])
    for s in study.skipped:
        rows.append([s.path.name, "", "", "", "not a run", "", "", "", "", "no", s.reason])
    return rows


def consistency_rows(study):
    """Snapshots against the time-series row of the same strain, over all used runs.

    For xx, yy, xy of sum(disk_stress)/L^2 against Pxx, Pyy, Pxy, and for
    <k> from the snapshot's bonds against mean_fragment_size: the largest
    relative difference and where it occurs. They should agree to rounding.
    Returns (rows, skipped): the stress rows skip the snapshots without
    disk_stress (an archived study keeps it only in some runs), counted in
    skipped; <k> is compared in every snapshot.
    """
    worst, skipped = {}, 0
    for run in study.used:
        gamma = run.column("gamma")
        for target in run.snapshot_strains():
            with_stress = run.has_fields(target, ("disk_stress",))
            skipped += not with_stress
            keys = ("L", "gamma", "radii", "bonds") + (("disk_stress",) if with_stress else ())
            snap = run.snapshot(target, keys=keys)
            row = int(np.argmin(np.abs(gamma - snap["gamma"])))
            if abs(gamma[row] - snap["gamma"]) > 1e-9 * max(1.0, gamma[row]):
                continue  # no row at the snapshot's strain
            sizes = fragment_stats(len(snap["radii"]), snap["bonds"])
            pairs = {("mean_fragment_size", False): sizes.mean_size}
            if with_stress:
                tensor = snap["disk_stress"].sum(axis=0) / snap["L"] ** 2
                # a run whose per-disk shares lack the dashpots' (compiled laws) is compared apart
                apart = run.disk_stress_without_dashpots
                pairs.update({("Pxx", apart): tensor[0], ("Pyy", apart): tensor[1], ("Pxy", apart): tensor[2]})
            for (column, apart), value in pairs.items():
                reference = float(run.column(column)[row])
                diff = abs(value - reference) / max(abs(reference), 1e-300)
                if (column, apart) not in worst or diff > worst[column, apart][0]:
                    worst[column, apart] = (diff, f"{run.name}, gamma {fmt(target)}: {fmt(value, 6)} vs "
                                                  f"{fmt(reference, 6)}")
    labels = {"Pxx": "sum(disk_stress[:, xx]) / L^2 vs Pxx", "Pyy": "sum(disk_stress[:, yy]) / L^2 vs Pyy",
              "Pxy": "sum(disk_stress[:, xy]) / L^2 vs Pxy", "mean_fragment_size": "<k> from snapshot bonds vs mean_fragment_size"}
    order = [(c, apart) for apart in (False, True) for c in labels if (c, apart) in worst]   # <k> last
    order.sort(key=lambda key: key[0] == "mean_fragment_size")
    return [[labels[c] + (WITHOUT_DASHPOTS if apart else ""), fmt(worst[c, apart][0], 2), worst[c, apart][1]]
            for c, apart in order], skipped


WITHOUT_DASHPOTS = ", compiled dashpots (disk_stress without their share)"
WITHOUT_DASHPOTS_NOTE = (
    "The rows marked compiled dashpots compare per-disk shares without the dashpots' forces (the compiled "
    "laws of `make plugin` keep no per-pair forces, so a snapshot's disk_stress has the contacts, bonds and "
    "kinetic parts only) with time-series rows that have them (the laws' own virial): their difference is "
    "the dashpots' share of the stress, not a rounding error, and Fig. 5 of such a run draws the field "
    "without it.")


FIGURE_STEMS = (
    ("fig2_snapshots", "Fig. 2: snapshots coloured by initial cluster"),
    ("fig3_mean_fragment_size", "Fig. 3: mean fragment size against strain"),
    ("fig4_fragment_distribution", "Fig. 4: fragment size distribution"),
    ("fig5_stress_field", "Fig. 5: local shear stress field"),
    ("fig6_shear_stress", "Fig. 6: shear stress against strain and rate"),
)


def figure_section(study, figures, output):
    lines = []
    for stem, title in FIGURE_STEMS:
        png = figures / f"{stem}.png"
        if png.exists():
            lines.append(f"### {title}\n\n![{title}]({link(png, output)})\n")
        else:
            lines.append(f"### {title}\n\nnot made yet: `python3 -m postproc.figures.all {study.path}`\n")
    return "\n".join(lines)


def related_section(study, output):
    """Links to the reports of the research studies beside output (only those that exist). An
    archived study (results/<study>) links none: its report must be the same on every machine."""
    lines = ["## Other studies", ""]
    archived = Path(study.path).resolve().is_relative_to(paths.RESULTS)
    found = [] if archived else [(name, kind) for name, kind in RELATED
                                 if name != study.name and (Path(output).parent / f"{name}.md").exists()]
    for name, kind in found:
        lines.append(f"- {RESEARCH[kind][1].capitalize()} (`runs/{name}`): see "
                     f"[reports/{name}.md]({name}.md)")
    if archived:
        lines.append("Not linked from an archived study, whose report reads its archive only (`reports/` has the others).")
    elif not found:
        lines.append("None reported yet (`make study-onset`, `make study-accuracy`).")
    return "\n".join(lines + [""])


def scene_note(whole, study, others):
    """What the report of one scene of a study of several (whole) says of the others, and where they are read."""
    if not others:
        return []
    preset = study.runs[0].preset
    left = sum(r.preset in others for r in whole.used)
    readers = [f"reports/{name}.md" for name, studies in (("paper_scene", paper_scene.STUDIES),
                                                           ("onset_rate", onset_rate.ARCHIVES)) if study.name in studies]
    return [f"This study holds runs of several scenes; this report reads the scene `{preset}` alone "
            f"(`--preset` reads another), and leaves out {left} usable runs of {', '.join(f'`{o}`' for o in others)}"
            + (f", which {' and '.join(readers)} read beside the other studies' runs." if readers else "."), ""]


def header(study, title, scene=()):
    partial = sum(r.partial for r in study.used)
    return [
        f"# Study `{study.name}`: {title}",
        "",
        f"Made by `python3 -m postproc.report {study.path}` from the run folders in `{study.path}` "
        f"(the newest finished {newest_finish(study)}); every number below is computed from them.",
        "",
        f"{len(study.runs)} runs read, {len(study.used)} used ({partial} partial: still running), "
        f"{len(study.runs) - len(study.used)} not used, {len(study.skipped)} folders skipped as not runs.",
        "",
        *scene,
    ]


def every_run_section(study):
    return "\n".join(["## Every run", "",
                      table(["run", "gamma_dot*", "seed", "scene", "status", "rows", "gamma reached", "gamma_max",
                             "wall time, min", "used", "notes"], run_rows(study)), ""])


def build(study, figures, output, n_boot=estimates.N_BOOTSTRAP, preset=None):
    """The report of a study of rates, one scene at a time (runs.one_scene): its text and its claims."""
    whole = study
    study, others = one_scene(whole, preset)
    readings = claims.compute_readings(study, n_boot)
    found, notes = claims.compute_claims(study, n_boot, readings)
    consistency, skipped = consistency_rows(study)
    lines = header(study, "crushable clusters under constant-volume shear",
                   scene_note(whole, study, others)) + [
        "## Scenes",
        "",
        table(["preset", "scene files", "disks", "clusters", "L / d"], scene_rows(study)),
        "",
        "## Runs per rate (used runs)",
        "",
        table(["gamma_dot*", "runs", "partial", "seeds", "gamma reached", "wall time, total h",
               "wall time per run, min"], rate_rows(study)),
        "",
        "## Claims of the paper against this study",
        "",
        table(["claim", "paper (allowed range)", "ours", "runs", "verdict"],
              [[c.claim, c.paper, c.ours, c.runs, c.verdict] for c in found]),
        "",
    ]
    lines += [f"Note: {n}." for n in notes] + ([""] if notes else [])
    lines += [
        "### Verdict rule",
        "",
        VERDICT_RULE,
        "",
        "Tolerances: " + "; ".join(f"{k} = {fmt(v)}" for k, v in TOLERANCES.items()) + ". "
        f"Fit windows and averages use the figures' defaults: beta from gamma = {fmt(estimates.BETA_FIT_START)} "
        f"to the plateau (tolerance {fmt(estimates.PLATEAU_TOLERANCE)}), stress windows of "
        f"{fmt(estimates.STRESS_WINDOW)} in gamma, {n_boot} bootstrap resamples.",
        "",
        "Paper quotes: " + " ".join(f"({i + 1}) \"{p['quote']}\"" for i, p in enumerate(PAPER.values())),
        "",
        claims.readings_section(readings),
        "## Consistency of the run outputs",
        "",
        "Snapshots and time-series rows at the same strain should give the same numbers (to rounding, ~1e-12).",
        "",
        table(["quantity", "largest relative difference", "where"], consistency),
        "",
    ] + ([f"The stress rows skip {skipped} snapshot(s) without disk_stress: an archived study "
          f"(postproc/archive.py) keeps it only where Fig. 5 draws it (gamma = {fmt(estimates.FIELD_STRAIN)}, "
          "the lowest seed of each rate and variant), as float32, so the stress rows agree there to float32 "
          "rounding of the per-disk shares instead.", ""]
         if skipped else []) + ([WITHOUT_DASHPOTS_NOTE, ""] if any(r.disk_stress_without_dashpots for r in study.used)
                                else []) + [
        "## Figures",
        "",
        figure_section(study, figures, output),
        related_section(study, output),
        every_run_section(study),
    ]
    return "\n".join(lines), found


def build_research(study, kind, figures, output):
    """The report of a research study: its header, its study's section, every run."""
    module, title = RESEARCH[kind]
    section = module.report_section(output, module.result_file(figures))
    return "\n".join(header(study, title) + [section, every_run_section(study)])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", nargs="?", default=str(cli.DEFAULT_STUDY))
    p.add_argument("--kind", choices=KINDS, default=None,
                   help="what the study is (default: its name's kind, postproc/studies/registry.py)")
    p.add_argument("--output", default=None, help="the report file (default reports/<study>.md)")
    p.add_argument("--figures", default=None, help="where the figures are (default figures/<study>)")
    p.add_argument("--finished-only", action="store_true")
    p.add_argument("--n-boot", type=int, default=estimates.N_BOOTSTRAP)
    p.add_argument("--preset", default=None,
                   help="a study of rates: the scene preset to read (default: the one with the most runs)")
    args = p.parse_args(argv)
    study = open_study(args.study, args.finished_only)
    if not study.used:
        raise SystemExit(f"{args.study}: no usable run (of {len(study.runs)} read)")
    output = Path(args.output or paths.report_file(study_name(args.study))).resolve()
    output.parent.mkdir(parents=True, exist_ok=True)
    figures = cli.figures_dir(args.study, args.figures).resolve()
    kind = args.kind or registry.kind_of(args.study)
    if kind == RATES:
        text, found = build(study, figures, output, args.n_boot, args.preset)
    else:
        text, found = build_research(study, kind, figures, output), []
    output.write_text(text)
    for c in found:
        print(f"{c.claim}: {c.verdict}")
    print(f"wrote {output} ({kind})")
    return output, found


if __name__ == "__main__":
    main()
