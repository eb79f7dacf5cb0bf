.PHONY: setup demo test

VENV := .venv

setup: $(VENV)/.installed

$(VENV)/.installed: setup.py scripts/install.sh
	bash scripts/install.sh
	touch $@

demo: setup
	$(VENV)/bin/roslm demo

test: setup
	$(VENV)/bin/python -m pytest -q test
