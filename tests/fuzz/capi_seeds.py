#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_capi_calls (corpus/fuzz_capi_calls/) from readable call lists.

Each call is encoded as fuzz_capi_calls.cpp reads it: an operation byte, then the bytes its
arguments take, in the order CallSequence reads them (`pick(n)` takes one byte modulo n).
Run it again after changing the encoding there:  python3 tests/fuzz/capi_seeds.py
"""
import pathlib
import struct

OPS = dict(create_model=0, free_model=1, create_planner=2, free_planner=3, reset=4,
           set_belief=5, plan=6, update=7, stats=8, belief=9, model_calls=10, rng=11, names=12)
SCENARIOS = ["light_dark_1d", "tiger", "tag", "rock_sample", "passage", "no_such", None,
             "script"]
SOLVERS = ["labecop", "pomcpow", "pomcp", "abt", "despot", "nope", None]
RIGHT_LENGTH = 2  # length(): 0 one more, 1 one less, anything else the model's own


def u64(v):
    return struct.pack(">Q", v)


def num(v):
    """A number() byte: v in [-64, 64) in steps of 1/2."""
    return bytes([int(v * 2 + 128)])


def raw(v):
    """A number() that takes any bit pattern (NaN, inf, ...)."""
    return b"\xf0" + struct.pack(">d", v)


def double(v):
    """An any_double(): eight bytes, big-endian."""
    return struct.pack(">d", v)


def call(op, *args):
    return bytes([OPS[op]]) + b"".join(a if isinstance(a, bytes) else bytes([a]) for a in args)


def model(slot, scenario, params=0):
    return call("create_model", slot, SCENARIOS.index(scenario), params)


def planner(slot, model_slot, solver, params=0, seed=1, cheap_despot=True):
    extra = [1] if solver == "despot" and cheap_despot else []
    return call("create_planner", slot, model_slot, SOLVERS.index(solver), params, *extra, u64(seed))


def plan(slot, episodes=8, mode=3, time=b"", steps_left=0, init=1):
    return call("plan", slot, init, episodes - 1, mode, time, steps_left)


def update(slot, action, obs):
    return call("update", slot, action, RIGHT_LENGTH, *obs)


SEEDS = {
    "light_dark_labecop": [
        model(0, "light_dark_1d"), planner(0, 0, "labecop"), call("reset", 0, 16), plan(0),
        update(0, 1, [num(8)]), call("stats", 0, 1, 5, 0), call("belief", 0, 1, 100, 64),
        call("rng", 0, u64(3)), call("model_calls", 0, RIGHT_LENGTH, RIGHT_LENGTH, num(2), num(1), 1, 1),
        call("names", 0, 23, 0), call("names", 0, 3, 1, 2),
    ],
    "tiger_pomcp_belief": [
        model(1, "tiger", 2), planner(1, 1, "pomcp", 1, seed=2**64 - 1),
        call("set_belief", 1, 4, num(0), num(1), num(0), num(1), 0, num(0), num(-1), raw(float("-inf")), num(0)),
        plan(1, episodes=16), update(1, 0, [num(0)]), plan(1, mode=0, time=double(float("nan"))),
        update(1, 2, [raw(float("nan"))]), call("stats", 1, 1, 0, 1),
    ],
    "rock_sample_despot": [
        model(0, "rock_sample"), planner(1, 0, "despot"), call("free_model", 0),
        call("reset", 1, 8), plan(1, episodes=4, steps_left=3), update(1, 5, [num(1)]),
        call("belief", 1, 1, 0, 0), call("free_planner", 1), call("stats", 1, 1, 5, 0),
    ],
    "script_pomcpow": [
        model(0, "script", 2), planner(0, 0, "pomcpow", 1), call("reset", 0, 4), plan(0, episodes=4),
        update(0, 0, [num(3)]), call("rng", 0, u64(9)),
        call("model_calls", 0, RIGHT_LENGTH, RIGHT_LENGTH, num(0), num(0), 0, 0),
        call("model_calls", 0, 0, 1, num(0), num(0), 200, 2),
    ],
    "misuse": [
        call("reset", 0, 0), plan(0, init=0), call("stats", 0, 0, 0, 0), model(1, "no_such"),
        model(0, "light_dark_1d", 4), model(0, "tag", 5), planner(0, 1, "labecop"),
        planner(1, 0, "nope"), planner(1, 0, None), call("rng", 2), call("rng", 1, u64(1)),
        call("model_calls", 0, 0, 0, 0, 0, 0), call("names", 1, 0, 3), call("belief", 0, 0, 1, 1),
    ],
    "passage_abt_tag": [
        model(0, "passage"), model(1, "tag"), planner(0, 0, "abt", 4), planner(1, 1, "labecop", 2),
        call("reset", 0, 8), call("reset", 1, 4), plan(0, episodes=4), plan(1, episodes=2, mode=1),
        update(0, 3, [num(1), num(2)]), call("stats", 1, 1, 2, 0),
    ],
}

if __name__ == "__main__":
    out = pathlib.Path(__file__).resolve().parent / "corpus" / "fuzz_capi_calls"
    out.mkdir(parents=True, exist_ok=True)
    for name, calls in SEEDS.items():
        (out / name).write_bytes(b"".join(calls))
