# musa: `make render` renders the showcase, `make test` runs every test.
# Both install missing Debian packages first (scripts/install-deps).
SCENE ?= scenes/showcase.json
JOBS  ?= $(shell nproc)

.PHONY: render test deps build-release build-test bench clean

deps:
	@scripts/install-deps

build-release: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

build-test: deps
	@cmake --preset test >/dev/null
	@cmake --build --preset test -j $(JOBS)

render: build-release
	@build/release/musa render $(SCENE) -o out/showcase.exr -o out/showcase.png
	@echo "showcase written to out/showcase.exr and out/showcase.png"

test: build-test
	@cd build/test && ctest --output-on-failure -j $(JOBS)

bench: build-release
	@bench/run.sh

clean:
	rm -rf build out
