# Crushable granular materials under shear (YADE). `make help` lists the targets.
SHELL := /bin/bash
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
PYTHON := /usr/bin/python3
YADE := yade
YADE_PY := /usr/lib/x86_64-linux-gnu/yade-double/py
export PYTHONPATH := $(ROOT):$(YADE_PY)
export MPLCONFIGDIR := $(ROOT)/.mplconfig
export OMP_NUM_THREADS ?= 1
DEB_PACKAGES := yade python3-numpy python3-scipy python3-matplotlib python3-pandas python3-pytest
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: help deps test verify-contact

help: ## list the targets
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | expand -t 20

deps: ## install the Debian packages the study needs (only what is missing)
	@missing=$$(for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing" $$missing; \
	  $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q $$missing; \
	else echo "deps: all present"; fi

test: deps ## run the test suite (real YADE runs)
	cd $(ROOT) && $(PYTHON) -m pytest -q -p no:cacheprovider tests

verify-contact: deps ## pair-level checks of the contact law -> results/contact_law.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/verify_contact.py $(VARIANTS)

PRESET ?= demo
SEED ?= 0
.PHONY: scene run bench-pack bench-fragments

scene: deps ## build a scene: make scene PRESET=paper SEED=0 -> scenes/<preset>_seed<NN>.npz
	cd $(ROOT) && $(YADE) -n -x yade_scripts/build_scene.py $(PRESET) $(SEED)

run: deps ## shear one run: make run RUN=path/to/run.toml (resumes if interrupted)
	@test -n "$(RUN)" || { echo "make run: give RUN=path/to/run.toml"; exit 2; }
	cd $(ROOT) && $(YADE) -n -x yade_scripts/shear.py $(abspath $(RUN))

bench-fragments: deps ## time fragment labelling of a 30 000-disk snapshot
	cd $(ROOT) && $(PYTHON) -m postproc.bench_fragments

TABLE ?= materials/sweeps/demo.table
STUDY_OF = $(basename $(notdir $(1)))
NPROC := $(shell nproc)
.PHONY: sweep slurm plan summary figures report demo ensemble lite paper

sweep: deps ## run every line of TABLE (make -j N sweep TABLE=...): only what is missing or failed
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py makefile $(TABLE) >/dev/null
	cd $(ROOT) && $(MAKE) --no-print-directory -k -f runs/$(call STUDY_OF,$(TABLE))/sweep.mk all YADE=$(YADE) || true
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py summary $(TABLE)

summary: ## done / failed / missing for each run of TABLE
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py summary $(TABLE)

slurm: deps ## write runs/<study>/sweep.sbatch, a SLURM job array for TABLE (submit with sbatch)
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py sbatch $(TABLE)

results/throughput.json:
	cd $(ROOT) && $(YADE) -n -x yade_scripts/measure_throughput.py

plan: deps results/throughput.json ## runs, steps, core-hours and disk of TABLE, from this machine's throughput
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py plan $(TABLE) \
	  $$($(PYTHON) -c 'import json; print(json.load(open("results/throughput.json"))["disk_steps_per_s"])')

figures: deps ## all figures of a study: make figures STUDY=demo -> figures/<study>/
	cd $(ROOT) && $(PYTHON) -m postproc.figures.all runs/$(STUDY)

report: deps ## REPORT.md for a study (figures embedded, every number computed): make report STUDY=demo
	cd $(ROOT) && $(PYTHON) -m postproc.report runs/$(STUDY)

STUDY ?= demo

demo: deps ## the default study on all cores: demo scenes, 3 rates x 2 seeds to gamma 5, figures, REPORT.md
	@echo "demo: 6 runs of the demo preset on $(NPROC) cores (about 6 min here); progress below, logs in runs/demo/logs/"
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/demo.table
	$(MAKE) --no-print-directory figures report STUDY=demo

ensemble: deps ## the default study with 8 seeds per rate (24 runs, ~15 min on 2 cores): verdicts with 7 degrees of freedom
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/ensemble.table
	$(MAKE) --no-print-directory figures report STUDY=ensemble

lite: deps ## the longer study (lite preset, 4 rates x 3 seeds), resumable: run overnight
	$(MAKE) --no-print-directory plan TABLE=materials/sweeps/lite.table
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/lite.table
	$(MAKE) --no-print-directory figures report STUDY=lite

paper: deps ## the paper's full study (60 runs, ~1200 core-hours here): prints the plan and writes the SLURM array
	$(MAKE) --no-print-directory plan TABLE=materials/sweeps/paper.table
	$(MAKE) --no-print-directory slurm TABLE=materials/sweeps/paper.table
	@echo "paper: submit runs/paper/sweep.sbatch with sbatch on a cluster, or run 'make -j N sweep TABLE=materials/sweeps/paper.table' here"

.PHONY: bench-run
bench-run: deps ## cost of recording/fragments/checkpoints over the bare engine loop (demo, lite) -> results/bench_run.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_run.py $(PRESETS)

.PHONY: bench-sweep bench-figures bench-pack
bench-sweep: deps ## make -j2 sweep of four demo runs against the same one after another -> results/bench_sweep.json
	cd $(ROOT) && $(PYTHON) yade_scripts/bench_sweep.py

bench-figures: deps ## all figures and the report for a synthetic study of 30 runs of 30 000 disks
	cd $(ROOT) && $(PYTHON) -m postproc.bench_figures

bench-pack: deps ## time packing a fresh 500- and 1000-disk cluster on one core -> results/bench_packing.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_packing.py

.PHONY: stability study-accuracy study-onset
stability: deps ## pair-level dt scan and critical time steps against theory -> results/stability.json, figures/stability.png
	cd $(ROOT) && $(YADE) -n -x yade_scripts/stability_scan.py
	cd $(ROOT) && $(PYTHON) -m postproc.figures.stability

ACCURACY_STUDIES := accuracy_dt accuracy_dt_lite accuracy_scene accuracy_variants
study-onset: deps ## the onset of fragmentation against the start of shear (88 demo runs to gamma 1, ~66 min on 2 cores) -> figures/onset_start/
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/onset_start.table
	cd $(ROOT) && $(PYTHON) -m postproc.figures.onset_by_start runs/onset_start

study-accuracy: deps ## speed against accuracy: stability scan; dt, scene-size and variant sweeps (resumable); charts
	$(MAKE) --no-print-directory stability
	@# a failed run is a result here (viscel overlaps at 10^-2.5): the charts count it, so go on
	for study in $(ACCURACY_STUDIES); do \
	  $(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/$$study.table || true; done
	cd $(ROOT) && $(PYTHON) -m postproc.figures.speed_accuracy_dt runs/accuracy_dt
	cd $(ROOT) && $(PYTHON) -m postproc.figures.speed_accuracy_dt runs/accuracy_dt_lite
	cd $(ROOT) && $(PYTHON) -m postproc.figures.speed_accuracy_scene runs/accuracy_scene
	cd $(ROOT) && $(PYTHON) -m postproc.figures.speed_accuracy_variants runs/accuracy_variants
