# Optional: the compiled dashpot laws (libdashpotlaw.so), built out of tree against the installed
# Debian YADE 2023.02a (yade-double). Called by the top-level `make plugin YADE_SRC=...`; by hand:
#
#   make -C yade_scripts/plugin YADE_SRC=/path/to/yade-2023.02a    # -> build/plugin/ at the repo root
#   YADE_PREFIX=build/plugin/prefix yade -n -x script.py           # runs with the two laws registered
#
# YADE_SRC: a source tree of the 2023.02a tag (only its headers are used). No package registry has
# it; e.g. `git archive 2023.02a` of a clone of gitlab.com/yade-dev/trunk. Never commit it.
# The defines reproduce the Debian build (yade.config.features); dropping one shifts class layouts
# (Scene, State, Sphere) and gives crashes or silently wrong physics. ~1-3 min niced, ~3.2 GB of memory.

HERE        := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
ROOT        := $(abspath $(HERE)/../..)
SYS_LIBDIR  ?= /usr/lib/x86_64-linux-gnu/yade-double
BUILD       ?= $(ROOT)/build/plugin
PREFIX      ?= $(BUILD)/prefix
SHADOW       = $(PREFIX)/lib/x86_64-linux-gnu/yade-double
PYTHON      ?= /usr/bin/python3
PYINC       ?= $(shell $(PYTHON) -c 'import sysconfig; print(sysconfig.get_paths()["include"])')
PYVER       ?= $(shell $(PYTHON) -c 'import sys; print("%d%d" % sys.version_info[:2])')
NICE        ?= nice -n 19
CXX         ?= g++
YADE_VERSION := 2023.02a
# The Debian packages the compile needs (the top-level `make plugin-deps` installs the missing ones)
DEV_PACKAGES := g++ libeigen3-dev libboost-python1.74-dev libboost-serialization1.74-dev \
  libboost-iostreams1.74-dev libboost-system1.74-dev libboost-filesystem1.74-dev libboost-date-time1.74-dev \
  libboost-regex1.74-dev libboost-log1.74-dev libboost-program-options1.74-dev libboost-thread1.74-dev \
  libcgal-dev libgmp-dev libmpfr-dev libopenmpi-dev python3-dev

DEFS = -DYADE_BOOST_LOG -DBOOST_LOG_DYN_LINK -DMAX_LOG_LEVEL=5 -DYADE_REAL_BIT=64 -DYADE_REAL_DEC=15 \
       -DYADE_COMPLEX_MP -DEIGEN_DONT_VECTORIZE -DEIGEN_DONT_ALIGN -DEIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT \
       -DYADE_ODEINT -DYADE_VTK -DYADE_OPENMP -DYADE_GTS -DYADE_OPENGL -DYADE_QT5 -DQT_NO_KEYWORDS \
       -DYADE_CGAL -DCGAL_DISABLE_ROUNDING_MATH_CHECK -DFLOW_ENGINE -DLINSOLV -DTWOPHASEFLOW -DYADE_MPI \
       -DYADE_LS_DEM -DYADE_FEM -DYADE_GL2PS -DLBM_ENGINE -DTHERMAL -DPARTIALSAT -DYADE_POTENTIAL_PARTICLES
# The stock libs inline like -O3 (CMake Release); -O2 gives the same results with ~5 % more instructions
# per step. No -march=native (FMA contraction changes results); -ffp-contract=off keeps it so anywhere.
OPT      ?= -O3 -DNDEBUG
CXXFLAGS  = -std=c++17 $(OPT) -fPIC -fopenmp -frounding-math -ffp-contract=off
INCS      = -I$(YADE_SRC) -I/usr/include/eigen3 -I$(PYINC) $(shell mpicxx --showme:compile 2>/dev/null)
LIBS      = -L$(SYS_LIBDIR) -Wl,-rpath,$(SYS_LIBDIR) -lyade -lpkg_dem -lpkg_common \
            -lboost_python$(PYVER) -lboost_serialization -lboost_iostreams -lboost_system -lboost_filesystem \
            -lboost_date_time -lboost_regex -lboost_log -lboost_program_options -lboost_thread -lgmp -lmpfr

# One object per source: a change to one recompiles only it (each takes minutes).
UNITS = DashpotLaws SceneCompactor ShearFrameSortTrigger
OBJS  = $(UNITS:%=$(BUILD)/obj/%.o)
SO    = $(BUILD)/lib/libdashpotlaw.so

.PHONY: all check missing-dev-packages dev-packages prefix clean
all: check $(SO) prefix

# Everything that is missing, one clear line each, before the compiler runs.
check:
	@if [ -z "$(YADE_SRC)" ]; then \
	  echo "plugin: YADE_SRC is not set: give a YADE $(YADE_VERSION) source tree, make plugin YADE_SRC=/path/to/yade-$(YADE_VERSION)" \
	       "(no package registry has it: git archive $(YADE_VERSION) of a clone of gitlab.com/yade-dev/trunk)"; exit 2; fi
	@if [ ! -f "$(YADE_SRC)/pkg/dem/CohesiveFrictionalContactLaw.hpp" ] || [ ! -f "$(YADE_SRC)/lib/base/openmp-accu.hpp" ]; then \
	  echo "plugin: YADE_SRC=$(YADE_SRC) is not a YADE source tree (no pkg/dem/CohesiveFrictionalContactLaw.hpp)"; exit 2; fi
	@release=$$(cat "$(YADE_SRC)/RELEASE" 2>/dev/null); if [ "$$release" != "$(YADE_VERSION)" ]; then \
	  echo "plugin: YADE_SRC=$(YADE_SRC) is release '$${release:-unknown}' (its RELEASE file), not $(YADE_VERSION), the installed YADE's"; exit 2; fi
	@installed=$$(dpkg-query -W -f='$${Version}' yade 2>/dev/null); case "$$installed" in $(YADE_VERSION)*) ;; \
	  *) echo "plugin: the installed Debian yade is '$${installed:-not installed}', not $(YADE_VERSION) (make deps installs it)"; exit 2;; esac
	@test -f $(SYS_LIBDIR)/libpkg_dem.so || { echo "plugin: $(SYS_LIBDIR)/libpkg_dem.so not found (Debian yade-double)"; exit 2; }
	@$(MAKE) --no-print-directory -f $(HERE)/Makefile missing-dev-packages

missing-dev-packages:
	@missing=$$(for p in $(DEV_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then echo "plugin: missing Debian packages:" $$missing "(make plugin-deps installs them)"; exit 2; fi

dev-packages:
	@echo $(DEV_PACKAGES)

$(BUILD)/obj/%.o: $(HERE)/src/%.cpp $(HERE)/src/%.hpp
	mkdir -p $(dir $@)
	$(NICE) $(CXX) $(CXXFLAGS) $(DEFS) $(INCS) -c -o $@.tmp $<
	mv $@.tmp $@

$(SO): $(OBJS)
	mkdir -p $(dir $@)
	$(NICE) $(CXX) $(CXXFLAGS) -shared -o $@.tmp $(OBJS) $(LIBS)
	mv $@.tmp $@

# Shadow prefix: symlinks (not copies: a copied libpkg_dem.so double-frees at exit) to every installed
# lib*.so and to py/, plus the plugin. YADE loads every lib*.so under yade.config.libDir = $YADE_PREFIX/...
# bin/ and share/doc/: yade-batch starts $YADE_PREFIX/bin/yade-double and reads $YADE_PREFIX/share/doc.
prefix: $(SO)
	mkdir -p $(SHADOW) $(PREFIX)/bin $(PREFIX)/share/doc
	for f in $(SYS_LIBDIR)/lib*.so; do ln -sfn $$f $(SHADOW)/$$(basename $$f); done
	ln -sfn $(SYS_LIBDIR)/py $(SHADOW)/py
	for f in /usr/bin/yade-double /usr/bin/yade-double-batch; do ln -sfn $$f $(PREFIX)/bin/$$(basename $$f); done
	if [ -d /usr/share/doc/yade-double ]; then ln -sfn /usr/share/doc/yade-double $(PREFIX)/share/doc/yade-double; fi
	ln -sfn $(SO) $(SHADOW)/libdashpotlaw.so
	@echo "plugin: built; run with YADE_PREFIX=$(PREFIX) (the top-level Makefile sets it when this folder exists)"

clean:
	rm -rf $(BUILD)
