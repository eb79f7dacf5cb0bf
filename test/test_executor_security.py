"""Escape attempts against the restricted executor. Every one must be refused. Add new ones here."""
import pytest

from ro_slm_ros.executor import ExecutionLimits, Interpreter, ProgramError, ProgramRejected, parse_program
from ro_slm_ros.vehicles.kinematic import SimulatedVehicle

STATICALLY_REJECTED = [
    "import os",
    "import math as m",
    "from math import sqrt",
    "import math, os",
    "__import__('os')",
    "exec('aw.land()')",
    "eval('1')",
    "open('/etc/passwd')",
    "getattr(aw, 'land')()",
    "globals()",
    "aw.__class__",
    "aw.__dict__",
    "aw._vehicle",
    "math.__loader__",
    "(1).__class__.__bases__",
    "[].append(1)",
    "'abc'.format()",
    "aw.land.__self__",
    "x = aw.land",
    "while True:\n    pass",
    "def f():\n    pass",
    "class A:\n    pass",
    "f = lambda: 1",
    "{x for x in [1]}",
    "{x: 1 for x in [1]}",
    "y = (x for x in [1])",
    "y = [1 for aw in [1, 2]]",
    "p = [0]\ny = [1 for p[0] in [1, 2]]",
    "y = [x for x in [1] if (z := x)]",
    "{1: 2}",
    "with open('x') as f:\n    pass",
    "try:\n    aw.land()\nexcept Exception:\n    pass",
    "raise SystemExit",
    "del x",
    "global x",
    "async def f():\n    pass",
    "_secret = 1",
    "x = _secret",
    "aw = 1",
    "math = 1",
    "range = 1",
    "for i in aw.get_drone_position():\n    pass",
    "for aw in [1, 2]:\n    pass",
    "for p[0] in [1, 2]:\n    pass",
    "for i in range(3):\n    pass\nelse:\n    pass",
    "aw.fly_to(point=[0, 0, -10])",
    "aw.fly_to(*[[0, 0, -10]])",
    "aw.fly_to()",
    "aw.set_yaw(1, 2)",
    "aw.shoot()",
    "math.pi()",
    "print(f'{aw.get_yaw():>1000000}')",
    "x = b'bytes'",
    "x = 1j",
    "x = ...",
    "assert False",
    "x = y = None\nx[0:1]",
]


@pytest.mark.parametrize("source", STATICALLY_REJECTED)
def test_refused_before_running(source):
    with pytest.raises(ProgramRejected) as refused:
        parse_program(source)
    assert "line" in str(refused.value) or "empty" in str(refused.value)


RUNTIME_REFUSED = [
    ("x = 9 ** 9 ** 9", "exponent or base too large"),
    ("x = 10.0 ** 60 * 10.0 ** 60", "out of range"),
    ("x = [1] * 10", "expected a number"),
    ("x = 'a' + 'b'", "expected a number"),
    ("for i in range(10 ** 6):\n    pass", "exceeds"),
    ("x = max(range(10 ** 8))", "exceeds"),
    ("for i in range(1000):\n    for j in range(1000):\n        x = 1", "statements"),
    ("for i in range(300):\n    aw.set_yaw(i)", "skill calls"),
    ("x = undefined_name", "not defined"),
    ("x = math.pi", "before 'import math'"),
    ("aw.fly_to([0, 0])", "expects a list [x, y, z]"),
    ("aw.fly_to([0, 0, 'up'])", "expected a number"),
    ("aw.set_yaw(float('nan'))", "expected a number"),
    ("import math\naw.set_yaw(math.inf)", "not allowed"),
    ("x = [1, 2]\nx[5] = 1", "out of range"),
    ("break", "outside a loop"),
    ("y = [x for x in 5]", "must iterate over a list"),
    ("y = [x for x in aw.takeoff()]", "must iterate over a list"),
    ("y = [0, 0]\nfor i in range(40):\n    y = [a for a in y for b in [0, 0]]", "statements"),
    ("y = reversed(5)", "one list or tuple"),
    ("y = [x for x in [1, 2]]\nz = x", "not defined"),
]


@pytest.mark.parametrize("source, reason", RUNTIME_REFUSED)
def test_refused_while_running(source, reason):
    try:
        tree = parse_program(source)
    except ProgramRejected as refused:
        assert reason in str(refused)
        return
    with pytest.raises(ProgramError) as refused:
        Interpreter(SimulatedVehicle(), ExecutionLimits()).run(tree)
    assert reason in str(refused.value)


def test_error_messages_give_line_and_column():
    with pytest.raises(ProgramRejected) as refused:
        parse_program("aw.takeoff()\nx = 1\n  \nimport os\n")
    assert str(refused.value).startswith("line 4, col 0:")


def test_compute_time_is_bounded():
    tree = parse_program("for i in range(1000):\n    for j in range(1000):\n        x = i * j")
    with pytest.raises(ProgramError, match="longer than"):
        Interpreter(SimulatedVehicle(), ExecutionLimits(max_statements=10**9, max_wall_time_s=0.05)).run(tree)
