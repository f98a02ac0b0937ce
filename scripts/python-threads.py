"""Benchmark: the Python package's renders in two threads against the same renders one after
the other. `xbsc.render` releases the GIL, so on a machine with two free cores the threads
should take about half the time.

    make py-test            # builds the package into target/py-venv once
    target/py-venv/bin/python scripts/python-threads.py [--rounds N] [--mode diffuse]

Prints the best of N rounds of each and the speed-up. Not part of `make test`: a timing is a
measurement, not a pass/fail check.
"""

import argparse
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import xbsc

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--mode", default="diffuse", choices=["outline", "flat", "diffuse"])
    parser.add_argument("--width", type=int, default=700)
    args = parser.parse_args()
    scenes = [xbsc.Scene.load(p) for p in sorted(EXAMPLES.glob("*.json"))]
    # Two copies of the list, so that both threads always have work.
    work = scenes * 2

    def render(scene):
        return xbsc.render(scene, mode=args.mode, width=args.width)

    render(scenes[0])  # warm up
    best_sequential = best_threads = float("inf")
    for _ in range(args.rounds):
        start = time.perf_counter()
        sequential = [render(s) for s in work]
        best_sequential = min(best_sequential, time.perf_counter() - start)
        start = time.perf_counter()
        with ThreadPoolExecutor(max_workers=2) as pool:
            threaded = list(pool.map(render, work))
        best_threads = min(best_threads, time.perf_counter() - start)
        assert all((a == b).all() for a, b in zip(sequential, threaded))
    print(
        f"{len(work)} {args.mode} renders {args.width} px wide, best of {args.rounds}: "
        f"in sequence {best_sequential * 1e3:.0f} ms, in 2 threads {best_threads * 1e3:.0f} ms, "
        f"speed-up {best_sequential / best_threads:.2f}x"
    )


if __name__ == "__main__":
    main()
