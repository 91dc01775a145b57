"""Errors of the tentacle package: bad input as data (every problem at once), as the command line reports it."""
from typing import List, NamedTuple


class Problem(NamedTuple):
    """One broken rule of a scenario: the field as a dotted path (``plant.theta.EI``, ``phases[1].duration``),
    the value found as text (``""`` when missing) and the rule (``must be > 0``). ``str()`` prints it as the
    command line does: ``plant.theta.EI = -0.1: must be > 0``."""

    field: str
    value: str
    rule: str

    def __str__(self) -> str:
        return f"{self.field} = {self.value}: {self.rule}" if self.value else f"{self.field}: {self.rule}"


class ScenarioError(ValueError):
    """Invalid scenario input. ``problems`` lists every problem (a list of :class:`Problem`), exactly as
    ``tentacle validate`` prints them (exit code 2 on the command line); ``warnings`` the warnings found with
    them."""

    def __init__(self, message: str, problems=(), warnings=()):
        super().__init__(message)
        self.problems: List[Problem] = [Problem(*p) for p in problems]
        self.warnings: List[Problem] = [Problem(*p) for p in warnings]
