"""Every study's pipeline: what measures it, what draws it, what writes its report.

A study is named by its folder (runs/<study>/, its archive results/<study>/, its table
materials/sweeps/<study>.table); its kind follows from that name alone (STUDIES, first match;
a study of shear rates otherwise). `python3 -m postproc.study STUDY` runs the kind's steps in
order: measure (the study's json in figures/<study>/), figures, report.
"""
import fnmatch
from dataclasses import dataclass

RATES = "rates"


@dataclass(frozen=True)
class Kind:
    measure: str | None   # module whose main writes the json (or, without a report step, the report)
    figures: tuple        # modules that draw from the study folder and the json
    report: bool = True   # postproc.report writes reports/<study>.md (else the measure step does)
    runs: bool = True     # reads a study folder (runs/<study> or results/<study>); else its own archive
    reads: tuple = ()     # the study folders it reads where they are not its own name's (runs/ or results/)
    optional: tuple = ()  # more folders it reads where they exist


KINDS = {
    RATES: Kind(None, ("postproc.figures.all",)),
    "onset": Kind("postproc.studies.onset", ("postproc.figures.onset_by_start",)),
    "accuracy_dt": Kind("postproc.studies.accuracy_dt", ("postproc.figures.speed_accuracy_dt",)),
    "accuracy_scene": Kind("postproc.studies.accuracy_scene", ("postproc.figures.speed_accuracy_scene",)),
    "accuracy_variants": Kind("postproc.studies.accuracy_variants", ("postproc.figures.speed_accuracy_variants",)),
    "readings": Kind("postproc.studies.readings", ()),
    "impact": Kind("postproc.studies.impact", (), report=False, runs=False),
    # across the paper-scene studies' archives (paper_study*, paper_rungs*), not one folder
    "onset_rate": Kind("postproc.studies.onset_rate", ("postproc.figures.onset_rate",), report=False, runs=False),
    "paper_scene": Kind("postproc.studies.paper_scene", ("postproc.figures.paper_scene",), report=False, runs=False),
    # the lite clusters at three cluster fractions: does the onset follow the first cluster touches?
    "cluster_fraction": Kind("postproc.studies.cluster_fraction", ("postproc.figures.cluster_fraction",), report=False,
                             reads=("cluster_fraction",)),
    # Figs. 3, 4 and 6 at the paper's rates, each from the largest scene that ran it (the onset table's archives)
    "paper_rates": Kind("postproc.studies.paper_rates", ("postproc.figures.paper_rates",), report=False, runs=False),
    # constant pressure: the plain-disk anchor, its arms, the clusters' cells and the constant-volume runs
    # their <k> is set beside
    "pressure": Kind("postproc.studies.pressure", ("postproc.figures.pressure",), report=False,
                     reads=("pressure_anchor",), optional=("pressure_anchor_arms", "pressure_crushable", "ensemble")),
}

# (study name pattern, kind), first match wins
STUDIES = (
    ("onset_start", "onset"),
    ("onset_rate", "onset_rate"),
    ("accuracy_dt*", "accuracy_dt"),
    ("accuracy_scene", "accuracy_scene"),
    ("accuracy_variants", "accuracy_variants"),
    ("readings*", "readings"),
    ("impact", "impact"),
    ("paper_scene", "paper_scene"),
    ("paper_rates", "paper_rates"),
    ("cluster_fraction", "cluster_fraction"),
    ("pressure*", "pressure"),
)


def kind_of(study):
    """The kind of a study, from its name (a folder path's last part)."""
    name = str(study).rstrip("/").rpartition("/")[2]
    return next((kind for pattern, kind in STUDIES if fnmatch.fnmatchcase(name, pattern)), RATES)
