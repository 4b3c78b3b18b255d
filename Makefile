# musa: `make render` renders the showcase, `make test` runs every test.
# Both install missing Debian packages first (scripts/install-deps).
# `make render QUALITY=final` renders the kitchen at 1920x1080 and high spp.
QUALITY  ?= preview
ifeq ($(QUALITY),final)
SCENE    ?= scenes/kitchen/kitchen_final.json
else
SCENE    ?= scenes/kitchen/kitchen.json
endif
EXPOSURE ?= 1
JOBS     ?= $(shell nproc)

.PHONY: render test test-sanitize deps build-release build-test bench clean

deps:
	@scripts/install-deps

build-release: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

build-test: deps
	@cmake --preset test >/dev/null
	@cmake --build --preset test -j $(JOBS)

render: build-release
	@build/release/musa render $(SCENE) -o out/showcase.exr -o out/showcase.png --exposure $(EXPOSURE)
	@echo "showcase written to $(CURDIR)/out/showcase.exr and $(CURDIR)/out/showcase.png"

test: build-test
	@cd build/test && ctest --output-on-failure -j $(JOBS)

# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer.
test-sanitize: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

bench: build-release
	@bench/run.sh
	@dpkg-query -W -f='$${Status}' libllvm19 2>/dev/null | grep -q "install ok installed" || \
	  (apt-get install -y -q libllvm19 >/dev/null 2>&1 || sudo -n apt-get install -y -q libllvm19 >/dev/null 2>&1 || \
	   echo "Mitsuba's llvm_ad_rgb needs libllvm19: apt-get install libllvm19")
	@[ -x bench/.venv/bin/python ] || (python3 -m venv bench/.venv && bench/.venv/bin/pip install -q mitsuba numpy)
	@bench/.venv/bin/python bench/compare_mitsuba.py

clean:
	rm -rf build out
