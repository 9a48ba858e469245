"""The time-step verdicts that a sweep's plan checks its lines against: results/dt_verdicts.json.

    python3 -m postproc.studies.dt_verdicts [--check]     (make dt-verdicts)

Reads every committed time-step study (results/accuracy_dt*/, the archives of make study-accuracy),
compares its time steps as postproc.studies.accuracy_dt does, and keeps per cell (preset, rate,
variant) and dt the readings that dt gets wrong: an error above ADEQUATE_SIGMAS x the seed-to-seed
uncertainty against the cell's smallest dt; a dt with one run on either side (the reference or its
own) gets no verdict: one run has no seed-to-seed uncertainty to judge by. `make plan` and `make
sweep` name each table line whose dt such a verdict finds inadequate
(yade_scripts/lib/sweeps/dt_check.py). --check exits 1 if the committed file is not what the
archives give. YADE-free; deterministic (no date in the file).
"""
import argparse
import json
import sys

from postproc.accuracy import ADEQUATE_SIGMAS, MIN_RUNS, TEXT_LABELS, TIME_STEP_OBSERVABLES
from postproc.base import paths
from postproc.runs import open_study
from postproc.studies import accuracy_dt

TARGET = paths.RESULTS / "dt_verdicts.json"
STUDIES = "accuracy_dt*"


def verdicts_of(study_dir):
    """[verdict] of one time-step study: one per cell and dt other than the cell's reference."""
    study = open_study(study_dir, finished_only=True)
    out = []
    for comparison in accuracy_dt.measure(study).values():
        reference_runs = next(r["runs"] for r in comparison["rows"]
                              if "variant" not in r and r["dt"] == comparison["reference_dt"])
        for row in comparison["rows"]:
            if "variant" in row or row["dt"] == comparison["reference_dt"]:
                continue          # an ablation row, or the reference itself
            if min(row["runs"], reference_runs) < MIN_RUNS:
                continue          # a study still running its seeds
            out.append({"study": study_dir.name, "preset": comparison["preset"], "log_rate": comparison["log_rate"],
                        "variant": variant_of(study, comparison), "dt": row["dt"],
                        "reference_dt": comparison["reference_dt"], "to_gamma": round(row["horizon"], 6),
                        "runs": row["runs"],
                        "inadequate": [k for k in TIME_STEP_OBSERVABLES
                                       if not row[k]["error"] <= ADEQUATE_SIGMAS * row[k]["uncertainty"]]})
    return out


def variant_of(study, comparison):
    """The cell's main variant (the one of its reference runs)."""
    return next(r.config["variant"] for r in study.used if r.preset == comparison["preset"]
                and r.log_rate == comparison["log_rate"] and r.config["dt"] == comparison["reference_dt"])


def build():
    studies = sorted(p for p in paths.RESULTS.glob(STUDIES) if p.is_dir())
    verdicts = [v for s in studies for v in verdicts_of(s)]
    return {"rule": f"a reading is inadequate where its error against the cell's smallest dt exceeds "
                    f"{ADEQUATE_SIGMAS:g} x the combined seed-to-seed standard error",
            "readings": {k: TEXT_LABELS[k] for k in TIME_STEP_OBSERVABLES},
            "studies": [s.name for s in studies], "verdicts": verdicts}


def text(data):
    return json.dumps(data, indent=1) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="exit 1 if the committed file differs from the archives'")
    args = p.parse_args(argv)
    fresh = text(build())
    if args.check:
        same = TARGET.exists() and TARGET.read_text() == fresh
        print(f"{paths.display(TARGET)}: {'as the archives give' if same else 'differs from the archives (make dt-verdicts)'}")
        return 0 if same else 1
    TARGET.write_text(fresh)
    print(f"wrote {paths.display(TARGET)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
