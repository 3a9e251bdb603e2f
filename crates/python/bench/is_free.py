"""Throughput of Scene.is_free on random six-link configurations of the
paper's scenes, through numpy: configurations per second, best of a few
repeats. Run from the repository root:

    python crates/python/bench/is_free.py [--count 2000000] [--repeats 5]
"""

import argparse
import os
import pathlib
import time

import numpy as np

import hgpp

ROOT = pathlib.Path(__file__).resolve().parents[3]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores; {args.count} configurations per call, best of {args.repeats}")
    for name in ("large-obstacle", "narrow-passage"):
        scene = hgpp.Scene.load(ROOT / "scenes" / f"{name}.ron")
        configs = np.random.default_rng(1).uniform(-np.pi, np.pi, (args.count, scene.dof))
        best = float("inf")
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            free = scene.is_free(configs)
            best = min(best, time.perf_counter() - t0)
        rate = args.count / best
        print(f"{name:15} {rate / 1e6:6.2f} M configurations/s ({free.mean():.1%} free)")


if __name__ == "__main__":
    main()
