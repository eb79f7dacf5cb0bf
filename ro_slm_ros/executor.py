"""Restricted executor for model-written programs.

Programs are parsed with ``ast`` and checked against a whitelist: any node type without an entry in
``_ALLOWED_NODES`` is rejected, so new Python syntax is never trusted by accident. Accepted programs
are then *interpreted* node by node (never ``exec``), which lets every statement, loop trip, skill
call and second of compute be counted and bounded.

Nothing a program can write runs unbounded inside one Python call: every expression node counts as
an operation (and the compute time is checked every few hundred), operations that walk containers
(comparison, printing, formatting, min/max) first measure what they would walk, strings and the
printed output are capped, constants are bounded when parsed, and nesting is bounded so that
neither parsing nor interpretation can exhaust the stack.
"""
from __future__ import annotations

import ast
import math
import re
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable

from .contract import API, SkillApi
from .errors import ProgramAborted, SkillError


class ProgramRejected(Exception):
    """The program is not in the accepted language (static check)."""

    def __init__(self, message: str, node: ast.AST | None = None):
        self.line = getattr(node, "lineno", None)
        self.col = getattr(node, "col_offset", None)
        where = f"line {self.line}, col {self.col}: " if self.line is not None else ""
        super().__init__(where + message)


class ProgramError(Exception):
    """The program failed while running: a bad value, a limit, a skill error."""

    def __init__(self, message: str, node: ast.AST | None = None):
        self.line = getattr(node, "lineno", None)
        where = f"line {self.line}: " if self.line is not None else ""
        super().__init__(where + message)


@dataclass(frozen=True)
class ExecutionLimits:
    max_statements: int = 10_000
    max_skill_calls: int = 200
    max_loop_iterations: int = 1_000
    # Time spent interpreting, excluding the time the vehicle takes to carry out skills.
    max_wall_time_s: float = 2.0
    max_source_chars: int = 20_000
    # Expression nodes evaluated: bounds the work inside one statement (comprehension filters too).
    max_operations: int = 1_000_000

    @property
    def max_text_chars(self) -> int:
        """Longest text read at all: the program plus the markdown around it."""
        return 2 * self.max_source_chars


MATH_FUNCTIONS = frozenset({
    "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "radians", "degrees",
    "hypot", "floor", "ceil", "fabs", "copysign", "isclose", "fmod",
})
MATH_CONSTANTS = frozenset({"pi", "e", "tau"})


def _number_args(fn: Callable[..., Any]) -> Callable[..., Any]:
    def checked(*args: Any) -> Any:
        for arg in args:
            _require_number(arg)
        return fn(*args)
    return checked


BUILTINS: dict[str, Callable[..., Any]] = {
    "abs": _number_args(abs),
    "round": _number_args(round),
    "int": _number_args(int),
    "float": _number_args(float),
    "min": min,
    "max": max,
    "len": len,
    "range": range,
    "reversed": None,  # handled by the interpreter: lists and tuples only, returns a list
    "print": None,  # handled by the interpreter: output goes to ProgramRun.output
}
RESERVED_NAMES = frozenset({"aw", "math", *BUILTINS, "True", "False", "None"})

_ALLOWED_NODES: frozenset[type] = frozenset({
    ast.Module, ast.Expr, ast.Assign, ast.AugAssign, ast.For, ast.If, ast.Pass, ast.Break,
    ast.Continue, ast.Import, ast.alias,
    ast.Constant, ast.Name, ast.Load, ast.Store, ast.List, ast.Tuple, ast.Subscript,
    ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare, ast.IfExp, ast.Call, ast.Attribute,
    ast.JoinedStr, ast.FormattedValue, ast.ListComp, ast.comprehension,
    ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow,
    ast.USub, ast.UAdd, ast.Not, ast.And, ast.Or,
    ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE,
})
_FORMAT_SPEC = re.compile(r"^[<>^]?\d{0,2}(\.\d{1,2})?[fdeg%]?$")
# Possessive quantifiers: the info string after a fence is matched without backtracking, so a long
# run of spaces costs one pass, not a quadratic search.
_FENCE_INFO = re.compile(r"[ \t]*+([A-Za-z0-9_+-]*+)[ \t]*+\n")
_FENCE = "```"
_MAX_NUMBER = 1e9
MAX_NESTING = 100
MAX_COMPREHENSION_LOOPS = 4
MAX_STRING_CHARS = 1_000
MAX_OUTPUT_CHARS = 10_000
# Containers that comparison, printing, formatting or min/max may walk.
MAX_WALKED_ELEMENTS = 10_000
MAX_ROUND_DIGITS = 15
_TIME_CHECK_EVERY = 256


def _fenced_blocks(text: str) -> list[tuple[str, str]]:
    """(info, body) of each fenced block, in one linear pass; an unclosed block runs to the end."""
    blocks = []
    position = 0
    while (start := text.find(_FENCE, position)) >= 0:
        info_start = start + len(_FENCE)
        info = _FENCE_INFO.match(text, info_start)
        if info is None:
            position = info_start
            continue
        end = text.find(_FENCE, info.end())
        blocks.append((info.group(1), text[info.end():] if end < 0 else text[info.end():end]))
        if end < 0:
            break
        position = end + len(_FENCE)
    return blocks


def strip_code_fences(text: str) -> str:
    """Return the code of the first fenced block (preferring python), or the text itself."""
    blocks = _fenced_blocks(text)
    if not blocks:
        return text.strip()
    for lang, body in blocks:
        if lang.lower() in ("python", "py", "python3"):
            return body.strip()
    return blocks[0][1].strip()


def _name_node_error(name: str) -> str | None:
    if name.startswith("_"):
        return f"name '{name}' is not allowed (leading underscore)"
    return None


def _check_node(node: ast.AST, api: SkillApi) -> None:
    if type(node) not in _ALLOWED_NODES:
        raise ProgramRejected(f"{type(node).__name__} is not allowed", node)
    if isinstance(node, ast.Import):
        if [a.name for a in node.names] != ["math"] or node.names[0].asname:
            raise ProgramRejected("only 'import math' is allowed", node)
    elif isinstance(node, ast.Name):
        problem = _name_node_error(node.id)
        if problem:
            raise ProgramRejected(problem, node)
        if isinstance(node.ctx, ast.Store) and (node.id in RESERVED_NAMES or node.id == api.object_name):
            raise ProgramRejected(f"cannot assign to '{node.id}'", node)
    elif isinstance(node, ast.Attribute):
        _check_attribute(node, api)
    elif isinstance(node, ast.Call):
        _check_call(node, api)
    elif isinstance(node, ast.Constant):
        value = node.value
        if not isinstance(value, (int, float, str, bool, type(None))):
            raise ProgramRejected(f"constant of type {type(value).__name__} is not allowed", node)
        if _out_of_range(value):
            raise ProgramRejected(f"number out of range (|x| > {_MAX_NUMBER:g})", node)
        if isinstance(value, str):
            if len(value) > MAX_STRING_CHARS:
                raise ProgramRejected(f"string constant longer than {MAX_STRING_CHARS} characters", node)
            try:
                value.encode("utf-8")
            except UnicodeEncodeError:
                raise ProgramRejected("string constant is not valid Unicode (lone surrogate)", node) from None
    elif isinstance(node, ast.For):
        if node.orelse:
            raise ProgramRejected("for/else is not allowed", node)
        over_range = (isinstance(node.iter, ast.Call) and isinstance(node.iter.func, ast.Name)
                      and node.iter.func.id == "range")
        if not (over_range or isinstance(node.iter, (ast.List, ast.Tuple))):
            raise ProgramRejected("for loops must iterate over range(...) or a literal list", node.iter)
        _check_loop_variable(node.target, "a for loop")
    elif isinstance(node, ast.ListComp):
        if len(node.generators) > MAX_COMPREHENSION_LOOPS:
            raise ProgramRejected(f"a comprehension may have at most {MAX_COMPREHENSION_LOOPS} 'for' clauses", node)
    elif isinstance(node, ast.comprehension):
        _check_loop_variable(node.target, "a comprehension")
    elif isinstance(node, (ast.Assign, ast.AugAssign)):
        targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        for target in targets:
            _check_target(target)
    elif isinstance(node, ast.FormattedValue):
        spec = node.format_spec
        if spec is not None and not (
                isinstance(spec, ast.JoinedStr) and len(spec.values) == 1
                and isinstance(spec.values[0], ast.Constant)
                and _FORMAT_SPEC.match(str(spec.values[0].value))):
            raise ProgramRejected("only simple format specs such as ':.2f' are allowed", node)


def _check_loop_variable(target: ast.AST, loop: str) -> None:
    if not (isinstance(target, ast.Name) or (
            isinstance(target, ast.Tuple) and all(isinstance(e, ast.Name) for e in target.elts))):
        raise ProgramRejected(f"{loop} variable must be a name or a tuple of names", target)


def _check_target(target: ast.AST) -> None:
    if isinstance(target, ast.Name):
        return
    if isinstance(target, (ast.Tuple, ast.List)):
        for element in target.elts:
            if not isinstance(element, ast.Name):
                raise ProgramRejected("unpacking targets must be plain names", element)
        return
    if isinstance(target, ast.Subscript) and isinstance(target.value, ast.Name):
        return
    raise ProgramRejected(f"cannot assign to {type(target).__name__}", target)


def _check_attribute(node: ast.Attribute, api: SkillApi) -> None:
    if not isinstance(node.value, ast.Name) or node.value.id not in (api.object_name, "math"):
        raise ProgramRejected(f"attribute access is only allowed on '{api.object_name}' and 'math'", node)
    owner, attr = node.value.id, node.attr
    if owner == api.object_name and attr not in api.skills:
        raise ProgramRejected(f"{owner}.{attr} is not a skill; skills are: {', '.join(api.skills)}", node)
    if owner == "math" and attr not in MATH_FUNCTIONS | MATH_CONSTANTS:
        raise ProgramRejected(f"math.{attr} is not allowed", node)


def _check_call(node: ast.Call, api: SkillApi) -> None:
    if node.keywords:
        raise ProgramRejected("keyword arguments are not allowed", node)
    if any(isinstance(arg, ast.Starred) for arg in node.args):
        raise ProgramRejected("starred arguments are not allowed", node)
    func = node.func
    if isinstance(func, ast.Name):
        if func.id not in BUILTINS:
            raise ProgramRejected(f"call to '{func.id}' is not allowed", node)
        return
    if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name):
        if func.value.id == api.object_name:
            skill = api.skills.get(func.attr)
            if skill and len(node.args) != len(skill.params):
                raise ProgramRejected(
                    f"{skill.signature} takes {len(skill.params)} argument(s), got {len(node.args)}", node)
            return
        if func.value.id == "math":
            if func.attr in MATH_CONSTANTS:
                raise ProgramRejected(f"math.{func.attr} is not callable", node)
            return
    raise ProgramRejected(f"only {api.object_name}.*, math.* and whitelisted builtins can be called", node)


def _check_nesting(tree: ast.AST) -> None:
    """Reject trees nested deeper than MAX_NESTING (checked without recursion)."""
    stack = [(tree, 0)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_NESTING:
            raise ProgramRejected(f"expression or block nested deeper than {MAX_NESTING} levels", node)
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))


def parse_program(source: str, limits: ExecutionLimits = ExecutionLimits(), api: SkillApi = API) -> ast.Module:
    """Parse and whitelist-check a program against ``api`` (markdown fences are stripped first)."""
    if len(source) > limits.max_text_chars:
        raise ProgramRejected(f"program text is longer than {limits.max_text_chars} characters")
    code = strip_code_fences(source)
    if len(code) > limits.max_source_chars:
        raise ProgramRejected(f"program is longer than {limits.max_source_chars} characters")
    if not code:
        raise ProgramRejected("program is empty")
    try:
        tree = ast.parse(code, mode="exec")
    except SyntaxError as err:
        raise ProgramRejected(f"line {err.lineno}, col {err.offset}: syntax error: {err.msg}") from None
    except UnicodeError:
        raise ProgramRejected("program text is not valid Unicode (lone surrogate)") from None
    except (ValueError, RecursionError, MemoryError) as err:
        raise ProgramRejected(f"program cannot be parsed: {type(err).__name__}: {err}") from None
    _check_nesting(tree)
    called = {id(node.func) for node in ast.walk(tree) if isinstance(node, ast.Call)}
    for node in ast.walk(tree):
        _check_node(node, api)
        if isinstance(node, ast.Attribute) and id(node) not in called and node.attr not in MATH_CONSTANTS:
            raise ProgramRejected(f"{node.value.id}.{node.attr} can only be called", node)
    return tree


def _require_number(value: Any, node: ast.AST | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ProgramError(f"expected a number, got {type(value).__name__}", node)
    if not math.isfinite(value):
        raise ProgramError("number is not finite", node)
    return value


def _out_of_range(value: Any) -> bool:
    """A number (not a bool) that is not finite or beyond |x| <= _MAX_NUMBER."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and not (
        math.isfinite(value) and abs(value) <= _MAX_NUMBER)


def _bounded(value: Any, node: ast.AST) -> Any:
    if _out_of_range(value):
        raise ProgramError(f"number out of range (|x| > {_MAX_NUMBER:g})", node)
    return value


def _walk_size(value: Any, limit: int, node: ast.AST) -> int:
    """Elements that walking ``value`` visits, or ProgramError past ``limit`` (cycles included)."""
    visited = 0
    stack = [value]
    while stack:
        item = stack.pop()
        visited += 1
        if visited > limit:
            raise ProgramError(f"value too large to walk (more than {limit} elements)", node)
        if isinstance(item, (list, tuple)):
            stack.extend(item)
        elif isinstance(item, str):
            visited += len(item) // 64
    return visited


class _Break(Exception):
    pass


class _Continue(Exception):
    pass


BINARY_OPERATIONS = {
    ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b, ast.FloorDiv: lambda a, b: a // b, ast.Mod: lambda a, b: a % b,
    ast.Pow: lambda a, b: a ** b,
}
COMPARISONS = {
    ast.Eq: lambda a, b: a == b, ast.NotEq: lambda a, b: a != b, ast.Lt: lambda a, b: a < b,
    ast.LtE: lambda a, b: a <= b, ast.Gt: lambda a, b: a > b, ast.GtE: lambda a, b: a >= b,
}


@dataclass
class ProgramRun:
    statements: int = 0
    skill_calls: int = 0
    compute_time_s: float = 0.0
    output: list[str] | None = None


class Interpreter:
    """Runs a whitelisted program against a skill target (any object with ``api``'s methods)."""

    def __init__(self, target: Any, limits: ExecutionLimits = ExecutionLimits(),
                 cancel: threading.Event | None = None,
                 after_statement: Callable[[ast.stmt], None] | None = None, api: SkillApi = API):
        self._target = target
        self._api = api
        self._after_statement = after_statement
        self._limits = limits
        self._cancel = cancel
        self._vars: dict[str, Any] = {}
        self._math_imported = False
        self._run = ProgramRun(output=[])
        self._output_chars = 0
        self._operations = 0
        self._started = 0.0
        self._skill_time = 0.0

    def run(self, tree: ast.Module) -> ProgramRun:
        self._started = time.monotonic()
        try:
            self._block(tree.body)
        except (_Break, _Continue):
            raise ProgramError("break/continue outside a loop") from None
        self._run.compute_time_s = time.monotonic() - self._started - self._skill_time
        return self._run

    # statements
    def _block(self, body: list[ast.stmt]) -> None:
        for stmt in body:
            self._tick(stmt)
            self._statement(stmt)
            if self._after_statement is not None and not isinstance(stmt, (ast.For, ast.If)):
                self._after_statement(stmt)

    def _tick(self, node: ast.AST) -> None:
        if self._cancel is not None and self._cancel.is_set():
            raise ProgramAborted("aborted")
        self._run.statements += 1
        if self._run.statements > self._limits.max_statements:
            raise ProgramError(f"more than {self._limits.max_statements} statements executed", node)
        self._check_time(node)

    def _check_time(self, node: ast.AST) -> None:
        compute = time.monotonic() - self._started - self._skill_time
        if compute > self._limits.max_wall_time_s:
            raise ProgramError(f"program ran longer than {self._limits.max_wall_time_s:g} s", node)

    def _spend(self, operations: int, node: ast.AST) -> None:
        self._operations += operations
        if self._operations > self._limits.max_operations:
            raise ProgramError(f"more than {self._limits.max_operations} operations", node)

    def _operation(self, node: ast.AST) -> None:
        self._spend(1, node)
        if self._operations % _TIME_CHECK_EVERY == 0:
            if self._cancel is not None and self._cancel.is_set():
                raise ProgramAborted("aborted")
            self._check_time(node)

    def _statement(self, stmt: ast.stmt) -> None:
        if isinstance(stmt, ast.Expr):
            self._eval(stmt.value)
        elif isinstance(stmt, ast.Assign):
            value = self._eval(stmt.value)
            for target in stmt.targets:
                self._assign(target, value)
        elif isinstance(stmt, ast.AugAssign):
            self._augmented_assign(stmt)
        elif isinstance(stmt, ast.For):
            self._for(stmt)
        elif isinstance(stmt, ast.If):
            self._block(stmt.body if self._truth(self._eval(stmt.test)) else stmt.orelse)
        elif isinstance(stmt, ast.Import):
            self._math_imported = True
        elif isinstance(stmt, ast.Break):
            raise _Break()
        elif isinstance(stmt, ast.Continue):
            raise _Continue()
        # ast.Pass: nothing to do

    def _for(self, stmt: ast.For) -> None:
        for value in self._eval(stmt.iter):
            self._assign(stmt.target, value)
            try:
                self._block(stmt.body)
            except _Break:
                break
            except _Continue:
                continue

    def _augmented_assign(self, stmt: ast.AugAssign) -> None:
        """``t op= v``: the container and the index of ``L[i] += v`` are evaluated once, as in Python."""
        target = stmt.target
        if isinstance(target, ast.Name):
            current = self._name(target)
            self._vars[target.id] = self._binary(stmt.op, current, self._eval(stmt.value), stmt)
            return
        container = self._eval(target.value)
        if not isinstance(container, list):
            raise ProgramError("only list items can be assigned", target)
        index = self._index(container, self._eval(target.slice), target)
        current = container[index]
        result = self._binary(stmt.op, current, self._eval(stmt.value), stmt)
        container[index] = result

    def _assign(self, target: ast.AST, value: Any) -> None:
        if isinstance(target, ast.Name):
            self._vars[target.id] = value
        elif isinstance(target, (ast.Tuple, ast.List)):
            if not isinstance(value, (list, tuple)) or len(value) != len(target.elts):
                raise ProgramError(f"cannot unpack into {len(target.elts)} names", target)
            for element, item in zip(target.elts, value):
                self._vars[element.id] = item
        else:
            container = self._eval(target.value)
            if not isinstance(container, list):
                raise ProgramError("only list items can be assigned", target)
            container[self._index(container, self._eval(target.slice), target)] = value

    # expressions
    def _eval(self, node: ast.expr) -> Any:
        self._operation(node)
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            return self._name(node)
        if isinstance(node, ast.BinOp):
            return self._binary(node.op, self._eval(node.left), self._eval(node.right), node)
        if isinstance(node, ast.UnaryOp):
            operand = self._eval(node.operand)
            if isinstance(node.op, ast.Not):
                return not self._truth(operand)
            number = _require_number(operand, node)
            return -number if isinstance(node.op, ast.USub) else +number
        if isinstance(node, ast.BoolOp):
            result = None
            for value_node in node.values:
                result = self._eval(value_node)
                if isinstance(node.op, ast.And) != self._truth(result):
                    return result
            return result
        if isinstance(node, ast.Compare):
            left = self._eval(node.left)
            for op, right_node in zip(node.ops, node.comparators):
                right = self._eval(right_node)
                self._walked(left, node)
                self._walked(right, node)
                try:
                    if not COMPARISONS[type(op)](left, right):
                        return False
                except (TypeError, RecursionError) as err:
                    raise ProgramError(str(err), node) from None
                left = right
            return True
        if isinstance(node, ast.IfExp):
            return self._eval(node.body if self._truth(self._eval(node.test)) else node.orelse)
        if isinstance(node, (ast.List, ast.Tuple)):
            items = [self._eval(element) for element in node.elts]
            return items if isinstance(node, ast.List) else tuple(items)
        if isinstance(node, ast.Subscript):
            container = self._eval(node.value)
            if not isinstance(container, (list, tuple)):
                raise ProgramError("only lists can be indexed", node)
            return container[self._index(container, self._eval(node.slice), node)]
        if isinstance(node, ast.Attribute):
            return self._math_constant(node)
        if isinstance(node, ast.Call):
            return self._call(node)
        if isinstance(node, ast.ListComp):
            return self._list_comprehension(node)
        if isinstance(node, ast.JoinedStr):
            return self._capped("".join(self._format(part) for part in node.values), node)
        raise ProgramError(f"{type(node).__name__} cannot be evaluated", node)

    def _list_comprehension(self, node: ast.ListComp) -> list:
        """Each produced item counts as a statement; the loop variables do not outlive the expression."""
        outer = dict(self._vars)
        items: list = []

        def produce(generators: list[ast.comprehension]) -> None:
            if not generators:
                self._tick(node)
                items.append(self._eval(node.elt))
                return
            generator, rest = generators[0], generators[1:]
            iterable = self._eval(generator.iter)
            if not isinstance(iterable, (list, tuple, range)):
                raise ProgramError("a comprehension must iterate over a list, a tuple or range(...)", generator.iter)
            for item in iterable:
                self._assign(generator.target, item)
                if all(self._truth(self._eval(condition)) for condition in generator.ifs):
                    produce(rest)

        try:
            produce(node.generators)
        finally:
            self._vars = outer
        return items

    def _walked(self, value: Any, node: ast.AST) -> None:
        """Count the elements that a comparison, print or format of ``value`` walks."""
        if isinstance(value, (list, tuple)):
            self._spend(_walk_size(value, MAX_WALKED_ELEMENTS, node), node)

    @staticmethod
    def _capped(text: str, node: ast.AST) -> str:
        if len(text) > MAX_STRING_CHARS:
            raise ProgramError(f"string longer than {MAX_STRING_CHARS} characters", node)
        return text

    def _format(self, part: ast.expr) -> str:
        if isinstance(part, ast.Constant):
            return str(part.value)
        value = self._eval(part.value)
        self._walked(value, part)
        if part.format_spec is None:
            return str(value)
        try:
            return format(value, part.format_spec.values[0].value)
        except (TypeError, ValueError) as err:
            raise ProgramError(str(err), part) from None

    def _name(self, node: ast.Name) -> Any:
        if node.id in self._vars:
            return self._vars[node.id]
        if node.id == "math" and not self._math_imported:
            raise ProgramError("math is used before 'import math'", node)
        if node.id in BUILTINS or node.id in (self._api.object_name, "math"):
            raise ProgramError(f"'{node.id}' can only be called", node)
        raise ProgramError(f"name '{node.id}' is not defined", node)

    def _math_constant(self, node: ast.Attribute) -> float:
        if node.value.id != "math" or node.attr not in MATH_CONSTANTS:
            raise ProgramError(f"{node.value.id}.{node.attr} must be called", node)
        if not self._math_imported:
            raise ProgramError("math is used before 'import math'", node)
        return getattr(math, node.attr)

    @staticmethod
    def _truth(value: Any) -> bool:
        return bool(value)

    @staticmethod
    def _index(container: list | tuple, index: Any, node: ast.AST) -> int:
        if isinstance(index, bool) or not isinstance(index, int):
            raise ProgramError("list indices must be integers", node)
        if not -len(container) <= index < len(container):
            raise ProgramError(f"index {index} out of range", node)
        return index

    def _binary(self, op: ast.operator, left: Any, right: Any, node: ast.AST) -> Any:
        _require_number(left, node)
        _require_number(right, node)
        if isinstance(op, ast.Pow) and (abs(right) > 64 or abs(left) > 1e6):
            raise ProgramError("exponent or base too large", node)
        try:
            return _bounded(BINARY_OPERATIONS[type(op)](left, right), node)
        except ZeroDivisionError:
            raise ProgramError("division by zero", node) from None
        except (OverflowError, ValueError, TypeError) as err:
            raise ProgramError(str(err), node) from None

    def _call(self, node: ast.Call) -> Any:
        func = node.func
        args = [self._eval(arg) for arg in node.args]
        if isinstance(func, ast.Name):
            return self._builtin(func.id, args, node)
        if func.value.id == "math":
            if not self._math_imported:
                raise ProgramError("math is used before 'import math'", node)
            try:
                return _bounded(getattr(math, func.attr)(*(_require_number(a, node) for a in args)), node)
            except (TypeError, ValueError, OverflowError) as err:
                raise ProgramError(f"math.{func.attr}: {err}", node) from None
        return self._skill(func.attr, args, node)

    def _builtin(self, name: str, args: list[Any], node: ast.Call) -> Any:
        for arg in args:
            self._walked(arg, node)
        if name == "print":
            line = " ".join(str(a) for a in args)
            self._output_chars += len(line) + 1
            if self._output_chars > MAX_OUTPUT_CHARS:
                raise ProgramError(f"program printed more than {MAX_OUTPUT_CHARS} characters", node)
            self._run.output.append(line)
            return None
        if name == "round" and len(args) == 2 and not (
                isinstance(args[1], int) and not isinstance(args[1], bool) and abs(args[1]) <= MAX_ROUND_DIGITS):
            raise ProgramError(f"round() takes at most {MAX_ROUND_DIGITS} digits", node)
        if name == "reversed":
            if len(args) != 1 or not isinstance(args[0], (list, tuple)):
                raise ProgramError("reversed() takes one list or tuple", node)
            return list(reversed(args[0]))
        if name == "range":
            if not 1 <= len(args) <= 3 or any(isinstance(a, bool) or not isinstance(a, int) for a in args):
                raise ProgramError("range() takes 1 to 3 integers", node)
            if args[-1] == 0 and len(args) == 3:
                raise ProgramError("range() step must not be zero", node)
            trips = range(*args)
            if len(trips) > self._limits.max_loop_iterations:
                raise ProgramError(f"range of {len(trips)} exceeds {self._limits.max_loop_iterations}", node)
            return trips
        try:
            return _bounded(BUILTINS[name](*args), node)
        except ProgramError:
            raise
        except (TypeError, ValueError, OverflowError, RecursionError) as err:
            raise ProgramError(f"{name}(): {err}", node) from None

    def _skill(self, name: str, args: list[Any], node: ast.Call) -> Any:
        skill = self._api.skills[name]
        checked = [self._skill_arg(param.kind, value, skill.signature, node)
                   for param, value in zip(skill.params, args)]
        self._run.skill_calls += 1
        if self._run.skill_calls > self._limits.max_skill_calls:
            raise ProgramError(f"more than {self._limits.max_skill_calls} skill calls", node)
        started = time.monotonic()
        try:
            return getattr(self._target, name)(*checked)
        except SkillError as err:
            raise ProgramError(f"{skill.signature}: {err}", node) from None
        finally:
            self._skill_time += time.monotonic() - started

    @staticmethod
    def _skill_arg(kind: str, value: Any, signature: str, node: ast.AST) -> Any:
        if kind == "number":
            return float(_require_number(value, node))
        if not isinstance(value, (list, tuple)) or len(value) != 3:
            raise ProgramError(f"{signature} expects a list [x, y, z]", node)
        return [float(_require_number(v, node)) for v in value]
