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
