"""JSON helpers shared by the CLI and the exporters."""
from __future__ import annotations

import math


def finite(value):
    """JSON has no infinity: non-finite floats become None, recursively through dicts and lists."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    return value
