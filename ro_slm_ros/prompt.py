"""System prompts, built from the skill contract.

* ``gsce``: the long prompt in the style of the GSCE baseline (guidelines, the skill API, frame and
  yaw rules with the body-to-world transform, two worked examples), for untuned or large models.
* ``compact``: the short prompt that the fine-tuned models are trained and run with.
"""
from __future__ import annotations

from .contract import api_reference_markdown, frame_rules

WORKED_EXAMPLES: tuple[tuple[str, str], ...] = (
    (
        "Turn 90 degrees counterclockwise, then fly 5 meters forward in the drone's body frame.",
        "import math\n"
        "yaw = aw.get_yaw() - 90\n"
        "aw.set_yaw(yaw)\n"
        "x, y, z = aw.get_drone_position()\n"
        "heading = math.radians(yaw)\n"
        "aw.fly_to([x + 5 * math.cos(heading), y + 5 * math.sin(heading), z])",
    ),
    (
        "Climb 3 meters in the world frame, face the local west, then fly 6 meters right in the body frame.",
        "import math\n"
        "x, y, z = aw.get_drone_position()\n"
        "aw.fly_to([x, y, z - 3])\n"
        "aw.set_yaw(270)\n"
        "heading = math.radians(aw.get_yaw())\n"
        "x, y, z = aw.get_drone_position()\n"
        "aw.fly_to([x - 6 * math.sin(heading), y + 6 * math.cos(heading), z])",
    ),
)


def gsce_system_prompt() -> str:
    examples = "\n\n".join(
        f"Instruction: {instruction}\n```python\n{code}\n```" for instruction, code in WORKED_EXAMPLES)
    return (
        "You write Python programs that fly a multirotor drone through the `aw` object.\n\n"
        "Guidelines:\n"
        "- Reply with one Python code block and nothing else.\n"
        "- Use only the `aw` skills below, `import math`, arithmetic, lists, `for i in range(n)` and `if`.\n"
        "- The drone is already hovering; do not take off or land unless told to.\n"
        "- Every movement is relative to the drone's current position unless a point is given: read the "
        "position with aw.get_drone_position() and the heading with aw.get_yaw() before computing a target.\n"
        "- One skill call per action, in the order the instruction gives them.\n\n"
        f"Skills:\n{api_reference_markdown()}\n\n"
        f"Frames and heading:\n{frame_rules()}\n"
        "Turning clockwise by a adds a to the heading; counterclockwise subtracts it. "
        "'Face east' means aw.set_yaw(90).\n\n"
        f"Examples:\n\n{examples}"
    )


def compact_system_prompt() -> str:
    return "Write a Python program for the drone API `aw` (world frame NED, yaw clockwise from north)."


PROMPT_STYLES = {"gsce": gsce_system_prompt, "compact": compact_system_prompt}


def chat_messages(instruction: str, style: str) -> list[dict[str, str]]:
    if style not in PROMPT_STYLES:
        raise ValueError(f"unknown prompt style {style!r}; choose from {sorted(PROMPT_STYLES)}")
    return [{"role": "system", "content": PROMPT_STYLES[style]()},
            {"role": "user", "content": instruction}]
