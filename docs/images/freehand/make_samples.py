"""Writes the synthetic pen samples behind the freehand pictures (README, docs/FORMAT.md).

Run from the repository root: python3 docs/images/freehand/make_samples.py; then the commands in
docs/images/freehand/README.md fit and render them.
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, samples):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump({"samples": samples}, f, indent=None)
        f.write("\n")


def sample(x, y, **extra):
    s = {"x": round(x, 3), "y": round(y, 3)}
    s.update({k: round(v, 4) for k, v in extra.items()})
    return s


# The README's strokes, on a 760 x 300 canvas.
# 1. Pressure alone: a wave, light - hard - light, pen upright.
n = 160
write("pressure.samples.json", [
    sample(40 + 300 * f, 90 + 40 * math.sin(2 * math.pi * f), pressure=math.sin(math.pi * f) ** 0.8,
           time=8 * i)
    for i in range(n) for f in [i / (n - 1)]
])
# 2. A nib held at one angle: a loop drawn with constant tilt and pressure; the asymmetry
#    follows the drawing direction as a broad nib's width does.
n = 260
write("nib.samples.json", [
    sample(420 + 260 * f + 55 * math.cos(2 * math.pi * 1.5 * f + math.pi),
           100 + 50 * math.sin(2 * math.pi * 1.5 * f + math.pi),
           pressure=0.85, tiltX=-40, tiltY=-40, time=8 * i)
    for i in range(n) for f in [i / (n - 1)]
])
# 3. Tilt sweeping across: a straight stroke, the pen leaning up at the start, upright in the
#    middle, down at the end; the full width stays the same.
n = 150
write("sweep.samples.json", [
    sample(60 + 300 * f, 220, pressure=0.7, tiltX=0, tiltY=-60 + 120 * f, time=8 * i)
    for i in range(n) for f in [i / (n - 1)]
])
# 4. A mouse: no pressure, slow then fast then slow (speed mode, tapered ends).
n = 120
xs = []
x = 0.0
for i in range(n):
    f = i / (n - 1)
    xs.append(x)
    x += 1.0 + 9.0 * math.sin(math.pi * f) ** 2
scale = 300 / xs[-1]
write("mouse.samples.json", [
    sample(420 + xs[i] * scale, 220 + 25 * math.sin(xs[i] * scale / 40), time=8 * i)
    for i in range(n)
])

# The tilt rule's picture for docs/FORMAT.md: left to right, on a 760 x 150 canvas:
# upright, leaning up the screen (tiltY -45), leaning down (tiltY 45), leaning along (tiltX 45).
for k, (tx, ty) in enumerate([(0, 0), (0, -45), (0, 45), (45, 0)]):
    n = 60
    write(f"tilt-{k}.samples.json", [
        sample(50 + 190 * k + 90 * f, 75, pressure=1.0, tiltX=tx, tiltY=ty, time=8 * i)
        for i in range(n) for f in [i / (n - 1)]
    ])
