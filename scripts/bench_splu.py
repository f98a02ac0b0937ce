"""One-shot `xbsc diffuse` against scipy's sparse LU on the same constraint images.

Run through scripts/bench-splu.sh, which makes the virtual environment. For each image: the
discrete problem the solver solves (the 5-point Laplacian on the free pixels, zero flux through
the border, the fixed pixels' values on the right-hand side), factored by
`scipy.sparse.linalg.splu` and solved for the three channels, best of N rounds (the matrix
assembly not counted); then `xbsc diffuse --stats`, best `ms` of N runs, in the same run; the
ratio; and the largest difference between the two pictures in 8-bit levels (xbsc's output is
rounded to 8 bits, so 1 at most where a value sits near a rounding boundary).
"""

import argparse
import json
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

import numpy as np
import scipy.sparse as sparse
from scipy.sparse.linalg import splu

ROOT = Path(__file__).resolve().parents[1]
ORZAN = ROOT / "crates/xbsc-render/tests/data/orzan"


def read_rgba_png(path: Path) -> np.ndarray:
    """An 8-bit RGBA PNG (the constraint format) as an array of shape (height, width, 4)."""
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    position, idat, header = 8, b"", None
    while position < len(data):
        (length,) = struct.unpack(">I", data[position : position + 4])
        kind = data[position + 4 : position + 8]
        body = data[position + 8 : position + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        position += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if (depth, colour, interlace) != (8, 6, 0):
        sys.exit(f"{path}: not an 8-bit RGBA PNG without interlacing")
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, 1 + 4 * width)
    out = np.zeros((height, 4 * width), dtype=np.int32)
    previous = np.zeros(4 * width, dtype=np.int32)
    for y in range(height):
        kind, row = raw[y, 0], raw[y, 1:].astype(np.int32)
        if kind == 0:
            current = row
        elif kind == 2:
            current = (row + previous) & 255
        else:  # Sub, Average, Paeth: pixel by pixel.
            current = np.zeros_like(row)
            for x in range(4 * width):
                a = current[x - 4] if x >= 4 else 0
                b = previous[x]
                c = previous[x - 4] if x >= 4 else 0
                if kind == 1:
                    predictor = a
                elif kind == 3:
                    predictor = (a + b) >> 1
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                current[x] = (row[x] + predictor) & 255
        out[y] = current
        previous = current
    return out.reshape(height, width, 4).astype(np.uint8)


def laplace_problem(rgba: np.ndarray):
    """The solver's system on the free pixels: A (sparse, SPD) and b (one column a channel)."""
    height, width, _ = rgba.shape
    fixed = rgba[:, :, 3] == 255
    values = np.where(fixed[:, :, None], rgba[:, :, :3] / 255.0, 0.0)
    free = ~fixed
    number = -np.ones((height, width), dtype=np.int64)
    number[free] = np.arange(free.sum())
    n = int(free.sum())
    rows, cols, data = [], [], []
    diagonal = np.zeros((height, width))
    b = np.zeros((n, 3))
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        # Pairs (p, q = p + (dy, dx)) inside the grid.
        ys = slice(max(0, -dy), height - max(0, dy))
        xs = slice(max(0, -dx), width - max(0, dx))
        qy = slice(max(0, dy), height - max(0, -dy))
        qx = slice(max(0, dx), width - max(0, -dx))
        p_free, q_free = free[ys, xs], free[qy, qx]
        diagonal[ys, xs] += p_free
        both = p_free & q_free
        rows.append(number[ys, xs][both])
        cols.append(number[qy, qx][both])
        data.append(-np.ones(both.sum()))
        beside = p_free & ~q_free
        np.add.at(b, number[ys, xs][beside], values[qy, qx][beside])
    rows.append(number[free])
    cols.append(number[free])
    data.append(diagonal[free])
    matrix = sparse.csc_matrix(
        (np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )
    return matrix, b, free, values


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--xbsc", required=True)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("images", nargs="*", type=Path)
    args = parser.parse_args()
    scratch = Path(tempfile.mkdtemp(prefix="bench-splu-"))
    images = args.images
    if not images:
        for name in ("lady_bug", "poivron", "zephyr"):
            image = scratch / f"{name}-700.png"
            subprocess.run(
                [args.xbsc, "render", str(ORZAN / f"{name}.xml"), "--width", "700",
                 "-o", str(scratch / f"{name}-render.png"), "--constraints", str(image)],
                check=True,
            )
            images.append(image)
    threads = [] if args.threads is None else ["--threads", str(args.threads)]
    for image in images:
        rgba = read_rgba_png(image)
        matrix, b, free, values = laplace_problem(rgba)
        best_splu = float("inf")
        for _ in range(args.rounds):
            start = time.perf_counter()
            solution = splu(matrix).solve(b)
            best_splu = min(best_splu, time.perf_counter() - start)
        best_xbsc, stats = float("inf"), None
        output = scratch / "out.png"
        for _ in range(args.rounds):
            line = subprocess.run(
                [args.xbsc, "diffuse", str(image), "-o", str(output), "--stats", *threads],
                check=True, capture_output=True, text=True,
            ).stdout
            stats = json.loads(line)
            best_xbsc = min(best_xbsc, stats["ms"] / 1e3)
        picture = values.copy()
        picture[free] = solution
        exact = np.round(np.clip(picture, 0.0, 1.0) * 255.0)
        ours = read_rgba_png(output)[:, :, :3].astype(np.float64)
        difference = int(np.abs(exact - ours).max())
        height, width = free.shape
        print(
            f"{image.name} ({width}x{height}, {free.sum()} free): splu {best_splu * 1e3:.0f} ms, "
            f"xbsc diffuse {best_xbsc * 1e3:.1f} ms ({stats['iterations']} iterations): "
            f"{best_splu / best_xbsc:.1f} times faster; largest difference {difference}/255"
        )


if __name__ == "__main__":
    main()
