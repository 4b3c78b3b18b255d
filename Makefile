# musa: `make render` renders the showcase, `make test` runs every test.
# Both install missing Debian packages first (scripts/install-deps).
# `make render QUALITY=final` renders the kitchen at 1920x1080 and high spp.
QUALITY  ?= preview
ifeq ($(QUALITY),final)
SCENE    ?= scenes/kitchen/kitchen_final.json
RENDER_FLAGS ?= --checkpoint 300
else
SCENE    ?= scenes/kitchen/kitchen.json
endif
EXPOSURE ?= 1
DENOISE  ?= 1
JOBS     ?= $(shell nproc)

SECONDS  ?= 60
TSAN_TESTS := test_render test_film test_denoise test_media test_directional
# Not under TSan: the OpenVDB file test runs only OpenVDB's own (uninstrumented) code and
# TBB tasks, whose locks and joins TSan cannot see (it reports them as races and as
# unlocks of unlocked mutexes).
TSAN_SKIP := HeterogeneousMedium.ReadsOpenVdbGrids
# Nor the two slowest estimator comparisons (a third of test_render's time under TSan): the
# paths they render (media with forced in-scattering, equiangular sampling and "all" lights)
# are rendered on every thread by the other media tests too; the test tree runs them.
TSAN_SKIP := $(TSAN_SKIP):Integrators.EquiangularAndAllLightsAgreeInHaze:Integrators.ForcedInScatteringSeesTheEmittingSideOfATriangleLight

# The Python package goes into a virtual environment under build/ with pinned versions
# (pyproject.toml's test extra): `make python` builds and installs it there.
VENV     := build/venv
PY_PINS  := scikit-build-core==1.2.1 nanobind==3.1.0 numpy==2.4.6 pyoidn==2.5.1.0
# What the tests add: pytest, matplotlib (the examples), Mitsuba 3 (the comparisons),
# Playwright (drives Debian's chromium in the preview's browser test; it downloads no browser), pygltflib
# (builds the glTF files of the importer's tests), Ray
# (the distributed driver, python/musa/ray.py).
PY_TEST_PINS := pytest==9.2.0 matplotlib==3.11.2 mitsuba==3.9.1 drjit==1.5.0 playwright==1.58.0 pygltflib==1.16.5
# Ray alone may fail to install (no wheel for a platform): its tests then skip, saying so.
PY_RAY_PIN   := ray==2.61.0

.PHONY: render test test-sanitize fuzz deps build-release build-test python python-test bench clean

deps:
	@scripts/install-deps

build-release: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

# One tree (build/test) holds the tests, the command line and the Python extension, so
# `make test` compiles musa once: its Python package is installed from that tree.
build-test: deps $(VENV)/pins
	@cmake --preset test -DPython_EXECUTABLE=$(CURDIR)/$(VENV)/bin/python >/dev/null
	@cmake --build --preset test -j $(JOBS)

# RESUME=1 continues an interrupted (or checkpointed) render of the same scene.
# DENOISE=0 skips the denoised copies (out/showcase_denoised.exr and .png); they are
# Open Image Denoise's (pyoidn, installed into build/venv) when it loads, else musa's filter.
render: build-release $(VENV)/pins
	@build/release/musa render $(SCENE) -o out/showcase.exr -o out/showcase.png --exposure $(EXPOSURE) \
	  $(RENDER_FLAGS) $(if $(RESUME),--resume out/showcase.exr) $(if $(filter 1,$(DENOISE)),--denoise auto)
	@echo "showcase written to $(CURDIR)/out/showcase.exr and $(CURDIR)/out/showcase.png"
	@if [ "$(DENOISE)" = 1 ] && [ -f out/showcase_denoised.png ]; then \
	  echo "denoised: $(CURDIR)/out/showcase_denoised.exr and $(CURDIR)/out/showcase_denoised.png"; fi

$(VENV)/pins: Makefile
	@[ -x $(VENV)/bin/python ] || python3 -m venv $(VENV)
	@$(VENV)/bin/pip install -q --disable-pip-version-check $(PY_PINS)
	@echo "$(PY_PINS)" > $@

$(VENV)/test-pins: Makefile $(VENV)/pins
	@$(VENV)/bin/pip install -q --disable-pip-version-check $(PY_TEST_PINS)
	@$(VENV)/bin/pip install -q --disable-pip-version-check $(PY_RAY_PIN) || \
	  echo "warning: $(PY_RAY_PIN) could not be installed: the distributed tests will skip"
	@echo "$(PY_TEST_PINS) $(PY_RAY_PIN)" > $@

python: deps $(VENV)/pins
	@$(VENV)/bin/pip install -q --disable-pip-version-check --no-build-isolation .

# The package as `make test` tests it: built in build/test with that tree's settings (so
# nothing is compiled again), installed into the same virtual environment.
python-test: build-test
	@$(VENV)/bin/pip install -q --disable-pip-version-check --no-build-isolation \
	  -Cbuild-dir=build/test -Ccmake.build-type=RelWithDebInfo -Ccmake.define.MUSA_BUILD_TESTS=ON \
	  -Ccmake.define.MUSA_ASSERTIONS=ON -Ccmake.define.MUSA_PYTHON=ON .

test: build-test python-test $(VENV)/test-pins
	@cd build/test && ctest --output-on-failure -j $(JOBS)
	@MUSA_BINARY=$(CURDIR)/build/test/musa $(VENV)/bin/python -m pytest -q python/tests

# Not under ASan: four of the environment map's chi-square tests, 880 of the ASan suite's
# 2277 CPU seconds, almost all of it integrating the pdf over their cells (test code). The
# test tree runs them; under ASan the same sampling code runs in the map's other tests
# (RealHdriSamplesFollowThePdf, CompensationLowersMisVariance) and in the integrators'.
# Nor the two slowest estimator comparisons (183 CPU seconds under ASan), for the reason
# given at TSAN_SKIP.
ASAN_SKIP := EnvironmentMap\.(PortalSamplingFollowsThePdf.*|CompensatedSamplingFollowsItsPdf)|Integrators\.(EquiangularAndAllLightsAgreeInHaze|ForcedInScatteringSeesTheEmittingSideOfATriangleLight)
# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer, then the
# threaded renderer tests under ThreadSanitizer.
# The ASan tree is built by clang with libFuzzer's coverage, so `make fuzz` reuses it.
test-sanitize: deps
	@scripts/install-deps --clang
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS) \
	  -E '$(ASAN_SKIP)'
	@cmake --preset tsan >/dev/null
	@cmake --build --preset tsan -j $(JOBS) --target $(TSAN_TESTS)
	@cd build/tsan && for t in $(TSAN_TESTS); do \
	  TSAN_OPTIONS="suppressions=$(CURDIR)/tests/tsan.supp halt_on_error=1" tests/$$t --gtest_brief=1 \
	    --gtest_filter=-$(TSAN_SKIP) || exit 1; done
	@echo "ThreadSanitizer: $(TSAN_TESTS) passed"

# libFuzzer (clang, ASan + UBSan, in the asan tree): each target for SECONDS seconds from
# the seed corpus in tests/fuzz/corpus/; new inputs go to build/fuzz/corpus/, crashes to
# build/fuzz/crashes/.
FUZZ_TARGETS := scene obj ply image part xml gltf
fuzz:
	@scripts/install-deps --clang
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@mkdir -p build/fuzz/crashes
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p build/fuzz/corpus/$$t; \
	  echo "fuzzing $$t for $(SECONDS) s"; \
	  build/asan/tests/fuzz/fuzz_$$t -max_total_time=$(SECONDS) -timeout=60 -rss_limit_mb=4096 -print_final_stats=1 \
	    -artifact_prefix=build/fuzz/crashes/$$t- build/fuzz/corpus/$$t tests/fuzz/corpus/$$t \
	    >build/fuzz/$$t.log 2>&1 || { tail -50 build/fuzz/$$t.log; echo "fuzz_$$t failed: see build/fuzz/crashes/"; exit 1; }; \
	  grep -E "^(Done|stat::number_of_executed_units)" build/fuzz/$$t.log | head -1; \
	done

bench: build-release
	@bench/run.sh
	@bench/scaling.sh
	@python3 bench/portal.py
	@bench/robust_leaks.sh
	@dpkg-query -W -f='$${Status}' libllvm19 2>/dev/null | grep -q "install ok installed" || \
	  (apt-get install -y -q libllvm19 >/dev/null 2>&1 || sudo -n apt-get install -y -q libllvm19 >/dev/null 2>&1 || \
	   echo "Mitsuba's llvm_ad_rgb needs libllvm19: apt-get install libllvm19")
	@[ -x bench/.venv/bin/python ] || (python3 -m venv bench/.venv && bench/.venv/bin/pip install -q mitsuba numpy)
	@bench/env_cost.sh
	@bench/.venv/bin/python bench/compare_mitsuba.py

clean:
	rm -rf build out
