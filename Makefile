# parafsi: two entry points for users, `make demo` and `make test`.
# Both create .venv when missing (installing the system libraries gmsh and off-screen
# pyvista need, when missing), install parafsi with its test extras, then run.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.parafsi-installed
# gmsh needs GL/X client libraries and OpenMP; pyvista off-screen rendering needs EGL.
SYSTEM_PACKAGES := libglu1-mesa libgl1 libxcursor1 libxft2 libxinerama1 libgomp1 libegl1 shellcheck
DEMO_OUT ?= demo_out

.PHONY: demo test lint system-packages venv clean

demo: $(STAMP)
	$(VENV)/bin/parafsi demo examples/paper_dgb.toml -o $(DEMO_OUT)

# The Slurm job-array tests need a one-node cluster on localhost: install Slurm when missing
# and start it (root only); the tests that need it skip with the reason when it cannot start.
SLURM_DIR := $(CURDIR)/.slurm-local

test: $(STAMP)
	$(PY) -m ruff check src tests benchmarks
	@scripts/slurm-local.sh install || echo "parafsi: Slurm could not be installed; its tests will skip"
	@scripts/slurm-local.sh stop $(SLURM_DIR) >/dev/null 2>&1; rm -rf $(SLURM_DIR); \
	if scripts/slurm-local.sh start $(SLURM_DIR); then export SLURM_CONF=$(SLURM_DIR)/slurm.conf; \
	else echo "parafsi: no local Slurm cluster; its tests will skip"; fi; \
	$(PY) -m pytest; rc=$$?; \
	scripts/slurm-local.sh stop $(SLURM_DIR) >/dev/null 2>&1; \
	exit $$rc

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks

venv: $(STAMP)

system-packages:
	@if ! command -v dpkg-query >/dev/null 2>&1; then \
	  echo "parafsi: no dpkg on this machine; make sure these are installed: $(SYSTEM_PACKAGES)"; \
	  exit 0; fi; \
	missing=""; \
	for p in $(SYSTEM_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "parafsi: installing system packages:$$missing"; \
	  if [ "$$(id -u)" = 0 ]; then sudo=""; else sudo="sudo"; fi; \
	  $$sudo apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(STAMP): pyproject.toml | system-packages
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	@touch $(STAMP)

clean:
	rm -rf $(VENV) $(DEMO_OUT) .pytest_cache .ruff_cache .slurm-local
