"""Numbers typed on the command line, checked once for every command."""

from __future__ import annotations

import math

from wmm.exceptions import ParameterError


def finite_number(option: str, text: str, unit: str) -> float:
    """``text`` as a finite float, or a :class:`ParameterError` naming ``option`` and the unit."""
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(option, text, f"a finite number [{unit}]") from None
    if not math.isfinite(value):
        raise ParameterError(option, text, f"a finite number [{unit}]")
    return value


def worker_count(option: str, text: str | None) -> int | None:
    """``text`` as a number of worker processes (None: the engine's default), or a :class:`ParameterError`."""
    if text is None:
        return None
    try:
        return int(text)
    except ValueError:
        raise ParameterError(option, text, "an integer >= 1") from None
