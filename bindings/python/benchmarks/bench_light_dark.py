#!/usr/bin/env python3
"""LABECOP episodes/s on LightDark1D: the native scenario against the Python model of
tests/python/light_dark_1d.py, without and with predict_gaussian_observation (docs/python.md,
Speed). Each case plans PLANS times from a fresh belief of 1000 particles with a fixed
episode budget and reports episodes per CPU second of planning (process time: planning is
single-threaded, and CPU time is steadier than wall-clock time on a shared machine).

  LABECOP_LIBRARY=build/capi/liblabecop.so.1 python3 bindings/python/benchmarks/bench_light_dark.py
"""
import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # the package, from the source tree
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tests", "python"))

import labecop  # noqa: E402
from light_dark_1d import BatchedLightDark1D, GaussianLightDark1D, LightDark1D  # noqa: E402


def episodes_per_second(model, episodes, plans, seed=1):
    planner = labecop.Planner(model, "labecop", seed=seed, c=20.0)
    total_time, total_episodes = 0.0, 0
    for _ in range(plans):
        planner.reset(1000)
        start = time.process_time()
        planner.plan(episodes=episodes)
        total_time += time.process_time() - start
        total_episodes += planner.stats().episodes
    return total_episodes / total_time


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2000, help="episodes per plan")
    parser.add_argument("--plans", type=int, default=5, help="plans per case")
    args = parser.parse_args()
    cases = [("native scenario", labecop.Model.scenario("light_dark_1d")),
             ("Python model", labecop.Model.from_python(LightDark1D())),
             ("Python + Gaussian prediction", labecop.Model.from_python(GaussianLightDark1D())),
             ("Python + Gaussian + batch density",
              labecop.Model.from_python(BatchedLightDark1D()))]
    print(f"LABECOP on LightDark1D, {args.plans} plans of {args.episodes} episodes, "
          f"1000 particles, labecop {labecop.version()}")
    native = None
    for name, model in cases:
        rate = episodes_per_second(model, args.episodes, args.plans)
        native = native or rate
        print(f"{name:<36s} {rate:12.0f} episodes/s  ({rate / native:6.1%} of native)")


if __name__ == "__main__":
    main()
