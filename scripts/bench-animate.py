#!/usr/bin/env python3
"""Frames per second of `xbsc animate` on the bouncing vase.

    scripts/bench-animate.py [XBSC_BINARY] [--width 700] [--runs 3] [--scene examples/vase-bounce.json]

For each mode (flat, diffuse) and output (a folder of PNG frames, an APNG, a GIF), runs
`xbsc animate SCENE -o OUT --width W --mode M --stats` RUNS times in a temporary folder and
prints the best wall-clock frames per second (frames / seconds of the whole run: reading,
every frame's scene, rendering, encoding, writing) and the median of the per-frame `ms` of
--stats (the frame's scene, its render and, for a folder, its PNG). Nothing is asserted: this
is a benchmark, not a test.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary", nargs="?", default="target/release/xbsc")
    parser.add_argument("--width", default="700")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--scene", default="examples/vase-bounce.json")
    args = parser.parse_args()
    print(f"{args.scene} at {args.width} px, best of {args.runs} runs")
    print(f"{'mode':8} {'output':7} {'frames':>6} {'fps':>7} {'median ms/frame':>16}")
    with tempfile.TemporaryDirectory() as scratch:
        for mode in ["flat", "diffuse"]:
            for output in ["frames", "anim.apng", "anim.gif"]:
                best = None
                for _ in range(args.runs):
                    out = os.path.join(scratch, output)
                    start = time.perf_counter()
                    run = subprocess.run(
                        [args.binary, "animate", args.scene, "-o", out, "--width", args.width,
                         "--mode", mode, "--stats"],
                        capture_output=True, text=True, check=True)
                    seconds = time.perf_counter() - start
                    lines = [json.loads(line) for line in run.stdout.splitlines()]
                    fps = len(lines) / seconds
                    if best is None or fps > best[0]:
                        best = (fps, len(lines), statistics.median(l["ms"] for l in lines))
                fps, frames, median = best
                name = output.split(".")[-1] if "." in output else "folder"
                print(f"{mode:8} {name:7} {frames:>6} {fps:>7.1f} {median:>16.1f}")


if __name__ == "__main__":
    main()
