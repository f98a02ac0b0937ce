"""Benchmark: the Python package's renders in two threads against the same renders one after
the other. `xbsc.render` releases the GIL, so on a machine with two free cores the threads
should take about half the time.

    make py-test            # builds the package into target/py-venv once
    target/py-venv/bin/python scripts/python-threads.py [--rounds N] [--mode diffuse]

Prints the best of N rounds of each, the speed-up, and the cores the process got (CPU time
over wall time: on a machine busy with other work the threads get no second core, and the
speed-up cannot show). Then, as a check that does not depend on free cores, how many Python
loop iterations the main thread ran while another thread rendered: with the GIL held there
would be none. Not part of `make test`: a timing is a measurement, not a pass/fail check.
"""

import argparse
import threading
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
    cores_sequential = cores_threads = 0.0
    for _ in range(args.rounds):
        start, cpu = time.perf_counter(), time.process_time()
        sequential = [render(s) for s in work]
        wall = time.perf_counter() - start
        if wall < best_sequential:
            best_sequential, cores_sequential = wall, (time.process_time() - cpu) / wall
        start, cpu = time.perf_counter(), time.process_time()
        with ThreadPoolExecutor(max_workers=2) as pool:
            threaded = list(pool.map(render, work))
        wall = time.perf_counter() - start
        if wall < best_threads:
            best_threads, cores_threads = wall, (time.process_time() - cpu) / wall
        assert all((a == b).all() for a, b in zip(sequential, threaded))
    print(
        f"{len(work)} {args.mode} renders {args.width} px wide, best of {args.rounds}: "
        f"in sequence {best_sequential * 1e3:.0f} ms ({cores_sequential:.2f} cores busy), "
        f"in 2 threads {best_threads * 1e3:.0f} ms ({cores_threads:.2f} cores busy), "
        f"speed-up {best_sequential / best_threads:.2f}x"
    )

    state = {"started": False, "done": False}

    def background():
        state["started"] = True
        for scene in scenes:
            render(scene)
        state["done"] = True

    thread = threading.Thread(target=background)
    thread.start()
    iterations = 0
    while not state["started"]:
        pass
    while not state["done"]:
        iterations += 1
    thread.join()
    print(f"the main thread ran {iterations} Python loop iterations while another thread rendered")


if __name__ == "__main__":
    main()
