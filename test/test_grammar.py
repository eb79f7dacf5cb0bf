"""The program grammar (ro_slm_ros/grammar.py) in llama.cpp's own grammar engine, on the shipped
model's vocabulary: it accepts every program synthesis writes, refuses what the executor refuses at
the syntax and name level, and under greedy decoding leaves a grammatical program unchanged."""
import json
import re

import llama_cpp
import pytest

from ro_slm_ros import config, contract, rover_contract
from ro_slm_ros.grammar import GrammarMatcher, program_grammar
from ro_slm_ros.model import LlamaCppModel
from ro_slm_ros.profiles import PROFILES
from ro_slm_ros.synthesis.run import SynthConfig, synthesize

SHIPPED = config.model_choice(config.DEFAULTS)


@pytest.fixture(scope="module")
def vocabulary() -> llama_cpp.Llama:
    return llama_cpp.Llama(model_path=str(SHIPPED.path), vocab_only=True, verbose=False)


@pytest.fixture(scope="module")
def drone(vocabulary) -> GrammarMatcher:
    return GrammarMatcher(vocabulary, program_grammar(contract.API))


def _programs(tmp_path, **settings) -> list[str]:
    synthesize(SynthConfig(plans=80, compositional_share=0.7, **settings), tmp_path, seed=4)
    rows = [json.loads(line) for line in (tmp_path / "train.jsonl").read_text().splitlines()]
    return sorted({row["messages"][2]["content"] for row in rows})


@pytest.mark.parametrize("settings", [{}, {"program_style": "table"}, {"profile": "rover"}],
                         ids=["drone", "drone-table", "rover"])
def test_every_synthesised_program_is_in_its_profiles_grammar(vocabulary, tmp_path, settings):
    api = rover_contract.API if settings.get("profile") == "rover" else contract.API
    matcher = GrammarMatcher(vocabulary, program_grammar(api))
    programs = _programs(tmp_path, **settings)
    assert len(programs) > 40
    refused = {program: where for program in programs if (where := matcher.first_refused(program)) is not None}
    assert not refused, [where[-200:] for where in refused.values()][:3]


@pytest.mark.parametrize("program, refused_at", [
    ("import os", "import os"),
    ("aw.goto([1, 2, 3])", "aw.goto"),
    ("aw.fly_to([1, 2, 3], 4)", "aw.fly_to([1, 2, 3],"),
    ("aw.takeoff(1)", "aw.takeoff(1"),
    ("gv.move(1, 0)", "gv."),
    ("x = aw._vehicle", "x = aw._"),
    ("x = math.system(1)", "x = math.system"),
    ("while True:\n    pass", "while True"),
    ("def f():\n    pass", "def f"),
    ("f = lambda: 1", "f = lambda:"),
    ("x = {1: 2}", "x = {"),
    ("x = [1, 2][0:1]", "x = [1, 2][0:"),
    ("aw.set_yaw(090)", "aw.set_yaw(09"),
    ("x = aw.get_yaw(", "x = aw.get_yaw(<end>"),
    ("for i in range(3):\naw.land()", "for i in range(3):\naw"),
])
def test_the_grammar_refuses_what_the_program_language_has_not(drone, program, refused_at):
    """``refused_at``: the text up to and including the first token the grammar refuses."""
    assert drone.first_refused(program) == refused_at


@pytest.mark.parametrize("program", [
    "x = 1 if aw.get_yaw() > 90 else -1.5",
    "ok = not (1 < 2 <= 3) and 4 != 5 or 6 == 6",
    "pairs = [(a, b) for a in range(3) for b in [1, 2] if a != b]",
    "print(f\"yaw {aw.get_yaw():.1f} at {aw.get_drone_position()[2]}\")",
    "x, y = -1, (2,)",
    "z = aw.get_drone_position()[2] ** 2 // 3 % 4",
    "for i in range(2):\n    for j in range(2):\n        if i == j:\n            pass\n        elif i < j:\n"
    "            continue\n        else:\n            break",
    "if 1:\n    aw.takeoff()\nelse:\n    aw.land()",
    "legs = [0, 0]\nlegs[1] += 5\naw.fly_to([0.5, .5, -3e0])",
])
def test_the_grammar_accepts_the_languages_other_forms(drone, program):
    assert drone.first_refused(program) is None


def test_the_rover_grammar_has_the_rover_skills_and_not_the_drones(vocabulary):
    rover = GrammarMatcher(vocabulary, program_grammar(rover_contract.API))
    assert rover.first_refused("x, y, yaw = gv.get_pose()\ngv.move(1.5, 0)\ngv.turn(-90)") is None
    assert rover.first_refused("aw.takeoff()") is not None


@pytest.mark.parametrize("profile, instructions", [
    ("drone", ["Take off and fly 5 metres north.", "Turn to face east, then climb 2 m."]),
    ("rover", ["Drive forward 2 metres, then turn left 90 degrees."]),
])
def test_greedy_decoding_under_the_grammar_writes_the_same_grammatical_program(vocabulary, profile, instructions):
    """The grammar only masks tokens, so a greedy program that is already in the grammar comes out
    unchanged: ``model.grammar`` costs speed and changes nothing that was grammatical."""
    params = dict(config.DEFAULTS, **{"robot.profile": profile, "model.n_threads": 1})
    matcher = GrammarMatcher(vocabulary, program_grammar(PROFILES[profile].api))
    free = LlamaCppModel.from_params(params)
    constrained = LlamaCppModel.from_params(dict(params, **{"model.grammar": True}))
    assert constrained.grammar == program_grammar(PROFILES[profile].api)
    for instruction in instructions:
        program = free.generate(instruction).text
        assert matcher.first_refused(program) is None, program
        assert constrained.generate(instruction).text == program


def outside_strings(text: str) -> str:
    """``text`` with its string literals emptied (a literal may be cut off at the token limit): the
    rover's grammar allows strings, so "aw." inside one is text, not a call."""
    return re.sub(r'"[^"\n]*"?|\'[^\'\n]*\'?', '""', text)


def test_decoding_follows_the_grammar_it_is_given():
    """Under the rover's grammar the drone model cannot write its own ``aw`` calls."""
    instruction = "Take off and fly 5 metres north."
    drone = LlamaCppModel(SHIPPED.path, SHIPPED.lora_path, SHIPPED.prompt_style, n_threads=1, max_tokens=48)
    assert "aw." in drone.generate(instruction).text
    under_rover = LlamaCppModel(SHIPPED.path, SHIPPED.lora_path, SHIPPED.prompt_style, n_threads=1, max_tokens=48,
                                grammar=program_grammar(rover_contract.API))
    assert "aw." not in outside_strings(under_rover.generate(instruction).text)


def test_checking_the_best_token_first_writes_what_masking_every_token_writes():
    """``GreedyFirst`` masks the vocabulary only where the grammar refuses the model's best token,
    and gives the program that llama-cpp-python's grammar sampler (masking before every token) gives."""
    from llama_cpp import LlamaGrammar, LogitsProcessorList

    from ro_slm_ros.prompt import chat_messages

    llm = llama_cpp.Llama(model_path=str(SHIPPED.path), lora_path=str(SHIPPED.lora_path), n_threads=1, verbose=False)
    rover = program_grammar(rover_contract.API)
    messages = chat_messages("Take off and fly 5 metres north.", SHIPPED.prompt_style)
    everywhere = llm.create_chat_completion(messages, temperature=0, max_tokens=48,
                                            grammar=LlamaGrammar.from_string(rover, verbose=False))
    processor = GrammarMatcher(llm, rover).greedy_first()
    llm.reset()  # evaluate the prompt afresh, as the first call did: reusing its cache changes the logits' last bits
    best_first = llm.create_chat_completion(messages, temperature=0, max_tokens=48,
                                            logits_processor=LogitsProcessorList([processor]))
    text = best_first["choices"][0]["message"]["content"]
    assert text == everywhere["choices"][0]["message"]["content"]
    assert processor.masked_tokens > 0 and "aw." not in outside_strings(text)
