#!/usr/bin/env python3
"""Time `xbsc` against input size on the inputs that used to take quadratic time.

    scripts/bench-hostile.py [XBSC_BINARY] [--sizes 1,2,4]

Generates, in a temporary folder, for each size factor k:
  - wrong:  a scene whose `strokes` holds 25k*k numbers (each a wrong stroke), `validate`;
  - empty:  7.5k*k empty strokes `{}`, `validate`;
  - chain:  12.5k*k strokes, each the parent of the next, `render --mode flat`;
  - orzan:  a diffusion-curve XML file of 2.5k*k curves, read by `render` (diffuse mode,
            --width 16 so that the solve is negligible beside the reading).
and prints the seconds each run took. Linear code doubles its time when k doubles; quadratic
code quadruples it. Nothing is asserted: this is a benchmark, not a test.
"""
import json
import os
import subprocess
import sys
import tempfile
import time


def scene(strokes, size=200):
    return {"format": "xbsc", "version": 1,
            "canvas": {"width": size, "height": size}, "strokes": strokes}


def point(x, y, r=2.0):
    return {"x": x, "y": y, "r": [r, r], "color": ["#ff0000", "#0000ff"]}


def write_wrong(path, n):
    json.dump(scene([1] * n), open(path, "w"))


def write_empty(path, n):
    json.dump(scene([{} for _ in range(n)]), open(path, "w"))


def write_chain(path, n):
    strokes = []
    for i in range(n):
        stroke = {"id": f"s{i}", "degree": 1, "points": [point(50, 100), point(150, 100)]}
        if i > 0:
            stroke["parent"] = f"s{i - 1}"
        strokes.append(stroke)
    # Deepest first, so that every parent comes after its marking in the file.
    json.dump(scene(strokes[::-1]), open(path, "w"))


def write_orzan(path, n):
    lines = ["<!DOCTYPE CurveSetXML>",
             f'<curve_set image_width="200" image_height="200" nb_curves="{n}">']
    for i in range(n):
        y = 10 + i % 180
        lines.append('<curve nb_control_points="4" nb_left_colors="1" nb_right_colors="1">')
        lines.append("<control_points_set>")
        lines += [f'<control_point x="{y}" y="{x}"/>' for x in (10, 60, 110, 160)]
        lines.append("</control_points_set>")
        lines.append('<left_colors_set><left_color G="0" R="255" globalID="0" B="0"/>'
                     "</left_colors_set>")
        lines.append('<right_colors_set><right_color G="0" R="0" globalID="0" B="255"/>'
                     "</right_colors_set>")
        lines.append("</curve>")
    lines.append("</curve_set>")
    open(path, "w").write("\n".join(lines))


CASES = [
    ("wrong", 25_000, write_wrong, "json", lambda f: ["validate", f]),
    ("empty", 7_500, write_empty, "json", lambda f: ["validate", f]),
    ("chain", 12_500, write_chain, "json",
     lambda f: ["render", f, "-o", f + ".png", "--mode", "flat"]),
    ("orzan", 2_500, write_orzan, "xml",
     lambda f: ["render", f, "-o", f + ".png", "--width", "16"]),
]


def main():
    args = sys.argv[1:]
    sizes = [1, 2, 4]
    if "--sizes" in args:
        i = args.index("--sizes")
        sizes = [int(s) for s in args[i + 1].split(",")]
        del args[i:i + 2]
    binary = args[0] if args else "target/release/xbsc"
    with tempfile.TemporaryDirectory(prefix="xbsc-bench-") as folder:
        for name, base, write, extension, command in CASES:
            for k in sizes:
                n = base * k
                path = os.path.join(folder, f"{name}{n}.{extension}")
                write(path, n)
                start = time.perf_counter()
                run = subprocess.run([binary] + command(path), capture_output=True)
                seconds = time.perf_counter() - start
                print(f"{name:6} n={n:7}  {seconds:8.2f} s  exit {run.returncode}", flush=True)


if __name__ == "__main__":
    main()
