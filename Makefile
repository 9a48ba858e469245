# Crushable granular materials under shear (YADE). `make` lists the targets.
SHELL := /bin/bash
.DEFAULT_GOAL := help
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
PYTHON := /usr/bin/python3
YADE := yade
YADE_PY := /usr/lib/x86_64-linux-gnu/yade-double/py
export PYTHONPATH := $(ROOT):$(YADE_PY)
export MPLCONFIGDIR := $(ROOT)/.mplconfig
export OMP_NUM_THREADS ?= 1
DEB_PACKAGES := yade python3-numpy python3-scipy python3-matplotlib python3-pandas python3-pytest libjemalloc2
# what make test needs beyond them: a one-node SLURM cluster for the sbatch executor's test
TEST_DEB_PACKAGES := slurm-wlm munge
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
NPROC := $(shell nproc)
PRESET ?= demo
SEED ?= 0
TABLE ?= materials/sweeps/demo.table
STUDY ?= demo
# The optional compiled dashpot law (yade_scripts/plugin/, make plugin): when it is built, every YADE
# started from here boots with its prefix (the installed libs plus the plugin; stock runs are
# byte-identical with it, tests/test_plugin.py), so that variants with dashpot_engine = "compiled" run.
PLUGIN_PREFIX := $(ROOT)/build/plugin/prefix
PLUGIN_BUILT := $(wildcard $(PLUGIN_PREFIX)/lib/x86_64-linux-gnu/yade-double/libdashpotlaw.so)
ifneq ($(PLUGIN_BUILT),)
export YADE_PREFIX ?= $(PLUGIN_PREFIX)
endif
# jemalloc instead of glibc's malloc in every process started from here: YADE allocates each
# body and interaction on its own, and with jemalloc a step of the lite and paper scenes is
# 1.1-1.25x faster once a run's heap is reused (1.07x a whole lite run), with identical
# results (make bench-alloc; tests/test_allocator.py).
# make ... JEMALLOC= turns it off.
# the file is postproc/base/paths.py's JEMALLOC (tests/test_allocator.py checks they agree)
JEMALLOC ?= /usr/lib/x86_64-linux-gnu/libjemalloc.so.2
ifneq ($(wildcard $(JEMALLOC)),)
export LD_PRELOAD := $(strip $(JEMALLOC) $(filter-out $(JEMALLOC),$(LD_PRELOAD)))
endif
STUDY_OF = $(basename $(notdir $(1)))
SCENE_FILE = scenes/$(1)_seed$(shell printf %02d $(2)).npz
# shell text: resume study $(1) from its archive in results/ when it has one (make unpack)
UNPACK_IF_ARCHIVED = if [ -d $(ROOT)/results/$(1) ]; then $(MAKE) --no-print-directory unpack STUDY=$(1) || exit 1; fi

.PHONY: help deps have-yade demo test test-fast scene run tables sweep summary figures report plan slurm reference

help: ## this list
	@awk 'BEGIN {FS = ":.*## "} /^##@ / {printf "\n%s\n", substr($$0, 5)} \
	  /^[a-zA-Z_-]+:.*## / {printf "  %-18s %s\n", $$1, $$2}' $(MAKEFILE_LIST)

##@ Start here (a fresh Debian 12 machine: these two install what is missing)
demo: deps ## the default study on all cores: 6 demo runs to gamma 5 -> figures/demo/, reports/demo.md
	@echo "demo: 6 runs of the demo preset on $(NPROC) cores (about 6 min here); progress below, logs in runs/demo/logs/"
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/demo.table
	$(MAKE) --no-print-directory figures report STUDY=demo

test: deps test-deps ## the test suite: real YADE runs, ~9-11 min on 2 cores
	cd $(ROOT) && $(PYTHON) -m pytest -q -p no:cacheprovider tests

test-fast: ## the tests that need no YADE (YADE kept out of reach: a test that needs it fails), ~1 min
	cd $(ROOT) && TEST_FAST=1 $(PYTHON) -m pytest -q -p no:cacheprovider -m "not yade and not slow" tests

##@ Runs, sweeps and their outputs
# $(call APT_MISSING,target,packages): install those not installed yet
APT_MISSING = missing=$$(for p in $(2); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "$(1): installing" $$missing; \
	  $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q $$missing; \
	else echo "$(1): all present"; fi
deps: ## install the Debian packages the study needs (only what is missing)
	@$(call APT_MISSING,deps,$(DEB_PACKAGES))

test-deps: ## what make test needs beyond make deps (a one-node SLURM cluster: slurm-wlm, munge)
	@$(call APT_MISSING,test-deps,$(TEST_DEB_PACKAGES))

have-yade:
	@command -v $(YADE) >/dev/null || { echo "yade is not installed: run 'make deps' first"; exit 2; }

scene: have-yade ## build a scene: make scene PRESET=paper SEED=0 -> scenes/<preset>_seed<NN>.npz
	cd $(ROOT) && $(YADE) -n -x yade_scripts/build_scene.py $(PRESET) $(SEED)
	cd $(ROOT) && $(PYTHON) -m postproc.figures.scene $(call SCENE_FILE,$(PRESET),$(SEED))

run: have-yade ## shear one run: make run RUN=path/to/run.toml (resumes if interrupted, extends if gamma_max grew)
	@test -n "$(RUN)" || { echo "make run: give RUN=path/to/run.toml"; exit 2; }
	cd $(ROOT) && $(YADE) -n -x yade_scripts/shear.py $(abspath $(RUN))

tables: ## write the sweep tables of materials/sweeps/ from their specs (specs.toml); CHECK=1 only names those that differ
	cd $(ROOT) && $(PYTHON) -m materials.sweep_specs $(if $(CHECK),--check)

sweep: have-yade ## run every line of TABLE (make -j N sweep TABLE=...): only what is missing, failed or short
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py makefile $(TABLE) >/dev/null
	cd $(ROOT) && $(MAKE) --no-print-directory -k -f runs/$(call STUDY_OF,$(TABLE))/sweep.mk all YADE=$(YADE) PYTHON=$(PYTHON) || true
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py summary $(TABLE)

summary: ## done / short / failed / missing / differs for each line of TABLE, against its folder's record
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py summary $(TABLE)

STUDY_RUN_FILES = $(wildcard $(ROOT)/runs/$(STUDY)/*/run.json $(ROOT)/runs/$(STUDY)/*/timeseries.csv \
                             $(ROOT)/runs/$(STUDY)/*/snapshots/*.npz)
$(ROOT)/figures/$(STUDY)/.made: $(STUDY_RUN_FILES)
	cd $(ROOT) && $(PYTHON) -m postproc.study $(STUDY) --step measure --step figures
	touch $@

$(ROOT)/reports/$(STUDY).md: $(ROOT)/figures/$(STUDY)/.made
	cd $(ROOT) && $(PYTHON) -m postproc.study $(STUDY) --step report

figures: $(ROOT)/figures/$(STUDY)/.made ## Figures 2-6 of a study (redrawn when its runs changed): make figures STUDY=demo
report: $(ROOT)/reports/$(STUDY).md ## reports/<study>.md, every number computed from the runs: make report STUDY=demo

dt-verdicts: ## the time-step verdicts that plan and sweep check each line's dt against, from the committed time-step studies (results/accuracy_dt*/) -> results/dt_verdicts.json
	cd $(ROOT) && $(PYTHON) -m postproc.studies.dt_verdicts

plan: results/throughput.json ## runs, steps, core-hours and disk of TABLE, from each preset's measured run-loop throughput
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py plan $(TABLE) results/throughput.json

slurm: ## write runs/<study>/sweep.sbatch, a SLURM job array for TABLE (submit it with sbatch)
	cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py sbatch $(TABLE)

reference: have-yade ## regenerate the stored regression runs of tests/reference/, one per variant (after a deliberate physics change)
	cd $(ROOT) && $(PYTHON) -m yade_scripts.lib.checks.reference --write

##@ Archives: a study's compact, committed form, results/<study>/ (postproc/archive.py)
.PHONY: archive unpack redraw dt-verdicts
archive: ## pack the usable runs of runs/<study> into results/<study>/, no checkpoints (over 50 MB refused; MAX_MB=n); with materials/sweeps/<study>.table only its lines' runs: make archive STUDY=x
	cd $(ROOT) && names=$$(mktemp) && trap 'rm -f $$names' EXIT && if [ -f materials/sweeps/$(STUDY).table ]; then \
	  $(PYTHON) yade_scripts/sweep.py names materials/sweeps/$(STUDY).table > $$names || exit 2; \
	  only="--only $$names"; fi; \
	$(PYTHON) -m postproc.archive pack runs/$(STUDY) results/$(STUDY) $$only $(if $(MAX_MB),--max-mb $(MAX_MB))

unpack: ## copy the archived runs absent from runs/<study>/ there, stamped done so that make sweep skips them: make unpack STUDY=x (FROM=y: y's archived runs that x's table names)
	cd $(ROOT) && names=$$(mktemp) && trap 'rm -f $$names' EXIT && if [ -n "$(FROM)" ]; then \
	  $(PYTHON) yade_scripts/sweep.py names materials/sweeps/$(STUDY).table > $$names || exit 2; \
	  only="--only $$names"; fi; \
	$(PYTHON) -m postproc.archive unpack results/$(or $(FROM),$(STUDY)) runs/$(STUDY) $$only

redraw: ## figures and report of a study from its archive only, no YADE: make redraw STUDY=x -> figures/x/, reports/x.md
	cd $(ROOT) && $(PYTHON) -m postproc.study $(STUDY) --archive

# made on first use by measuring the presets of TABLE (make bench-throughput adds the others)
TABLE_PRESETS = $(shell cd $(ROOT) && PYTHONPATH=$(ROOT):$(YADE_PY) $(PYTHON) -c 'from yade_scripts.lib.sweeps import tables; \
  print(*dict.fromkeys(line.preset for line in tables.parse_table("$(TABLE)")))' 2>/dev/null)
results/throughput.json:
	@# a bad table says so in one line before anything is measured (its presets would come out empty)
	@cd $(ROOT) && $(PYTHON) yade_scripts/sweep.py names $(TABLE) > /dev/null
	$(MAKE) --no-print-directory bench-throughput PRESETS="$(TABLE_PRESETS)"

##@ Optional: the compiled dashpot law (never needed: deps, demo and test work without it)
.PHONY: plugin plugin-deps plugin-test plugin-cost plugin-clean
plugin: ## build it: make plugin YADE_SRC=/path/to/yade-2023.02a (a source tree; no registry has it) -> build/plugin/
	@$(MAKE) --no-print-directory -C $(ROOT)/yade_scripts/plugin YADE_SRC=$(if $(YADE_SRC),$(abspath $(YADE_SRC)))

plugin-deps: ## install the Debian -dev packages the plugin's compile needs (only what is missing)
	@missing=$$(for p in $$($(MAKE) -s --no-print-directory -C $(ROOT)/yade_scripts/plugin dev-packages); do \
	  dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "plugin-deps: installing" $$missing; \
	  $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q $$missing; \
	else echo "plugin-deps: all present"; fi

plugin-test: ## its tests alone (stock identity, against the Python engine); they skip, saying why, if it is not built
	cd $(ROOT) && $(PYTHON) -m pytest -q -rs -p no:cacheprovider tests/test_plugin.py

plugin-cost: have-yade ## instructions per step, stock / compiled / Python dashpots (callgrind, ~8 min) -> results/plugin_cost.json
	cd $(ROOT) && $(PYTHON) yade_scripts/plugin/count_cost.py

plugin-clean: ## remove build/plugin/
	$(MAKE) --no-print-directory -C $(ROOT)/yade_scripts/plugin clean

##@ Studies (long; resumable: run them again to continue)
.PHONY: ensemble lite paper study-slow study-pressure study-onset study-accuracy study-dt-switch study-impact redraw-impact redraw-onset-rate redraw-paper-rates study-cluster-fraction study-readings redraw-readings study-paper redraw-paper redraw-all stability verify-contact
ensemble: have-yade ## the default study with 8 seeds per rate (24 runs, ~20 min on 2 cores) -> reports/ensemble.md
	@# its committed archive (results/ensemble/) is unpacked first: only what it lacks runs
	$(call UNPACK_IF_ARCHIVED,ensemble)
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/ensemble.table
	$(MAKE) --no-print-directory figures report STUDY=ensemble

lite: have-yade ## the lite preset (9000 disks), 4 rates x 3 seeds: run overnight -> reports/lite.md
	$(MAKE) --no-print-directory plan TABLE=materials/sweeps/lite.table
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/lite.table
	$(MAKE) --no-print-directory figures report STUDY=lite

paper: ## the paper's full study (60 runs; the plan prints its core-hours): prints the plan and writes the SLURM array
	$(MAKE) --no-print-directory plan TABLE=materials/sweeps/paper.table
	$(MAKE) --no-print-directory slurm TABLE=materials/sweeps/paper.table
	@echo "paper: submit runs/paper/sweep.sbatch with sbatch on a cluster, or run 'make -j N sweep TABLE=materials/sweeps/paper.table' here"

study-onset: have-yade ## onset of fragmentation against the start of shear (88 demo runs, ~66 min) -> reports/onset_start.md
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/onset_start.table
	cd $(ROOT) && $(PYTHON) -m postproc.study onset_start

# with the plugin built, the dashpot arms run the compiled twins (readings_compiled.table)
READINGS := $(if $(PLUGIN_BUILT),readings_compiled,readings)
study-readings: have-yade ## what explains each disagreement: 6 arms (dashpots, isolated disks, affine start), demo and lite, 3 rates x 5 seeds to gamma 1 -> reports/readings.md
	$(if $(PLUGIN_BUILT),,@echo "study-readings: the dashpot arms run the Python engine (10-22x a stock step); make plugin YADE_SRC=... makes them 1.15x")
	$(call UNPACK_IF_ARCHIVED,$(READINGS))
	$(MAKE) --no-print-directory plan TABLE=materials/sweeps/$(READINGS).table
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/$(READINGS).table
	$(MAKE) --no-print-directory archive STUDY=$(READINGS)
	$(MAKE) --no-print-directory redraw-readings

redraw-readings: ## the readings studies' reports from their committed results/ only (no YADE, no run) -> reports/readings*.md
	cd $(ROOT) && for study in readings readings_compiled; do \
	  if [ -d results/$$study ]; then $(PYTHON) -m postproc.study $$study --archive || exit 1; fi; done

ACCURACY_DT_STUDIES := accuracy_dt accuracy_dt_lite accuracy_dt_slow accuracy_dt_demo_slow accuracy_dt_demo_fast accuracy_dt_onset $(if $(PLUGIN_BUILT),accuracy_dt_dashpots accuracy_dt_dashpots_lite accuracy_dt_dashpots_step)
study-impact: have-yade ## two clusters thrown at each other (both models) and the approach speeds of the sheared scenes' first contacts -> results/impact/, reports/impact.md
	cd $(ROOT) && $(YADE) -n -x yade_scripts/impact.py
	cd $(ROOT) && $(YADE) -n -x yade_scripts/approach.py
	cd $(ROOT) && $(PYTHON) -m postproc.study impact

redraw-onset-rate: ## the onset of fragmentation against the rate, every scene and model, from the committed archives only (no YADE) -> reports/onset_rate.md
	cd $(ROOT) && $(PYTHON) -m postproc.study onset_rate

redraw-paper-rates: ## Figs. 3, 4 and 6 at the paper's rates (10^-2.5, 10^-3.5, 10^-4.5), each from the largest scene that ran it, from the committed archives only (no YADE) -> reports/paper_rates.md
	cd $(ROOT) && $(PYTHON) -m postproc.study paper_rates

redraw-impact: ## the impact study's report from its committed results/impact/ only (no YADE) -> reports/impact.md
	cd $(ROOT) && $(PYTHON) -m postproc.study impact

DT_SWITCH ?= materials/dt_switch.toml
study-dt-switch: have-yade ## a run started at a small dt and switched to a larger one: bonds and <k> per record (DT_SWITCH=materials/dt_switch.toml) -> results/<its name>.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/dt_switch.py $(DT_SWITCH)

study-accuracy: have-yade ## speed against accuracy: stability scan; dt, scene-size and variant sweeps -> reports/accuracy_*.md
	$(MAKE) --no-print-directory stability
	@# the dashpot step study's 10^-2.5 lines at dt 0.025 and 0.05 are accuracy_dt_dashpots_lite's runs
	$(if $(PLUGIN_BUILT),$(MAKE) --no-print-directory unpack STUDY=accuracy_dt_dashpots_step FROM=accuracy_dt_dashpots_lite)
	@# a failed run is a result here (viscel overlaps at 10^-2.5): the charts count it, so go on
	@# a study archived in results/ (make archive) resumes from it instead of running again
	for study in $(ACCURACY_DT_STUDIES) accuracy_scene accuracy_variants; do \
	  $(call UNPACK_IF_ARCHIVED,$$study); \
	  $(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/$$study.table || true; done
	cd $(ROOT) && for study in $(ACCURACY_DT_STUDIES) accuracy_scene accuracy_variants; do \
	  $(PYTHON) -m postproc.study $$study || exit 1; done

# The paper's slow rates at scale: today's model, and the bond dashpots where the plugin is built;
# then their time steps, each slow study's dt against smaller ones on lite (the dt 0.2 and 0.08
# lines of the time-step tables are the slow studies' runs, unpacked from their archives).
SLOW_STUDIES = slow_rates $(if $(PLUGIN_BUILT),slow_rates_dashpots)
SLOW_DT_STUDIES = accuracy_dt_slowest:slow_rates accuracy_dt_slower:slow_rates accuracy_dt_paper_slow:slow_rates \
  $(if $(PLUGIN_BUILT),accuracy_dt_dashpots_slow:slow_rates_dashpots)
study-slow: have-yade ## the paper's slow rates at scale: lite and the paper scene at 10^-4 and 10^-4.5 (the dashpots with the plugin), then their time steps; plans first, resumes from results/ -> reports/slow_rates*.md, reports/onset_rate.md
	cd $(ROOT) && for study in $(SLOW_STUDIES) $(SLOW_DT_STUDIES); do \
	  source=$${study#*:}; study=$${study%%:*}; \
	  $(call UNPACK_IF_ARCHIVED,$$study); \
	  if [ $$source != $$study ] && [ -d results/$$source ]; then \
	    $(MAKE) --no-print-directory unpack STUDY=$$study FROM=$$source || exit 1; fi; \
	  $(MAKE) --no-print-directory plan TABLE=materials/sweeps/$$study.table; \
	  $(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/$$study.table || true; \
	  $(MAKE) --no-print-directory archive STUDY=$$study || exit 1; done
	$(MAKE) --no-print-directory dt-verdicts
	cd $(ROOT) && for study in $(SLOW_STUDIES); do $(PYTHON) -m postproc.study $$study --archive || exit 1; done
	$(MAKE) --no-print-directory redraw-onset-rate

# The cluster fraction as a lever on the first contacts (lite clusters at 0.80, 0.75, 0.70).
study-cluster-fraction: have-yade ## does the onset follow the first cluster touches? lite clusters at cluster fraction 0.80, 0.75, 0.70, 2 rates x 5 seeds to gamma 1; plans first, resumes from results/ -> reports/cluster_fraction.md
	$(call UNPACK_IF_ARCHIVED,cluster_fraction)
	$(MAKE) --no-print-directory plan TABLE=materials/sweeps/cluster_fraction.table
	$(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/cluster_fraction.table || true
	$(MAKE) --no-print-directory archive STUDY=cluster_fraction
	cd $(ROOT) && $(PYTHON) -m postproc.study cluster_fraction --archive

# Shear at constant pressure: the plain-disk mu(I) anchor (the crushable cases to come beside it).
PRESSURE_STUDIES = pressure_anchor pressure_anchor_arms pressure_crushable
study-pressure: have-yade ## constant pressure: plain disks' mu(I), phi(I) against da Cruz 2005 and GDR MiDi 2004, what sets mu_min, crushable clusters; plans first, resumes from results/ -> reports/pressure.md
	for study in $(PRESSURE_STUDIES); do \
	  $(call UNPACK_IF_ARCHIVED,$$study); \
	  $(MAKE) --no-print-directory plan TABLE=materials/sweeps/$$study.table; \
	  $(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/$$study.table || true; \
	  $(MAKE) --no-print-directory archive STUDY=$$study || exit 1; done
	cd $(ROOT) && $(PYTHON) -m postproc.study pressure --archive

# The paper-scene study and its scale rungs (the demo and lite scenes on the same lines): today's
# model, and the bond dashpots where the optional plugin is built.
PAPER_STUDIES = paper_study paper_rungs accuracy_dt_paper $(if $(PLUGIN_BUILT),paper_study_dashpots paper_rungs_dashpots)
study-paper: have-yade ## the paper scene (30 000 disks) and its scale rungs, 3 rates x 5 seeds, both models; resumes from results/ -> reports/paper_*.md
	@$(if $(filter paper_study_dashpots,$(PAPER_STUDIES)),,echo "study-paper: the bond-dashpot model needs the optional plugin (make plugin YADE_SRC=...): only today's model runs")
	for study in $(PAPER_STUDIES); do \
	  $(call UNPACK_IF_ARCHIVED,$$study); \
	  $(MAKE) --no-print-directory plan TABLE=materials/sweeps/$$study.table; \
	  $(MAKE) --no-print-directory -j$(NPROC) sweep TABLE=materials/sweeps/$$study.table || true; \
	  $(MAKE) --no-print-directory archive STUDY=$$study || exit 1; done
	$(MAKE) --no-print-directory redraw-paper

redraw-paper: ## the paper-scene study's figures and reports from its committed results/ only (no YADE, no run)
	for study in paper_study paper_study_dashpots; do \
	  if [ -d results/$$study ]; then $(MAKE) --no-print-directory redraw STUDY=$$study || exit 1; fi; done
	cd $(ROOT) && $(PYTHON) -m postproc.study paper_scene

# the studies of their own archive (results/<study>/) beside those the targets above redraw
REDRAWN_ARCHIVES = slow_rates slow_rates_dashpots cluster_fraction
redraw-all: ## every committed report and its figures from the committed results/ only (no YADE, no run): git status stays empty
	$(MAKE) --no-print-directory redraw-paper redraw-readings redraw-onset-rate redraw-paper-rates redraw-impact
	$(MAKE) --no-print-directory redraw STUDY=pressure
	for study in $(REDRAWN_ARCHIVES); do \
	  if [ -d results/$$study ]; then $(MAKE) --no-print-directory redraw STUDY=$$study || exit 1; fi; done

STABILITY_OUT = $(if $(VARIANT),results/stability_$(VARIANT),results)
stability: have-yade ## pair-level dt scan and critical time steps against theory -> results/stability.json (VARIANT=v: results/stability_v/)
	cd $(ROOT) && $(YADE) -n -x yade_scripts/stability_scan.py $(VARIANT)
	cd $(ROOT) && $(PYTHON) -m postproc.figures.stability --stability $(STABILITY_OUT)/stability.json \
	  --pair $(STABILITY_OUT)/pair_time_step.json $(if $(VARIANT),--figures figures/stability_$(VARIANT))

verify-contact: have-yade ## pair-level checks of the contact law against the paper -> results/contact_law.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/verify_contact.py $(VARIANTS)

##@ Benchmarks (timings: never part of make test)
.PHONY: bench-throughput bench-threads bench-run bench-sweep bench-figures bench-pack bench-fragments bench-dashpots bench-step bench-alloc bench-layout
bench-throughput: have-yade ## per preset (PRESETS=demo lite paper): bare loop, run loop, bond dashpots, LAMMPS peer -> results/throughput.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/measure_throughput.py $(PRESETS) $(THROUGHPUT_ARGS)

bench-threads: have-yade ## yade -j 1 against -j 2: wall speed-up, core efficiency, reproducibility (PRESETS=lite paper) -> results/threads.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_threads.py $(PRESETS) $(THREADS_ARGS)

bench-alloc: have-yade deps ## glibc's malloc against jemalloc, run-loop blocks in processes of each (PRESETS=demo lite paper) -> results/allocator.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_alloc.py $(PRESETS) $(ALLOC_ARGS)

bench-run: have-yade ## cost of recording/fragments/checkpoints over the bare engine loop (demo, lite) -> results/bench_run.json; RUN_ARGS="--dt 0.05 --log-rates -2.5 --no-whole-run" for one case
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_run.py $(PRESETS) $(RUN_ARGS)

bench-sweep: have-yade ## make -j2 sweep of four demo runs against the same one after another -> results/bench_sweep.json
	cd $(ROOT) && $(PYTHON) yade_scripts/bench_sweep.py

bench-figures: ## all figures and the report of a synthetic study of 30 runs of 30 000 disks
	cd $(ROOT) && $(PYTHON) -m postproc.bench.figures

bench-dashpots: have-yade ## cost per step of the Python dashpot engine against the stock loop (demo, lite) -> results/bench_dashpots.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_dashpots.py $(PRESETS)

bench-layout: have-yade ## memory layout and step cost of a built, a loaded and a compacted scene (PRESETS="demo lite"; compacted only with the plugin) -> results/layout.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_layout.py $(PRESETS) $(LAYOUT_ARGS)

bench-step: have-yade ## where a step goes per scene: engine shares, collider re-sorts (PRESETS="demo lite paper") -> results/step_profile.json; STEP_ARGS="--skins 0.05,0.1,0.2" scans the collider skin -> results/collider_skin.json; STEP_ARGS="--sort-triggers" counts the re-sorts each trigger needs (and times both with the plugin) -> results/sort_triggers.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_step.py $(PRESETS) $(STEP_ARGS)

bench-pack: have-yade ## packing a fresh 500- and 1000-disk cluster on one core -> results/bench_packing.json
	cd $(ROOT) && $(YADE) -n -x yade_scripts/bench_packing.py

bench-fragments: ## fragment labelling of a 30 000-disk snapshot
	cd $(ROOT) && $(PYTHON) -m postproc.bench.fragments
