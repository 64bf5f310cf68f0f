"""registry(): the scenarios, solvers and their parameters (lbc_registry_json)."""
import json

from ._library import lib
from .errors import read_text


def registry():
    """{"version", "abi", "scenarios": [...], "solvers": [...], "script_models": {...}}, each
    parameter with name, type, default, doc, min, max and choices."""
    return json.loads(read_text(lambda b, c, n: lib.lbc_registry_json(b, c, n)))
