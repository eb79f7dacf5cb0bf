"""Property-based fuzzing of the two inputs an operator controls: program text and instruction JSON.

Properties: pre-flight either returns a plan or raises ``Rejected`` (never anything else, never
unbounded time), and every instruction message gets exactly one terminal status. Example counts are
fixed so that CI time is bounded; derandomized so that a failure reproduces.
"""
import json
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ro_slm_ros.contract import SKILLS
from ro_slm_ros.executor import ExecutionLimits
from ro_slm_ros.jobs import TERMINAL_STATES, JobQueue
from ro_slm_ros.mission import MissionRunner, Rejected
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle

FUZZ = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
LIMITS = ExecutionLimits(max_wall_time_s=0.5)
# The interpreter checks time every few hundred operations; 2x the budget is the bound it must keep.
MAX_PREFLIGHT_S = 2 * LIMITS.max_wall_time_s + 0.5

names = st.sampled_from(["x", "y", "L", "i", "aw", "math", "print", "range", "_x", "__class__"])
numbers = st.one_of(st.integers(-10**12, 10**12), st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0, 1, 90, 1e9, 1e308, -0.0]))


def expressions():
    leaves = st.one_of(numbers.map(repr), names, st.text(max_size=8).map(repr),
                       st.sampled_from(["aw.get_yaw()", "aw.get_drone_position()", "math.pi"]))
    return st.recursive(leaves, lambda inner: st.one_of(
        st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "//", "%", "**", "==", "<", "and", "or"]), inner)
        .map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(st.sampled_from(["-", "not ", "+"]), inner).map(lambda t: f"({t[0]}{t[1]})"),
        st.lists(inner, max_size=4).map(lambda items: f"[{', '.join(items)}]"),
        st.tuples(inner, inner).map(lambda t: f"{t[0]}[{t[1]}]"),
        st.tuples(st.sampled_from(["abs", "round", "int", "float", "min", "max", "len", "range", "reversed",
                                   "print", "math.sqrt", "math.atan2", "math.fmod", "getattr", "eval"]),
                  st.lists(inner, max_size=3)).map(lambda t: f"{t[0]}({', '.join(t[1])})"),
        st.tuples(inner, inner).map(lambda t: f"[{t[0]} for x in range(3) if {t[1]}]"),
        st.tuples(inner).map(lambda t: f"f'{{{t[0]}}}'"),
    ), max_leaves=12)


def statements():
    expression = expressions()
    skill = st.tuples(st.sampled_from(sorted(SKILLS)), st.lists(expression, max_size=3)).map(
        lambda t: f"aw.{t[0]}({', '.join(t[1])})")
    simple = st.one_of(
        st.tuples(names, expression).map(lambda t: f"{t[0]} = {t[1]}"),
        st.tuples(names, st.sampled_from(["+=", "-=", "*="]), expression).map(lambda t: f"{t[0]} {t[1]} {t[2]}"),
        st.tuples(expression, expression).map(lambda t: f"L[{t[0]}] = {t[1]}"),
        skill, expression, st.sampled_from(["import math", "import os", "pass", "break", "L = [0]\nL[0] = L"]),
    )
    return st.recursive(simple, lambda inner: st.one_of(
        st.tuples(expression, st.lists(inner, min_size=1, max_size=3)).map(
            lambda t: f"if {t[0]}:\n" + "\n".join("    " + line for s in t[1] for line in s.splitlines())),
        st.tuples(st.integers(-5, 2000), st.lists(inner, min_size=1, max_size=3)).map(
            lambda t: f"for i in range({t[0]}):\n" + "\n".join("    " + line for s in t[1] for line in s.splitlines())),
    ), max_leaves=8)


programs = st.one_of(st.lists(statements(), min_size=1, max_size=6).map("\n".join),
                     st.text(max_size=200))


@FUZZ
@given(programs)
def test_preflight_only_accepts_or_rejects_and_stays_within_its_time(program):
    runner = MissionRunner(SimulatedVehicle(BENCHMARK_START), limits=LIMITS)
    started = time.monotonic()
    try:
        plan = runner.preflight(program)
    except Rejected as err:
        assert str(err)
    else:
        assert plan.actions
    assert time.monotonic() - started < MAX_PREFLIGHT_S


json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=30)),
    lambda inner: st.one_of(st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=5), inner, max_size=3)),
    max_leaves=10)
messages = st.one_of(
    st.text(max_size=300),
    st.builds(lambda i, t: json.dumps({"id": i, "text": t}), json_values, st.text(max_size=100)),
    st.builds(lambda i, t: json.dumps({"id": i, "text": t}, ensure_ascii=False), st.text(max_size=70), st.text(max_size=50)),
    json_values.map(json.dumps),
)


class Sink:
    def __init__(self):
        self.statuses = []


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(messages, min_size=1, max_size=5))
def test_every_instruction_message_gets_exactly_one_terminal_status(batch):
    sink = Sink()

    class NoModel:
        def generate(self, instruction, temperature=None, seed=None):
            raise RuntimeError("no model in this test")

    jobs = JobQueue(MissionRunner(SimulatedVehicle(BENCHMARK_START)), NoModel, publish_status=sink.statuses.append,
                    publish_code=lambda code: None, log=lambda level, text: text.encode("utf-8"),
                    queue_size=len(batch))
    try:
        for message in batch:
            jobs.submit_instruction(message)
        deadline = time.monotonic() + 10
        while sum(s["state"] in TERMINAL_STATES for s in sink.statuses) < len(batch) and time.monotonic() < deadline:
            time.sleep(0.005)
    finally:
        jobs.close()
    terminal = [s for s in sink.statuses if s["state"] in TERMINAL_STATES]
    assert len(terminal) == len(batch)
    assert len({s["id"] for s in terminal}) == len(batch)
    for status in sink.statuses:
        json.dumps(status, ensure_ascii=False).encode("utf-8")


instruction_words = st.sampled_from(
    "fly turn climb m metres degrees twice three times again north east square 5 10 2.5 0 -3 . , to by "
    "then before after first finally face heading altitude 30 below horizontal half quarter one-two "
    "1111111111111111111111111111 9e999".split())


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(st.one_of(st.text(max_size=400), st.lists(instruction_words, max_size=80).map(" ".join)))
def test_the_consistency_check_reads_any_instruction_without_raising(instruction):
    from ro_slm_ros.consistency import check
    from ro_slm_ros.preflight import dry_run

    plan = dry_run("aw.fly_to([5, 0, -10])\naw.set_yaw(90)", BENCHMARK_START)
    findings = check(instruction, plan)
    assert all(finding.message for finding in findings)
