"""Python values as TOML text, for the parameter strings of the C ABI (docs/c-api.md)."""
import json
import math
import numbers
import re

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def key(name):
    return name if _BARE_KEY.match(name) else json.dumps(name, ensure_ascii=False)


def value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):  # numpy's integers too
        return str(int(v))
    if isinstance(v, numbers.Real):
        v = float(v)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        # JSON's string escapes are all valid in a TOML basic string.
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{key(str(k))} = {value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(value(x) for x in v) + "]"
    raise TypeError(f"labecop: cannot write {v!r} ({type(v).__name__}) as a TOML value; use "
                    "bool, int, float, str, list or dict")


def table(params):
    """{"c": 20.0, "discretisation": {"kind": "grid"}} as 'c = 20.0\\ndiscretisation = {...}'."""
    return "\n".join(f"{key(str(k))} = {value(v)}" for k, v in (params or {}).items())
