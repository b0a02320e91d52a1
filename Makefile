# HROV stack — top-level entry points. See README.md.
SHELL := /bin/bash
PY := /usr/bin/python3
JOBS ?= 2
CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON
# A pyenv python may come first on PATH; ROS tools need Debian's python3.
export PATH := /usr/bin:$(PATH)
DEMO_SCENARIO ?= under_ice
DEMO_OUT ?= $(CURDIR)/runs/demo

.PHONY: all setup build demo test bench lint goldens clean

all: build

setup:
	@scripts/setup.sh

build: setup
	@catkin_make -j$(JOBS) $(CATKIN_ARGS) > build.log 2>&1 || { tail -60 build.log; echo "build failed (full log: build.log)"; exit 1; }
	@grep -E 'warning:' build.log | sort -u | head -20 || true
	@echo "build: ok (log: build.log)"

LINK_KEY ?= $(HOME)/.hrov/link.key

demo: build
	@set +u; source devel/setup.bash && { test -f $(LINK_KEY) || { mkdir -p $(dir $(LINK_KEY)) && rosrun hrov_comms hrov_codec keygen $(LINK_KEY); }; }
	@set +u; source devel/setup.bash && rosrun hrov_bringup run_scenario $(DEMO_SCENARIO) --out $(DEMO_OUT)
	@echo "demo: report page $(DEMO_OUT)/index.html (bag, metrics, logbook and figures in $(DEMO_OUT))"

test: build
	@scripts/run_tests.sh

bench: build
	@set +u; source devel/setup.bash && scripts/bench.sh

lint: setup
	@catkin_lint -W1 --strict src

goldens: build
	@set +u; source devel/setup.bash && $(PY) tests/scenarios/refresh_goldens.py

clean:
	rm -rf build devel install build.log
