"""Self-correction and the confirm mode, on the job queue and through roslm_node's topics."""
import json
import time

import pytest
from std_msgs.msg import String

from ro_slm_ros import config
from ro_slm_ros.composition import LocalGraph
from ro_slm_ros.correction import CorrectionSettings, choose
from ro_slm_ros.jobs import JobQueue
from ro_slm_ros.mission import MissionRunner
from ro_slm_ros.model import Branch, Decision, Generation, LlamaCppModel
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle

from test_hardening import Recorder

INSTRUCTION = "Fly 8 m north."
WRONG = "aw.fly_to([6, 0, -10])"
RIGHT = "x, y, z = aw.get_drone_position()\naw.fly_to([x + 8, y, z])"
REFUSED = "aw.fly_to([80, 0, -10])"


class ScriptedModel:
    """Returns its programs in order, one per call (the last one again once they run out); the
    first one's greedy decisions are ``decisions``."""

    def __init__(self, *programs: str, delay_s: float = 0.0, decisions: tuple[Decision, ...] = ()):
        self.programs = list(programs)
        self.calls: list[tuple[float | None, int | None]] = []
        self.branches: list[Branch | None] = []
        self.delay_s = delay_s
        self.first_decisions = decisions

    def generate(self, instruction, temperature=None, seed=None, branch=None):
        self.calls.append((temperature, seed))
        self.branches.append(branch)
        time.sleep(self.delay_s)
        text = self.programs[min(len(self.calls), len(self.programs)) - 1]
        return Generation(text, 10, 5, 0.001, 0.002 + self.delay_s)

    def decisions(self, generation):
        return self.first_decisions if generation.text == self.programs[0] else ()


def preflight():
    return MissionRunner(SimulatedVehicle(BENCHMARK_START)).preflight


def test_a_clean_first_program_is_flown_without_resampling():
    model = ScriptedModel(RIGHT, WRONG)
    choice = choose(INSTRUCTION, model, preflight(), CorrectionSettings(max_candidates=4))
    assert len(choice.candidates) == 1 and choice.chosen.generation.text == RIGHT
    assert model.calls == [(None, None)]


def test_resampling_replaces_a_program_the_check_refutes():
    model = ScriptedModel(WRONG, RIGHT, RIGHT, WRONG)
    choice = choose(INSTRUCTION, model, preflight(), CorrectionSettings(max_candidates=3, strategy="sample", seed=7, temperature=0.6))
    assert choice.chosen.generation.text == RIGHT
    assert choice.agreement == 1.0
    assert model.calls == [(None, None), (0.6, 8), (0.6, 9), (0.6, 10)]
    assert "8 m" in choice.candidates[0].findings[0].message


DECISIONS = (Decision(0, 11, 21, 3.0), Decision(1, 12, 22, 0.5), Decision(2, 13, 23, 1.5))


def test_branching_overrules_the_first_program_at_its_closest_calls_then_samples():
    model = ScriptedModel(WRONG, REFUSED, REFUSED, REFUSED, RIGHT, decisions=DECISIONS)
    choice = choose(INSTRUCTION, model, preflight(), CorrectionSettings(max_candidates=4, strategy="branch"))
    assert choice.chosen.generation.text == RIGHT
    assert model.branches == [None, Branch((11,), DECISIONS[1]), Branch((11, 12), DECISIONS[2]),
                              Branch((), DECISIONS[0]), None]
    assert model.calls == [(None, None)] * 4 + [(0.7, 4)]


def test_sampling_never_branches_and_a_model_without_decisions_is_sampled():
    sampled = ScriptedModel(WRONG, RIGHT, decisions=DECISIONS)
    choose(INSTRUCTION, sampled, preflight(), CorrectionSettings(max_candidates=2, strategy="sample"))
    assert sampled.branches == [None, None, None] and sampled.calls[1:] == [(0.7, 1), (0.7, 2)]
    unknown = ScriptedModel(WRONG, RIGHT)
    choice = choose(INSTRUCTION, unknown, preflight(), CorrectionSettings(max_candidates=1, strategy="branch"))
    assert choice.chosen.generation.text == RIGHT and unknown.calls == [(None, None), (0.7, 1)]


def test_an_unknown_strategy_is_refused():
    with pytest.raises(ValueError, match="unknown self-correction strategy 'beam'"):
        CorrectionSettings(strategy="beam")


def shipped_model(**kwargs) -> LlamaCppModel:
    shipped = config.model_choice(config.DEFAULTS)
    return LlamaCppModel(shipped.path, shipped.lora_path, shipped.prompt_style, n_threads=1, **kwargs)


BRANCHED = "Fly 4 m forward, then turn left 90 degrees."


def test_a_llama_generation_branches_at_a_decision_and_keeps_the_tokens_before_it():
    import llama_cpp

    model = shipped_model()
    first = model.generate(BRANCHED)
    decisions = model.decisions(first)
    tokens = [decision.token for decision in decisions]
    assert [decision.step for decision in decisions] == list(range(len(tokens)))
    assert model._llm.detokenize(tokens[:-1]).decode() == first.text
    assert llama_cpp.llama_vocab_is_eog(llama_cpp.llama_model_get_vocab(model._llm.model), tokens[-1])
    assert all(decision.margin > -0.01 for decision in decisions)  # greedy took the best token each time
    closest = min(decisions, key=lambda decision: decision.margin)
    second = model.generate(BRANCHED, branch=Branch.of(decisions, closest))
    followed = [decision.token for decision in model.decisions(second)]
    assert followed[:closest.step + 1] == [*tokens[:closest.step], closest.runner_up]
    assert model.generate(BRANCHED).text == first.text  # plain greedy generation is as before
    assert model.decisions(model.generate(BRANCHED, temperature=0.7, seed=1)) == ()


def test_the_replay_in_small_batches_gives_the_same_decisions():
    whole, chunked = shipped_model(), shipped_model()
    chunked._llm.n_batch = 8  # below the completion's length: the replay takes several decodes
    one, other = whole.decisions(whole.generate(BRANCHED)), chunked.decisions(chunked.generate(BRANCHED))
    assert len(one) > 16 and [(d.token, d.runner_up) for d in one] == [(d.token, d.runner_up) for d in other]
    assert all(abs(a.margin - b.margin) < 0.05 for a, b in zip(one, other))


def test_under_the_grammar_or_a_token_limit_there_is_no_branch():
    from ro_slm_ros import contract
    from ro_slm_ros.grammar import program_grammar

    constrained = shipped_model(grammar=program_grammar(contract.API))
    assert constrained.decisions(constrained.generate(BRANCHED)) == ()
    cut = shipped_model(max_tokens=5)
    assert cut.decisions(cut.generate(BRANCHED)) == ()


def test_the_budget_stops_resampling():
    model = ScriptedModel(WRONG, delay_s=0.2)
    choice = choose(INSTRUCTION, model, preflight(), CorrectionSettings(max_candidates=50, budget_s=0.5))
    assert choice.chosen is None
    assert 2 <= len(choice.candidates) <= 5


def test_single_pass_flies_the_first_program_that_passes_preflight():
    choice = choose(INSTRUCTION, ScriptedModel(WRONG), preflight(), CorrectionSettings(max_candidates=0))
    assert choice.chosen.generation.text == WRONG and choice.chosen.findings


def jobs_with(tmp_path, model, **kwargs):
    seen = Recorder()
    jobs = JobQueue(MissionRunner(SimulatedVehicle(BENCHMARK_START)), lambda: model, publish_status=seen.status,
                    publish_code=seen.code.append, log=lambda level, text: None,
                    audit_path=str(tmp_path / "audit.jsonl"), **kwargs)
    return jobs, seen


def test_the_node_flies_the_corrected_program(tmp_path):
    jobs, seen = jobs_with(tmp_path, ScriptedModel(WRONG, RIGHT), correction=CorrectionSettings(max_candidates=2))
    try:
        jobs.submit_instruction(INSTRUCTION)
        final = seen.wait_terminal(1)[0]
        assert final["state"] == "done", final
        assert final["actions"] == [[8, 0, 0, 0]]
        assert final["correction"] == {"candidates": 3, "findings": [], "agreement": 1.0}
        assert final["timings"]["candidates"] == 3
    finally:
        jobs.close()


def test_when_every_candidate_fails_the_instruction_is_rejected_with_findings(tmp_path):
    jobs, seen = jobs_with(tmp_path, ScriptedModel(WRONG, REFUSED), correction=CorrectionSettings(max_candidates=2))
    try:
        jobs.submit_instruction(INSTRUCTION)
        final = seen.wait_terminal(1)[0]
        assert final["state"] == "rejected"
        assert "none of 3 candidates" in final["detail"]
        assert "candidate 1: the instruction states 8 m" in final["detail"]
        assert "candidate 2: " in final["detail"] and "geofence" in final["detail"]
        assert seen.code == []
    finally:
        jobs.close()


def test_a_doubtful_plan_waits_for_confirmation_and_flies_once_confirmed(tmp_path):
    jobs, seen = jobs_with(tmp_path, ScriptedModel(WRONG), confirm_on_doubt=True, confirm_timeout_s=10.0)
    try:
        jobs.submit_instruction(json.dumps({"id": "c1", "text": INSTRUCTION}))
        deadline = time.monotonic() + 5
        while not any(s["state"] == "awaiting_confirmation" for s in seen.statuses) and time.monotonic() < deadline:
            time.sleep(0.01)
        waiting = [s for s in seen.statuses if s["state"] == "awaiting_confirmation"][0]
        assert waiting["plan"]["actions"] == [[6, 0, 0, 0]] and "8 m" in waiting["detail"]
        assert seen.code == []
        jobs.confirm("someone-else")
        time.sleep(0.2)
        assert not seen.terminal()
        jobs.confirm("c1")
        final = seen.wait_terminal(1)[0]
        assert final["state"] == "done" and final["actions"] == [[6, 0, 0, 0]]
    finally:
        jobs.close()


def test_an_unconfirmed_plan_is_rejected_at_the_timeout(tmp_path):
    jobs, seen = jobs_with(tmp_path, ScriptedModel(WRONG), confirm_on_doubt=True, confirm_timeout_s=0.3)
    try:
        jobs.submit_instruction(INSTRUCTION)
        final = seen.wait_terminal(1)[0]
        assert final["state"] == "rejected" and "not confirmed within 0.3 s" in final["detail"]
        assert seen.code == []
    finally:
        jobs.close()


@pytest.fixture
def confirming_graph(tmp_path):
    graph = LocalGraph({"audit_log": "", "safety.confirm_on_doubt": True, "safety.confirm_timeout_s": 20.0},
                       model=ScriptedModel(WRONG))
    yield graph
    graph.close()


def test_confirmation_arrives_over_the_confirm_topic(confirming_graph):
    graph = confirming_graph
    confirm = graph.client.create_publisher(String, "roslm/confirm", 10)
    graph.spin_until(lambda: confirm.get_subscription_count() > 0, 5.0)
    graph.instructions.publish(String(data=json.dumps({"id": "ros-1", "text": INSTRUCTION})))
    assert graph.spin_until(lambda: "awaiting_confirmation" in graph.states_of("ros-1"), 10.0)
    confirm.publish(String(data="ros-1"))
    final = graph.wait_terminal(1, 20.0)[0]
    assert final["state"] == "done"
    assert graph.states_of("ros-1") == ["received", "generating", "awaiting_confirmation", "executing", "done"]
