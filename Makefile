# softgrain: the two set-up commands of the README.
#   make demo   installs missing Debian packages, builds, runs the default deposition
#   make test   installs, builds, runs every test (ctest)
# Other targets: make build, make bench, make asan, make clean.
SHELL := /bin/bash
BUILD := build/release
JOBS  ?= $(shell nproc)
DEPS  := cmake g++ make pkg-config libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev \
         libboost-dev libsuitesparse-dev libopencv-dev libtomlplusplus-dev libcli11-dev \
         libhdf5-dev libgtest-dev libbenchmark-dev libopenmpi-dev openmpi-bin python3

# The benchmark's peers: LAMMPS (2000 disks) and scipy/scikit-image (pores).
BENCH_DEPS := lammps python3-scipy python3-skimage python3-pil

.PHONY: deps bench-deps build demo test bench asan clean

deps bench-deps: PKGS = $(if $(filter bench-deps,$@),$(BENCH_DEPS),$(DEPS))
deps bench-deps:
	@missing=$$(for p in $(PKGS); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing: $$missing"; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -qq && apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build: deps
	cmake --preset release > /dev/null
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/apps/softgrain deposit data/examples/demo.toml -o runs/demo --force --plot
	$(BUILD)/apps/softgrain render runs/demo/final.h5 -o runs/demo/packing.png --forces --force
	@echo "demo results: runs/demo/ (packing.png, timeseries.png, summary.json, timeseries.csv, final.h5, snapshots/)"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build bench-deps
	$(BUILD)/tests/bench/softgrain_bench $(BUILD)/bench.csv

asan: deps
	cmake --preset asan > /dev/null
	cmake --build build/asan -j $(JOBS)
	cd build/asan && UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf build
