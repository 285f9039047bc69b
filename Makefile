# taskstudio: the two commands of the README, and the ones they are made of.
#   make run    install what is missing, build the UI and the server, serve on 127.0.0.1:8080
#   make test   install what is missing, run every test (cargo, fuzzing, web unit, browser end-to-end)
#   make screenshots  the README's screenshots, from the running samples
#   make bench  benchmarks: API load, parsing speed vs NLTK (AoG, PCFG, SCFG), ACA/DTAK speed vs NumPy, LSTM training steps vs PyTorch, the AoG paper's tables, dialogue correction, the box study's confusion matrix, the logic-words flag and bell tasks (reduced), exports vs pyarrow, the editor on a long demonstration, speech recognition's speed and word accuracy
SHELL := /bin/bash
.DEFAULT_GOAL := help

CARGO_TARGET_DIR ?= $(CURDIR)/target
export CARGO_TARGET_DIR
ADDR ?= 127.0.0.1:8080
DATA_DIR ?= ./data
# Where meshcat clients (meshcat-python, Drake) connect: meshcat's own default port.
MESHCAT_ZMQ ?= tcp://127.0.0.1:6000

# Debian packages each command needs, as command=package pairs.
RUN_TOOLS := ffmpeg=ffmpeg espeak-ng=espeak-ng
TEST_TOOLS := ffmpeg=ffmpeg espeak-ng=espeak-ng /usr/bin/chromium=chromium xmllint=libxml2-utils

# PocketSphinx 5.1.1 (it ships its en-us model) for the speech-recognition jobs.
SPEECH_VENV := $(CARGO_TARGET_DIR)/speech-venv
export TASKSTUDIO_SPEECH_PYTHON := $(SPEECH_VENV)/bin/python

# The Rerun web viewer that matches the rerun crate (0.36.3) ships inside the
# crate re_web_viewer_server on crates.io (npm's @rerun-io/web-viewer stops at
# 0.33); its web_viewer/ folder is unpacked here, checked against the index's sha256.
RERUN_VERSION := 0.36.3
RERUN_VIEWER_SHA256 := 82d1d7ba0b0f236a054ec1e2bf044fbf03f23f2ba408ebaff00b2d1bdc8275a5
RERUN_VIEWER_DIR := build/rerun-viewer
export TASKSTUDIO_RERUN_VIEWER_DIR := $(CURDIR)/$(RERUN_VIEWER_DIR)

# meshcat's JavaScript viewer ships inside PyPI's meshcat 0.3.2 (the wheel's
# meshcat/viewer/dist/); pip downloads the wheel, checked against its sha256,
# and its main.min.js (with its licence files) is unpacked here.
MESHCAT_VERSION := 0.3.2
MESHCAT_WHEEL_SHA256 := cba0465d0e29658c48bb65d27f5c8e04ff0a1ac8ce916d65621146c06258a1c7
MESHCAT_VIEWER_DIR := build/meshcat-viewer
export TASKSTUDIO_MESHCAT_VIEWER_DIR := $(CURDIR)/$(MESHCAT_VIEWER_DIR)

.PHONY: help run test bench screenshots lint web web-deps e2e-deps speech-venv rerun-viewer meshcat-viewer robot-venv openapi run-deps test-deps clean fuzz fuzz-deps

help:
	@sed -n 's/^#   //p' Makefile

# Installs the Debian packages whose commands are missing (as root, via apt-get).
define apt_install
	@missing=""; for pair in $(1); do tool=$${pair%%=*}; pkg=$${pair#*=}; \
	  command -v "$$tool" >/dev/null 2>&1 || [ -x "$$tool" ] || missing="$$missing $$pkg"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi
endef

run-deps:
	$(call apt_install,$(RUN_TOOLS))

test-deps:
	$(call apt_install,$(TEST_TOOLS))

web/node_modules/.installed: web/package.json web/package-lock.json
	cd web && npm ci --no-audit --no-fund
	@touch $@

e2e/node_modules/.installed: e2e/package.json e2e/package-lock.json
	cd e2e && npm ci --no-audit --no-fund
	@touch $@

# Debian's python3 may lack the venv module until python3-venv is installed.
$(SPEECH_VENV)/.installed:
	python3 -m venv $(SPEECH_VENV) 2>/dev/null || { rm -rf $(SPEECH_VENV); \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv && \
	  python3 -m venv $(SPEECH_VENV); }
	$(SPEECH_VENV)/bin/pip install --quiet --disable-pip-version-check pocketsphinx==5.1.1
	@touch $@

# The viewer's web files come from the re_web_viewer_server crate, an optional
# dependency of the server that nothing builds: `cargo fetch` brings it from the
# Rust package registry into cargo's cache, where its sha256 is checked.
$(RERUN_VIEWER_DIR)/.installed:
	@mkdir -p build && crate=build/re_web_viewer_server-$(RERUN_VERSION).crate; \
	cache="$${CARGO_HOME:-$$HOME/.cargo}/registry/cache"; \
	ls $$cache/*/re_web_viewer_server-$(RERUN_VERSION).crate >/dev/null 2>&1 || cargo fetch --quiet; \
	cp "$$(ls $$cache/*/re_web_viewer_server-$(RERUN_VERSION).crate | head -1)" $$crate && \
	echo "$(RERUN_VIEWER_SHA256)  $$crate" | sha256sum -c --quiet - && \
	rm -rf $(RERUN_VIEWER_DIR) && mkdir -p $(RERUN_VIEWER_DIR) && \
	tar -xzf $$crate -C $(RERUN_VIEWER_DIR) --strip-components=2 re_web_viewer_server-$(RERUN_VERSION)/web_viewer && \
	rm $$crate
	@touch $@

rerun-viewer: $(RERUN_VIEWER_DIR)/.installed

$(MESHCAT_VIEWER_DIR)/.installed:
	@mkdir -p build/meshcat-wheel && rm -f build/meshcat-wheel/*.whl && \
	python3 -m pip download --quiet --disable-pip-version-check --no-deps --only-binary :all: \
	  -d build/meshcat-wheel meshcat==$(MESHCAT_VERSION) && \
	wheel=build/meshcat-wheel/meshcat-$(MESHCAT_VERSION)-py3-none-any.whl && \
	echo "$(MESHCAT_WHEEL_SHA256)  $$wheel" | sha256sum -c --quiet - && \
	rm -rf $(MESHCAT_VIEWER_DIR) && mkdir -p $(MESHCAT_VIEWER_DIR) && \
	python3 -c 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); d = "meshcat/viewer/dist/"; \
	  [open(sys.argv[2] + "/" + n[len(d):], "wb").write(z.read(n)) for n in ("main.min.js", "main.min.js.LICENSE.txt", "main.min.js.THIRD_PARTY_LICENSES.json") for n in [d + n]]' \
	  $$wheel $(MESHCAT_VIEWER_DIR) && \
	rm -rf build/meshcat-wheel
	@touch $@

meshcat-viewer: $(MESHCAT_VIEWER_DIR)/.installed

# meshcat-python and the viser companion (python/taskstudio-viser, with viser
# 1.1.1), for the robot page's browser tests: a meshcat client drawing into the
# studio, and the companion showing a demonstration.
ROBOT_VENV := $(CARGO_TARGET_DIR)/robot-venv
export TASKSTUDIO_ROBOT_PYTHON := $(ROBOT_VENV)/bin/python
VISER_COMPANION := python/taskstudio-viser
$(ROBOT_VENV)/.installed: $(VISER_COMPANION)/pyproject.toml $(wildcard $(VISER_COMPANION)/taskstudio_viser/*.py)
	python3 -m venv $(ROBOT_VENV) 2>/dev/null || { rm -rf $(ROBOT_VENV); \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv && \
	  python3 -m venv $(ROBOT_VENV); }
	$(ROBOT_VENV)/bin/pip install --quiet --disable-pip-version-check meshcat==$(MESHCAT_VERSION) ./$(VISER_COMPANION)
	@touch $@

robot-venv: $(ROBOT_VENV)/.installed
# pyarrow in the same virtualenv, for the LeRobot schema check of the tests.
$(SPEECH_VENV)/.pyarrow: $(SPEECH_VENV)/.installed
	$(SPEECH_VENV)/bin/pip install --quiet --disable-pip-version-check pyarrow==26.0.1
	@touch $@

# schemathesis 4.32.5 for the API contract run of `make test` (scripts/schemathesis.sh).
API_VENV := $(CARGO_TARGET_DIR)/api-venv
$(API_VENV)/.installed:
	python3 -m venv $(API_VENV) 2>/dev/null || { rm -rf $(API_VENV); \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv && \
	  python3 -m venv $(API_VENV); }
	$(API_VENV)/bin/pip install --quiet --disable-pip-version-check schemathesis==4.32.5
	@touch $@

speech-venv: $(SPEECH_VENV)/.installed
web-deps: web/node_modules/.installed
e2e-deps: e2e/node_modules/.installed

web: web-deps
	cd web && npm run build

# The server builds without the Rerun SDK; its recording writer (taskstudio-rrd,
# most of the build) builds in the background once the server is up, and the
# server uses it as soon as it is there (recordings answer 503 until then).
RRD_WRITER_LOG := build/rrd-writer.log

run: run-deps speech-venv rerun-viewer meshcat-viewer web
	cargo build --release -p taskstudio
	@mkdir -p build
	@echo "building the Rerun recording writer in the background ($(RRD_WRITER_LOG)); recordings are ready when it ends"
	@nohup nice cargo build --release -p taskstudio-rrd >$(RRD_WRITER_LOG) 2>&1 &
	$(CARGO_TARGET_DIR)/release/taskstudio serve --addr $(ADDR) --data-dir $(DATA_DIR) --web-dir web/dist --meshcat-zmq $(MESHCAT_ZMQ)

lint: web-deps
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -- -D warnings
	cd web && npm run lint && npm run typecheck

test: test-deps speech-venv $(SPEECH_VENV)/.pyarrow $(API_VENV)/.installed rerun-viewer meshcat-viewer robot-venv web-deps e2e-deps lint
	cargo test --workspace
	$(MAKE) fuzz
	$(TASKSTUDIO_SPEECH_PYTHON) scripts/test_check_lerobot.py
	cd web && npm test
	$(MAKE) web
	cargo build -p taskstudio -p taskstudio-rrd
	scripts/schemathesis.sh $(API_VENV)/bin/schemathesis $(CARGO_TARGET_DIR)/debug/taskstudio
	cd e2e && TASKSTUDIO_BIN=$(CARGO_TARGET_DIR)/debug/taskstudio TASKSTUDIO_WEB_DIR=$(CURDIR)/web/dist npm test

# The README's screenshots, from the real UI on the samples (e2e/screenshots.mjs).
screenshots: test-deps rerun-viewer web e2e-deps
	cargo build -p taskstudio -p taskstudio-rrd
	cd e2e && TASKSTUDIO_BIN=$(CARGO_TARGET_DIR)/debug/taskstudio TASKSTUDIO_WEB_DIR=$(CURDIR)/web/dist node screenshots.mjs

# Fuzzing: every parser of uploaded text, FUZZ_SECONDS each, with cargo-fuzz
# on stable Rust (`-s none`: libFuzzer's coverage guidance, no sanitizer).
# New inputs go to a scratch folder; the committed seeds stay as they are.
# A fixed seed makes the mutations the same on every run (FUZZ_SEED=0: random).
FUZZ_TARGETS := transcripts streams imports frame_grammar scfg jaog grammars
FUZZ_SECONDS ?= 10
FUZZ_SEED ?= 1

fuzz-deps:
	@command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --version 0.13.2 --locked

fuzz: fuzz-deps
	@for t in $(FUZZ_TARGETS); do \
	  scratch=$$(mktemp -d); \
	  echo "fuzzing $$t for $(FUZZ_SECONDS) s"; \
	  cargo fuzz run $$t -s none --fuzz-dir fuzz $$scratch fuzz/corpus/$$t -- \
	    -max_total_time=$(FUZZ_SECONDS) -seed=$(FUZZ_SEED) -rss_limit_mb=1024 -timeout=10 -max_len=65536 2>$$scratch.log \
	    || { tail -50 $$scratch.log; exit 1; }; \
	  grep -E '^Done [0-9]+ runs' $$scratch.log || tail -3 $$scratch.log; \
	  rm -rf $$scratch $$scratch.log; \
	done

BENCH_VENV := $(CARGO_TARGET_DIR)/bench-venv

$(BENCH_VENV)/.installed:
	python3 -m venv $(BENCH_VENV)
	$(BENCH_VENV)/bin/pip install --quiet nltk==3.10.4
	@touch $@

# NumPy in the same virtualenv, for the ACA/DTAK peer (backend/bench/benches/aca_numpy.py);
# 2.4.6 is the last NumPy for Python 3.11 (2.5 needs 3.12).
$(BENCH_VENV)/.numpy: $(BENCH_VENV)/.installed
	$(BENCH_VENV)/bin/pip install --quiet --disable-pip-version-check numpy==2.4.6
	@touch $@

# PyTorch 2.15.0 from PyPI (with the CUDA libraries its Linux wheel requires, some
# GB; the bench runs it on the CPU) for the LSTM step-time peer (benches/lstm_torch.py).
$(BENCH_VENV)/.torch: $(BENCH_VENV)/.numpy
	$(BENCH_VENV)/bin/pip install --quiet --disable-pip-version-check torch==2.15.0
	@touch $@

# scikit-learn (DBSCAN, one-class SVM) and ruptures (change points), the learned-symbols
# pipeline's peers (scripts/bench_symbols_peers.py).
$(BENCH_VENV)/.sklearn: $(BENCH_VENV)/.numpy
	$(BENCH_VENV)/bin/pip install --quiet --disable-pip-version-check scikit-learn==1.9.1 ruptures==1.1.10
	@touch $@

bench: $(BENCH_VENV)/.installed $(BENCH_VENV)/.numpy $(BENCH_VENV)/.torch $(BENCH_VENV)/.sklearn $(SPEECH_VENV)/.pyarrow test-deps web-deps e2e-deps
	cargo bench -p taskstudio --bench api_load
	NLTK_PYTHON=$(BENCH_VENV)/bin/python cargo bench -p taskstudio-bench --bench parse_speed
	NLTK_PYTHON=$(BENCH_VENV)/bin/python cargo bench -p taskstudio-bench --bench scfg_speed
	NUMPY_PYTHON=$(BENCH_VENV)/bin/python cargo bench -p taskstudio-bench --bench taog_speed
	TORCH_PYTHON=$(BENCH_VENV)/bin/python cargo bench -p taskstudio-bench --bench lstm_speed
	cargo build --release -p taskstudio -p taskstudio-rrd
	mkdir -p $(CARGO_TARGET_DIR)/bench
	$(CARGO_TARGET_DIR)/release/taskstudio bench aog --json $(CARGO_TARGET_DIR)/bench/aog.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench correct --json $(CARGO_TARGET_DIR)/bench/correct.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench boxes --json $(CARGO_TARGET_DIR)/bench/boxes.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench openbottle --json $(CARGO_TARGET_DIR)/bench/openbottle.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench glove --json $(CARGO_TARGET_DIR)/bench/glove.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench flag --json $(CARGO_TARGET_DIR)/bench/flag.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench flag --hidden 100 --noise 0 --json $(CARGO_TARGET_DIR)/bench/flag-noise-free.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench flag --quick --removed 25 --json $(CARGO_TARGET_DIR)/bench/flag-25.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench flag --quick --removed 50 --json $(CARGO_TARGET_DIR)/bench/flag-50.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench bell --quick --json $(CARGO_TARGET_DIR)/bench/bell.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench symbols --json $(CARGO_TARGET_DIR)/bench/symbols.json --peers $(CARGO_TARGET_DIR)/bench/symbols-peers
	$(BENCH_VENV)/bin/python scripts/bench_symbols_peers.py --bin $(CARGO_TARGET_DIR)/release/taskstudio --dir $(CARGO_TARGET_DIR)/bench/symbols-peers --json $(CARGO_TARGET_DIR)/bench/symbols-peers.json
	$(CARGO_TARGET_DIR)/release/taskstudio bench speech --python $(TASKSTUDIO_SPEECH_PYTHON) --json $(CARGO_TARGET_DIR)/bench/speech.json
	$(TASKSTUDIO_SPEECH_PYTHON) scripts/bench_export.py --bin $(CARGO_TARGET_DIR)/release/taskstudio --sizes 100,1000 --json $(CARGO_TARGET_DIR)/bench/export.json
	$(MAKE) web
	cd e2e && TASKSTUDIO_BIN=$(CARGO_TARGET_DIR)/release/taskstudio TASKSTUDIO_WEB_DIR=$(CURDIR)/web/dist node bench/editor_load.mjs

# Regenerates the OpenAPI snapshot the web client's types come from.
openapi:
	UPDATE_OPENAPI=1 cargo test -p taskstudio --test openapi

clean:
	cargo clean
	rm -rf web/dist web/node_modules e2e/node_modules
