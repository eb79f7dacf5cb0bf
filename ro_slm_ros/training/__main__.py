"""``python -m ro_slm_ros.training sft|grpo|recipe ...``: the same as ``roslm train`` / ``roslm recipe``,
as a module, so that ``accelerate launch -m ro_slm_ros.training sft --config ...`` starts one
process per GPU (docs/recipe.md)."""
import sys

from ..cli import main

if __name__ == "__main__":
    argv = sys.argv[1:]
    main(argv if argv[:1] == ["recipe"] else ["train", *argv])
