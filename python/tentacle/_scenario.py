"""Scenarios from Python: the same reader, ``--set`` overrides, checks and messages as the command line.

A :class:`Scenario` is its source text (a file, YAML text, a dict, or the embedded default) plus the overrides
set on it, in order: exactly ``tentacle run FILE --set a=1 --set b=2``. Every ``set`` re-reads the source with
all the overrides, so a scenario-level ``controller`` key set later still reaches every phase, as on the command
line. Attribute access (``spec.plant.theta.EI``) is generated from the one field list of the C++ schema
(``include/tentacle/scenario/spec_fields.hpp``): the names, nesting and types are the file's keys.
"""
import json
import math
import os
from typing import Any, Dict, List, Sequence, Union

import numpy as np

from . import _tentacle as _core
from ._errors import Problem, ScenarioError

_FIELDS = _core.fields()


def _flow(value: Any, top: bool) -> str:
    """A Python value as the YAML text of a --set value. A str at the top is passed as written (YAML, as on the
    command line: "{kind: step, at: 1}", "clamped"); inside a list or dict it is quoted."""
    if isinstance(value, str):
        return value if top else json.dumps(value)
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        x = float(value)
        if math.isnan(x):
            return ".nan"
        if math.isinf(x):
            return ".inf" if x > 0 else "-.inf"
        return repr(x)
    if value is None:
        return "null"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))}: {_flow(v, False)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_flow(v, False) for v in value) + "]"
    raise TypeError(f"expected a number, bool, str, list or dict, got {type(value).__name__}")


def _split(path: str) -> List[Union[str, int]]:
    """'phases[1].controller.k1[0]' -> ['phases', 1, 'controller', 'k1', 0]"""
    out: List[Union[str, int]] = []
    for part in path.split("."):
        while "[" in part:
            head, rest = part.split("[", 1)
            if head:
                out.append(head)
            idx, part = rest.split("]", 1)
            out.append(int(idx))
        if part:
            out.append(part)
    return out


def _raise(origin: str, spec, problems) -> None:
    # every problem at once, as the command line lists them: the reader's, then the rules' on what was read
    errors, warnings = _core.validate(spec, True)
    problems = list(problems) + list(errors)
    raise ScenarioError(f"invalid scenario {origin}:\n" + "\n".join("  " + str(Problem(*p)) for p in problems),
                        problems, warnings)


class Scenario:
    """A scenario (docs/scenario_schema.md): build with :meth:`load`, :meth:`from_yaml`, :meth:`from_dict` or
    :meth:`default`; change with :meth:`set` or attributes; check with :meth:`validate`; run with
    ``tentacle.run`` or ``tentacle.compile``.

    Reading raises :class:`tentacle.ScenarioError` listing every problem the reader finds (unknown keys with
    the nearest known one, wrong types, YAML syntax). Semantic rules (ranges, lock patterns, rates) are
    :meth:`validate`'s; ``compile`` and ``run`` raise ScenarioError for them.
    """

    __slots__ = ("_text", "_overrides", "_origin", "_spec", "_dict")

    def __init__(self, text: Union[str, bytes], overrides: Sequence[str] = (), origin: str = "<text>"):
        self._text = text.encode("utf-8") if isinstance(text, str) else bytes(text)
        self._overrides = list(overrides)
        self._origin = origin
        self._dict = None
        spec, problems = _core.parse(self._text, self._overrides)
        if problems:
            _raise(origin, spec, problems)
        self._spec = spec

    # ---- construction ---------------------------------------------------------------------------------------
    @classmethod
    def load(cls, path: Union[str, os.PathLike], overrides: Sequence[str] = ()) -> "Scenario":
        """Reads a scenario file; ``overrides`` are ``--set`` strings ``"path=value"``."""
        path = os.fspath(path)
        try:
            with open(path, "rb") as f:
                text = f.read()
        except OSError:
            _, problems = _core.load(path, list(overrides))  # the command line's message
            raise ScenarioError("\n".join(str(Problem(*p)) for p in problems), problems) from None
        return cls(text, overrides, path)

    @classmethod
    def from_yaml(cls, text: str) -> "Scenario":
        """A scenario from YAML text (the format of scenario files)."""
        return cls(text, (), "<yaml>")

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Scenario":
        """A scenario from a dict with the keys of a scenario file (nested dicts and lists). Missing keys take
        their defaults; ``to_dict()`` gives one back."""
        if not isinstance(d, dict):
            raise TypeError(f"from_dict: expected a dict, got {type(d).__name__}")
        return cls(_flow(d, False), (), "<dict>")

    @classmethod
    def default(cls) -> "Scenario":
        """The embedded default: the paper's Problem A, Sequence 1 (``tentacle show-default``)."""
        return cls(_core.default_yaml(), (), "<default>")

    def copy(self) -> "Scenario":
        """An independent copy (same source and overrides)."""
        return Scenario(self._text, self._overrides, self._origin)

    # ---- change ---------------------------------------------------------------------------------------------
    def set(self, path: str, value: Any) -> "Scenario":
        """Sets one field, as ``--set path=value`` does: the same paths (``plant.theta.EI``,
        ``phases[1].duration``, ``controller.k1[0]``), checks and messages. A str value is YAML text as on the
        command line (``"{kind: step, at: 1}"``); numbers, bools, lists and dicts are converted. Raises
        ScenarioError (and keeps the scenario unchanged) when the path or value is rejected. Returns self."""
        if not isinstance(path, str):
            raise TypeError(f"set: expected a str path, got {type(path).__name__}")
        overrides = self._overrides + [f"{path}={_flow(value, True)}"]
        spec, problems = _core.parse(self._text, overrides)
        if problems:
            _raise(self._origin, spec, problems)
        object.__setattr__(self, "_overrides", overrides)
        object.__setattr__(self, "_spec", spec)
        object.__setattr__(self, "_dict", None)
        return self

    def get(self, path: str) -> Any:
        """The value of one field by its path (``"plant.theta.EI"``, ``"phases[0].name"``)."""
        v: Any = self.to_dict()
        try:
            keys = _split(path)
        except ValueError:  # phases[x]: not an index
            raise KeyError(f"{path}: no such field") from None
        for key in keys:
            try:
                v = v[key]
            except (KeyError, IndexError, TypeError):
                raise KeyError(f"{path}: no such field") from None
        return v

    # ---- views ----------------------------------------------------------------------------------------------
    def to_yaml(self) -> str:
        """The resolved scenario (every field, defaults filled in): the run directory's ``resolved.yaml``."""
        return _core.to_yaml(self._spec)

    def to_dict(self) -> Dict[str, Any]:
        """The resolved scenario as nested dicts and lists (enums by name, per-channel values as [theta, q])."""
        if self._dict is None:
            object.__setattr__(self, "_dict", _core.to_dict(self._spec))
        return json.loads(json.dumps(self._dict))  # a copy the caller may change

    def validate(self) -> List[Problem]:
        """Every semantic problem (empty: valid), as ``tentacle validate`` lists them. ``controller.kind:
        external`` is valid here: Python supplies the law."""
        errors, _ = _core.validate(self._spec, True)
        return [Problem(*p) for p in errors]

    def warnings(self) -> List[Problem]:
        """What is valid but likely not meant (e.g. an unstable sampled loop), as ``warning:`` lines."""
        _, warnings = _core.validate(self._spec, True)
        return [Problem(*p) for p in warnings]

    @property
    def overrides(self) -> List[str]:
        """The ``--set`` strings applied so far, in order."""
        return list(self._overrides)

    @property
    def source(self) -> str:
        """Where the scenario came from: a path, ``<yaml>``, ``<dict>`` or ``<default>``."""
        return self._origin

    # ---- attributes from the field list ---------------------------------------------------------------------
    def __getattr__(self, name: str) -> Any:
        if name.startswith("_") or name not in _FIELDS:
            raise AttributeError(f"Scenario has no field '{name}' (fields: {', '.join(_FIELDS)})")
        return _node(self, name, _FIELDS[name])

    def __setattr__(self, name: str, value: Any) -> None:
        if name.startswith("_"):
            object.__setattr__(self, name, value)
        elif name in _FIELDS:
            self.set(name, value)
        else:
            raise AttributeError(f"Scenario has no field '{name}' (fields: {', '.join(_FIELDS)})")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(_FIELDS))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self.to_yaml() == other.to_yaml()

    def __repr__(self) -> str:
        d = self.to_dict()
        return f"<tentacle.Scenario {d['name']!r} from {self._origin}, {len(d['phases'])} phase(s), {len(self._overrides)} override(s)>"

    # pickling (process pools, Dask): the source and the overrides
    def __reduce__(self):
        return (Scenario, (self._text, self._overrides, self._origin))


def _node(root: Scenario, path: str, kind: Any) -> Any:
    if isinstance(kind, dict):
        return Section(root, path, kind)
    if isinstance(kind, list):
        return SectionList(root, path, kind[0])
    return root.get(path)


class Section:
    """A section of a scenario (``spec.plant``, ``spec.plant.theta``): attributes are its fields; setting one
    is ``spec.set(path, value)``."""

    __slots__ = ("_root", "_path", "_fields")

    def __init__(self, root: Scenario, path: str, fields: Dict[str, Any]):
        object.__setattr__(self, "_root", root)
        object.__setattr__(self, "_path", path)
        object.__setattr__(self, "_fields", fields)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_") or name not in self._fields:
            raise AttributeError(f"{self._path} has no field '{name}' (fields: {', '.join(self._fields)})")
        return _node(self._root, f"{self._path}.{name}", self._fields[name])

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in self._fields:
            raise AttributeError(f"{self._path} has no field '{name}' (fields: {', '.join(self._fields)})")
        self._root.set(f"{self._path}.{name}", value)

    def __dir__(self):
        return sorted(self._fields)

    def to_dict(self) -> Dict[str, Any]:
        return self._root.get(self._path)

    def __repr__(self) -> str:
        return f"<{self._path}: {self.to_dict()!r}>"


class SectionList:
    """A list of sections (``spec.phases``, ``spec.loads``): ``spec.phases[1].duration``."""

    __slots__ = ("_root", "_path", "_fields")

    def __init__(self, root: Scenario, path: str, fields: Dict[str, Any]):
        self._root, self._path, self._fields = root, path, fields

    def __len__(self) -> int:
        return len(self._root.get(self._path))

    def __getitem__(self, i: int) -> Section:
        n = len(self)
        if not isinstance(i, (int, np.integer)):
            raise TypeError(f"{self._path}: expected an int index, got {type(i).__name__}")
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError(f"{self._path}[{i}]: index out of range (size {n})")
        return Section(self._root, f"{self._path}[{int(i)}]", self._fields)

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def to_list(self) -> List[Dict[str, Any]]:
        return self._root.get(self._path)

    def __repr__(self) -> str:
        return f"<{self._path}: {len(self)} item(s)>"
