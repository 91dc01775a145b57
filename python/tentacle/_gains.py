"""The gain certificates of Theorems 1 and 2 (``tentacle check-gains``) and gain synthesis."""
import json
from typing import Any, Dict, List, Optional

from . import _tentacle as _core
from ._run import ScenarioLike, _scenario


def check_gains(spec: ScenarioLike, gamma: Optional[float] = None) -> Dict[str, Any]:
    """What ``tentacle check-gains --json`` prints, as a dict (docs/cli.md): per controlled phase and channel
    the printed and the corrected conditions with their inequalities and margins, the reduced poles, and a
    suggestion when the corrected conditions fail. ``exit_status`` is 0 when every corrected condition holds
    (the command's exit code). ``gamma`` (1/s, > 0): also synthesise gains for that decay rate."""
    text, _ = _core.check_gains(_scenario(spec)._spec, gamma)
    return json.loads(text)


def synthesize(spec: ScenarioLike, gamma: float) -> List[Dict[str, Any]]:
    """Gains (k1, k2) with a certified decay rate of at least ``gamma`` (1/s) for every controlled phase and
    channel: a list of dicts with ``phase``, ``channel`` and the synthesis (found, k1, k2, alpha, gamma,
    gamma_supremum, reason; control/gain_synthesis.hpp)."""
    r = check_gains(spec, gamma)
    return [dict(phase=c["phase"], channel=c["channel"], **(c["synthesis"] or {})) for c in r["checks"]]
