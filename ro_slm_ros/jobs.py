"""The job lifecycle behind ``roslm_node``: validation, queue, worker, states, abort and audit.

A job is one message from ``roslm/instruction`` or ``roslm/program``. Its states run
received -> [generating] -> [awaiting_confirmation] -> executing -> done | failed | aborted, or end
in rejected. An instruction's program is chosen by ``correction.choose`` (self-correction when
``CorrectionSettings.max_candidates`` > 0 and the profile has a consistency check: the drone's
``consistency.check``, the rover's ``rover_consistency.check``); a doubtful choice waits for
``confirm(id)`` when ``confirm_on_doubt`` is set. Every message
handed to ``submit_*`` reaches exactly one terminal state and leaves one audit record, whatever it
contains. ``JobQueue`` knows nothing of ROS: the node passes it a status publisher, a code
publisher and a logger, and adapts its topics to ``submit_instruction``, ``submit_program`` and
``abort``.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import queue
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .correction import Candidate, Choice, CorrectionSettings, choose
from .mission import MissionRunner, Rejected
from .model import CodeModel
from .rehearsal import Plan

TERMINAL_STATES = ("rejected", "done", "failed", "aborted")
MAX_INSTRUCTION_CHARS = 2000
# JSON around an instruction (its id, escapes) may at most double it; anything longer is refused unread.
MAX_INSTRUCTION_MESSAGE_CHARS = 2 * MAX_INSTRUCTION_CHARS + 256
MAX_ID_CHARS = 64
# Ids stay reserved this long (in jobs) after they were used, so a duplicate is refused.
RECENT_IDS = 10_000
# Longer text is kept in statuses and the audit log as a prefix with its length and SHA-256.
MAX_ECHO_CHARS = 2000
ALLOWED_CONTROL_CHARACTERS = frozenset("\n\t\r")


@dataclass
class Job:
    id: str
    source: str  # "instruction" or "program"
    text: str
    abort_epoch: int = 0
    received_at: float = field(default_factory=time.monotonic)
    cancelled: threading.Event = field(default_factory=threading.Event)
    confirmed: threading.Event = field(default_factory=threading.Event)
    awaiting_confirmation: bool = False
    timings: dict[str, float] = field(default_factory=dict)
    record: dict[str, Any] = field(default_factory=dict)


def bounded(text: str) -> str | dict[str, Any]:
    """``text`` itself, or for long text a prefix with the full length and hash."""
    if len(text) <= MAX_ECHO_CHARS:
        return text
    digest = hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()
    return {"prefix": text[:MAX_ECHO_CHARS], "chars": len(text), "sha256": digest}


def printable(text: str) -> str:
    """``text`` safe for any logger or UTF-8 sink: lone surrogates become escapes."""
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


def text_problem(text: str, what: str) -> str | None:
    if not text.strip():
        return f"empty {what}"
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as err:
        return f"{what} is not valid UTF-8 (lone surrogate at character {err.start})"
    for index, char in enumerate(text):
        if (char < " " or char == "\x7f") and char not in ALLOWED_CONTROL_CHARACTERS:
            return f"{what} contains the control character U+{ord(char):04X} at character {index}"
    return None


class AuditLog:
    def __init__(self, path: str):
        self._path = Path(path).expanduser() if path else None
        self._lock = threading.Lock()
        if self._path is not None:
            self._path.parent.mkdir(parents=True, exist_ok=True)

    def write(self, entry: dict[str, Any]) -> None:
        if self._path is None:
            return
        with self._lock, self._path.open("a") as log:
            log.write(json.dumps(entry) + "\n")


class JobQueue:
    """Runs jobs one at a time on a worker thread; ``submit_*`` and ``abort`` never block."""

    def __init__(self, runner: MissionRunner, load_model: Callable[[], CodeModel], *,
                 publish_status: Callable[[dict[str, Any]], None], publish_code: Callable[[str], None],
                 log: Callable[[str, str], None], queue_size: int = 4, audit_path: str = "",
                 readiness: Callable[[], str | None] = lambda: None,
                 correction: CorrectionSettings = CorrectionSettings(), confirm_on_doubt: bool = False,
                 min_agreement: float = 0.5, confirm_timeout_s: float = 30.0):
        self._runner = runner
        self._load_model = load_model
        self._publish_status = publish_status
        self._publish_code = publish_code
        self._log = log
        self._readiness = readiness
        self._correction = correction
        self._confirm_on_doubt = confirm_on_doubt
        self._min_agreement = min_agreement
        self._confirm_timeout_s = confirm_timeout_s
        self._audit = AuditLog(audit_path)
        self._model: CodeModel | None = None
        self._model_error: str | None = None
        self._queue: queue.Queue[Job | None] = queue.Queue(maxsize=queue_size)
        self._lock = threading.Lock()
        self._numbers = itertools.count(1)
        self._recent_ids: OrderedDict[str, None] = OrderedDict()
        self._abort_epoch = 0
        self._current: Job | None = None
        self._worker = threading.Thread(target=self._work, name="roslm_worker", daemon=True)
        self._worker.start()

    # submission (any thread)
    def submit_instruction(self, data: str) -> None:
        """Plain text, or JSON ``{"id": ..., "text": ...}``."""
        if len(data) > MAX_INSTRUCTION_MESSAGE_CHARS:
            job = self._new_job(None, "instruction", data)
            self._finish(job, "rejected", f"instruction message of {len(data)} characters exceeds "
                                          f"{MAX_INSTRUCTION_MESSAGE_CHARS}")
            return
        given_id, text = self._split_id(data)
        id_problem = self._claim_id(given_id) if given_id is not None else None
        job = self._new_job(None if id_problem or given_id is None else str(given_id), "instruction", text)
        if id_problem:
            self._finish(job, "rejected", id_problem)
            return
        problem = text_problem(text, "instruction")
        if problem is None and len(text) > MAX_INSTRUCTION_CHARS:
            problem = f"instruction longer than {MAX_INSTRUCTION_CHARS} characters"
        self._enqueue(job, problem)

    def submit_program(self, data: str) -> None:
        job = self._new_job(None, "program", data)
        limit = self._runner.limits.max_text_chars
        problem = (f"program of {len(data)} characters exceeds {limit}" if len(data) > limit
                   else text_problem(data, "program"))
        self._enqueue(job, problem)

    @staticmethod
    def _split_id(data: str) -> tuple[Any, str]:
        try:
            document = json.loads(data)
        except (ValueError, RecursionError):
            return None, data
        if isinstance(document, dict) and isinstance(document.get("text"), str):
            return document.get("id"), document["text"]
        return None, data

    def _claim_id(self, given: Any) -> str | None:
        """Reserve ``given`` as a job id; why it cannot be one, or None once it is reserved."""
        if isinstance(given, bool) or not isinstance(given, (str, int)):
            return f"invalid id: must be a string or an integer, got {type(given).__name__}"
        job_id = str(given)
        shown = ascii(job_id[:MAX_ID_CHARS])
        if not 1 <= len(job_id) <= MAX_ID_CHARS:
            return f"invalid id {shown}...: {len(job_id)} characters, allowed 1 to {MAX_ID_CHARS}"
        if text_problem(job_id, "id") or not job_id.isprintable():
            return f"invalid id {shown}: only printable UTF-8 characters are allowed"
        with self._lock:
            if job_id in self._recent_ids:
                return f"duplicate id {shown}: an id may be used once"
            self._remember(job_id)
        return None

    def _new_job(self, job_id: str | None, source: str, text: str) -> Job:
        with self._lock:
            while job_id is None:
                candidate = f"{source[0]}{next(self._numbers)}"
                if candidate not in self._recent_ids:
                    job_id = candidate
                    self._remember(job_id)
            return Job(job_id, source, text, abort_epoch=self._abort_epoch)

    def _remember(self, job_id: str) -> None:
        self._recent_ids[job_id] = None
        while len(self._recent_ids) > RECENT_IDS:
            self._recent_ids.popitem(last=False)

    def _enqueue(self, job: Job, problem: str | None) -> None:
        self._status(job, "received", f"{len(job.text)} characters")
        if problem is None:
            try:
                self._queue.put_nowait(job)
                return
            except queue.Full:
                problem = f"queue full ({self._queue.maxsize} waiting); try again later"
        self._finish(job, "rejected", problem)

    def abort(self) -> None:
        """Abort the running job and every job received before this call."""
        with self._lock:
            self._abort_epoch += 1
            current = self._current
        if current is not None:
            current.cancelled.set()
            self._runner.abort()
        while True:
            try:
                job = self._queue.get_nowait()
            except queue.Empty:
                break
            if job is not None:
                self._finish(job, "aborted", "aborted before it started")

    def confirm(self, job_id: str) -> None:
        """Let the job awaiting confirmation under ``job_id`` fly."""
        current = self._current
        if current is not None and current.id == job_id and current.awaiting_confirmation:
            current.confirmed.set()
            return
        self._log("warning", f"confirmation for {ascii(job_id[:MAX_ID_CHARS])}: no job awaits one under that id")

    def close(self) -> None:
        self.abort()
        try:
            self._queue.put(None, timeout=1.0)
        except queue.Full:
            pass
        self._worker.join(timeout=5.0)

    # worker thread
    def _work(self) -> None:
        try:
            self._model = self._load_model()
        except Exception as err:  # any load failure must leave programs working
            self._model_error = f"model unavailable: {err}"
            self._log("error", self._model_error)
        while True:
            job = self._queue.get()
            if job is None:
                return
            try:
                self._start(job)
            except Exception as err:  # a bug must cost one job, never the worker
                self._log("error", f"job {job.id} crashed: {err!r}")
                self._finish(job, "failed", f"internal error: {err!r}")
            finally:
                self._current = None

    def _start(self, job: Job) -> None:
        # Order matters: an abort either sees this job as current or has already moved the epoch;
        # the vehicle's cancel flag is armed here and never cleared again until the job ends.
        with self._lock:
            self._current = job
        self._runner.vehicle.cancel.clear()
        if job.abort_epoch != self._abort_epoch or job.cancelled.is_set():
            self._finish(job, "aborted", "aborted before it started")
            return
        self._run(job)

    def _run(self, job: Job) -> None:
        not_ready = self._readiness()
        if not_ready is not None:
            self._finish(job, "rejected", f"vehicle not ready: {not_ready}")
            return
        if job.source == "program":
            job.record["code"] = job.text
            plan = self._preflight(job, job.text)
            if plan is not None:
                self._execute(job, plan)
            return
        choice = self._choose(job)
        if choice is None:
            return
        candidate, doubt = self._candidate(job, choice)
        if candidate is None:
            return
        plan = candidate.plan
        if doubt is not None and self._confirm_on_doubt:
            if not self._await_confirmation(job, candidate, doubt, choice):
                return
            plan = self._preflight(job, candidate.generation.code)  # from the state the vehicle has now
            if plan is None:
                return
            if plan.actions != candidate.plan.actions:
                self._finish(job, "rejected", "the plan changed while it awaited confirmation; nothing flew")
                return
        self._execute(job, plan, correction=choice.to_dict())

    def _preflight(self, job: Job, code: str) -> Plan | None:
        started = time.monotonic()
        try:
            plan = self._runner.preflight(code)
        except Rejected as err:
            self._finish(job, "rejected", f"pre-flight: {err}")
            return None
        finally:
            job.timings["preflight_s"] = round(time.monotonic() - started, 3)
        return plan

    def _execute(self, job: Job, plan: Plan, **extra: Any) -> None:
        job.record["plan"] = plan.to_dict()
        if job.cancelled.is_set():
            self._finish(job, "aborted", "aborted before execution")
            return
        self._publish_code(plan.code)
        self._status(job, "executing", f"{len(plan.actions)} planned actions", plan=plan.to_dict(), **extra)
        outcome = self._runner.execute(plan)
        job.timings["execution_s"] = round(outcome.duration_s, 3)
        self._finish(job, outcome.state, outcome.detail, actions=outcome.actions, **extra)

    def _choose(self, job: Job) -> Choice | None:
        if self._model is None:
            self._finish(job, "failed", self._model_error or "no model")
            return None
        self._status(job, "generating", "")
        started = time.monotonic()
        try:
            choice = choose(job.text, self._model, self._runner.preflight, self._correction,
                            self._runner.profile.consistency)
        except Exception as err:  # the model library may raise anything
            self._finish(job, "failed", f"generation failed: {err}")
            return None
        job.timings.update(choice.candidates[0].generation.timings())
        job.timings["candidates"] = len(choice.candidates)
        job.timings["to_verified_program_s"] = round(time.monotonic() - started, 3)
        job.record["raw_output"] = choice.candidates[0].generation.text
        job.record["code"] = (choice.chosen or choice.candidates[0]).generation.code
        job.record["correction"] = choice.to_dict()
        if job.cancelled.is_set():
            self._finish(job, "aborted", "aborted during generation")
            return None
        return choice

    def _candidate(self, job: Job, choice: Choice) -> tuple[Candidate | None, str | None]:
        """The candidate to fly and, when it is doubtful, why; (None, None) once the job is finished."""
        chosen = choice.chosen
        if chosen is not None:
            if chosen.findings:
                return chosen, "the plan disagrees with the instruction: " + "; ".join(choice.findings)
            if choice.agreement < self._min_agreement:
                return chosen, f"only {choice.agreement:.0%} of the clean candidates agree on this plan"
            return chosen, None
        passing = next((c for c in choice.candidates if c.plan is not None), None)
        if passing is not None and self._confirm_on_doubt:
            return passing, "no candidate agrees with the instruction: " + "; ".join(choice.findings)
        if len(choice.candidates) == 1:
            detail = f"pre-flight: {choice.candidates[0].rejection}"
        else:
            detail = (f"none of {len(choice.candidates)} candidates passed pre-flight and the consistency "
                      f"check: {'; '.join(choice.findings)}")
        self._finish(job, "rejected", detail, correction=choice.to_dict())
        return None, None

    def _await_confirmation(self, job: Job, candidate: Candidate, doubt: str, choice: Choice) -> bool:
        job.awaiting_confirmation = True
        self._status(job, "awaiting_confirmation", f"{doubt}; confirm with the id on roslm/confirm within "
                                                   f"{self._confirm_timeout_s:g} s",
                     plan=candidate.plan.to_dict(), correction=choice.to_dict())
        deadline = time.monotonic() + self._confirm_timeout_s
        try:
            while not job.confirmed.wait(timeout=0.05):
                if job.cancelled.is_set():
                    self._finish(job, "aborted", "aborted while awaiting confirmation")
                    return False
                if time.monotonic() > deadline:
                    self._finish(job, "rejected", f"not confirmed within {self._confirm_timeout_s:g} s ({doubt})",
                                 correction=choice.to_dict())
                    return False
            return True
        finally:
            job.awaiting_confirmation = False

    # status and audit
    def _status(self, job: Job, state: str, detail: str, **extra: Any) -> None:
        if len(detail) > MAX_ECHO_CHARS:
            detail = f"{detail[:MAX_ECHO_CHARS]}... ({len(detail)} characters)"
        timings = dict(job.timings, total_s=round(time.monotonic() - job.received_at, 3))
        self._publish_status({"id": job.id, "source": job.source, "state": state, "detail": detail,
                              "timings": timings, **extra})
        level = "warning" if state in ("rejected", "failed", "aborted") else "info"
        self._log(level, printable(f"[{job.id}] {state}: {detail}"))

    def _finish(self, job: Job, state: str, detail: str, **extra: Any) -> None:
        if state == "rejected" and "code" in job.record:
            extra["code"] = bounded(job.record["code"])
        record = {key: bounded(value) if isinstance(value, str) else value for key, value in job.record.items()}
        self._audit.write({"time": time.time(), "id": job.id, "source": job.source, "text": bounded(job.text),
                           "verdict": state, "detail": detail, "timings": job.timings,
                           "executed_actions": extra.get("actions", []), **record})
        self._status(job, state, detail, **extra)
