"""Errors that cross module boundaries: raised by vehicle backends, handled by the executor and mission."""


class ProgramAborted(Exception):
    """The run was cancelled from outside (operator abort)."""


class SkillError(Exception):
    """A vehicle backend could not carry out a skill (raised by backends)."""
