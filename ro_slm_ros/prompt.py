"""System prompts, built from the skill contracts: ``PROMPT_STYLES`` for the drone,
``ROVER_PROMPT_STYLES`` for the rover (``profiles.py`` gives each profile its own).

* ``gsce`` (``rover-gsce``): the long prompt in the style of the GSCE baseline (guidelines, the
  skill API, frame and yaw rules with the body-to-world transform, worked examples), for untuned or
  large models.
* ``compact`` (``rover-compact``): the short prompt of the fine-tuned models whose programs write
  each body-frame move out with ``aw.fly_to`` (the ``blocks`` program style).
* ``moves``: the short prompt of the ``moves`` program style, where each body-frame or vertical
  move is one ``aw.move`` call.
* ``table``: the short prompt of the table answer form: the model writes only one literal table of
  steps, and ``program_text`` completes it with ``TABLE_LOOP``, the same loop for every program.
"""
from __future__ import annotations

from typing import Callable

from . import rover_contract
from .contract import api_reference_markdown, frame_rules
from .executor import strip_code_fences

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


def worked_examples(examples: tuple[tuple[str, str], ...]) -> str:
    return "\n\n".join(f"Instruction: {instruction}\n```python\n{code}\n```" for instruction, code in examples)


def _gsce_prompt(robot: str, api: str, movement: str, reference: str, rules: str, conventions: str,
                 examples: tuple[tuple[str, str], ...]) -> str:
    """The GSCE-style prompt of one robot: its guidelines, skills, frame rules and worked examples."""
    return (
        f"You write Python programs that {robot} through the `{api}` object.\n\n"
        "Guidelines:\n"
        "- Reply with one Python code block and nothing else.\n"
        f"- Use only the `{api}` skills below, `import math`, arithmetic, lists, `for i in range(n)` and `if`.\n"
        f"{movement}"
        "- One skill call per action, in the order the instruction gives them.\n\n"
        f"Skills:\n{reference}\n\n"
        f"Frames and heading:\n{rules}\n"
        f"{conventions}\n\n"
        f"Examples:\n\n{worked_examples(examples)}"
    )


def gsce_system_prompt() -> str:
    return _gsce_prompt(
        "fly a multirotor drone", "aw",
        "- The drone is already hovering; do not take off or land unless told to.\n"
        "- Every movement is relative to the drone's current position unless a point is given: read the "
        "position with aw.get_drone_position() and the heading with aw.get_yaw() before computing a target.\n",
        api_reference_markdown(), frame_rules(),
        "Turning clockwise by a adds a to the heading; counterclockwise subtracts it. "
        "'Face east' means aw.set_yaw(90).", WORKED_EXAMPLES)


def compact_system_prompt() -> str:
    return "Write a Python program for the drone API `aw` (world frame NED, yaw clockwise from north)."


def moves_system_prompt() -> str:
    return ("Write a Python program for the drone API `aw` (world frame NED, yaw clockwise from north, "
            "aw.move in the body frame).")


def table_system_prompt() -> str:
    return "Write the steps table for the drone API `aw` (world frame NED, yaw clockwise from north)."


PROMPT_STYLES = {"gsce": gsce_system_prompt, "compact": compact_system_prompt, "moves": moves_system_prompt,
                 "table": table_system_prompt}

# The table answer form: a list of (kind, a, b, c) steps that this loop flies. Kinds: "body"
# (forward, right, up m), "world" (north, east, up m), "turn" (a degrees, clockwise positive),
# "face" (heading a), "goto" (back to points[a], the position before step a), "takeoff", "land".
# The model writes ``steps = [...]`` only: fewer tokens and fewer choices per token than a whole
# program, and the loop it would repeat verbatim costs no decoding.
TABLE_LOOP = """points = [aw.get_drone_position() for i in range(len(steps) + 1)]
for i in range(len(steps)):
    kind, a, b, c = steps[i]
    x, y, z = aw.get_drone_position()
    yaw = math.radians(aw.get_yaw())
    if kind == "takeoff":
        aw.takeoff()
    elif kind == "land":
        aw.land()
    elif kind == "turn":
        aw.set_yaw(aw.get_yaw() + a)
    elif kind == "face":
        aw.set_yaw(a)
    elif kind == "goto":
        aw.fly_to(points[a])
    elif kind == "world":
        aw.fly_to([x + a, y + b, z - c])
    else:
        aw.fly_to([x + a * math.cos(yaw) - b * math.sin(yaw), y + a * math.sin(yaw) + b * math.cos(yaw), z - c])
    points[i + 1] = aw.get_drone_position()
"""
TABLE_STYLES = ("table",)  # the prompt styles whose answer is a steps table, not a program


def program_text(answer: str, prompt_style: str) -> str:
    """The program an answer written under ``prompt_style`` stands for: its code, or for a table
    style the table completed with ``TABLE_LOOP``."""
    code = strip_code_fences(answer)
    return f"import math\n{code}\n{TABLE_LOOP}" if prompt_style in TABLE_STYLES else code


ROVER_WORKED_EXAMPLES: tuple[tuple[str, str], ...] = (
    (
        "Drive a square with 1.5 meter sides, turning left at each corner.",
        "for i in range(4):\n"
        "    gv.move(1.5, 0)\n"
        "    gv.turn(90)",
    ),
    (
        "Drive 2 meters forward, slide 1 meter to the right, then go back to where you started and face north.",
        "x, y, yaw = gv.get_pose()\n"
        "gv.move(2, 0)\n"
        "gv.move(0, -1)\n"
        "gv.move_to(x, y)\n"
        "gv.turn_to(90)",
    ),
)


def rover_gsce_system_prompt() -> str:
    return _gsce_prompt(
        "drive an omnidirectional ground robot", "gv",
        "- gv.move is relative to the rover's own frame and keeps the heading: the base can drive "
        "sideways. gv.move_to goes to an absolute point; read the pose with gv.get_pose() first to "
        "compute one.\n",
        rover_contract.api_reference_markdown(), rover_contract.frame_rules(),
        "'Turn left by a' means gv.turn(a), 'turn right by a' means gv.turn(-a). "
        "'Face north' means gv.turn_to(90).", ROVER_WORKED_EXAMPLES)


def rover_compact_system_prompt() -> str:
    return "Write a Python program for the rover API `gv` (odom frame ENU, yaw counter-clockwise from east)."


ROVER_PROMPT_STYLES = {"rover-gsce": rover_gsce_system_prompt, "rover-compact": rover_compact_system_prompt}
# Every style by its name; a name belongs to one profile (profiles.py gives each its own)
ALL_PROMPT_STYLES = {**PROMPT_STYLES, **ROVER_PROMPT_STYLES}


def chat_messages(instruction: str, style: str,
                  styles: dict[str, Callable[[], str]] = ALL_PROMPT_STYLES) -> list[dict[str, str]]:
    """The chat for ``instruction`` under prompt ``style`` (of a profile's ``styles``, if given)."""
    if style not in styles:
        raise ValueError(f"unknown prompt style {style!r}; choose from {sorted(styles)}")
    return [{"role": "system", "content": styles[style]()},
            {"role": "user", "content": instruction}]


# The chat format of a base model whose GGUF carries no chat template (a pretrained, not
# instruction-tuned, release), by ``general.architecture``: the format its instruction-tuned sibling
# uses, so that a fine-tune learns the turns that family expects. Training (``training.common``) and
# llama.cpp (``model.LlamaCppModel``) render the chat from this same text. Gemma has no system role:
# the system prompt opens the first user turn.
UNTEMPLATED_CHAT_FORMATS = {
    "gemma3": (
        "{{ bos_token }}"
        "{% if messages[0]['role'] == 'system' %}"
        "{% set system = messages[0]['content'] ~ '\\n\\n' %}{% set turns = messages[1:] %}"
        "{% else %}{% set system = '' %}{% set turns = messages %}{% endif %}"
        "{% for message in turns %}"
        "{{ '<start_of_turn>' ~ ('model' if message['role'] == 'assistant' else 'user') ~ '\\n'"
        " ~ (system if loop.first else '') ~ message['content'] ~ '<end_of_turn>\\n' }}"
        "{% endfor %}"
        "{% if add_generation_prompt %}{{ '<start_of_turn>model\\n' }}{% endif %}"
    ),
}


def untemplated_chat_format(architecture: str, model: object) -> str:
    """``UNTEMPLATED_CHAT_FORMATS[architecture]``, or a clear error naming ``model``."""
    if architecture not in UNTEMPLATED_CHAT_FORMATS:
        raise ValueError(f"{model} carries no chat template and {architecture!r} has none in "
                         f"prompt.UNTEMPLATED_CHAT_FORMATS")
    return UNTEMPLATED_CHAT_FORMATS[architecture]
