.PHONY: setup demo test model model-compositional model-rover model-gemma

VENV := .venv

setup: $(VENV)/.installed

$(VENV)/.installed: setup.py scripts/install.sh
	bash scripts/install.sh
	touch $@

demo: setup
	$(VENV)/bin/roslm demo

test: setup
	$(VENV)/bin/python -m pytest -q test

# The shipped drone adapter from this commit's code: synthesis and five SFT stages of the moves
# program style continuing an earlier shipped adapter in config/start_adapter/, then the export
# of the last three's exact mean (docs/recipe.md). Resumable: run it again after an interruption. RECIPE_OUT=... to build elsewhere.
RECIPE_OUT ?= runs/moves
model: setup
	$(VENV)/bin/roslm recipe config/recipe_moves.yaml --out $(RECIPE_OUT)

# The compositional adapter that the moves stages continue, from the adapter in config/start_adapter/.
COMPOSITIONAL_RECIPE_OUT ?= runs/compositional
model-compositional: setup
	$(VENV)/bin/roslm recipe config/recipe_compositional.yaml --out $(COMPOSITIONAL_RECIPE_OUT)

# The shipped rover adapter (robot.profile rover): rover synthesis with the mission kinds and two SFT
# stages continuing the previous shipped rover adapter in config/start_adapter/, then the export of
# their exact mean (docs/profiles.md).
ROVER_RECIPE_OUT ?= runs/rover
model-rover: setup
	$(VENV)/bin/roslm recipe config/recipe_rover.yaml --out $(ROVER_RECIPE_OUT)

# The compositional recipe on Gemma 3 270M, from its base (issue 13's model choice; not shipped).
GEMMA_RECIPE_OUT ?= runs/gemma
model-gemma: setup
	$(VENV)/bin/roslm recipe config/recipe_gemma.yaml --out $(GEMMA_RECIPE_OUT)
