/** An axis-aligned box, in canvas pixels. */
export interface Box {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

/** The box of polylines given as flat `[x0, y0, x1, y1, …]` arrays; null when they hold no point. */
export function polylineBox(lines: Iterable<ArrayLike<number>>): Box | null {
  const b = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  for (const line of lines) {
    for (let i = 0; i + 1 < line.length; i += 2) {
      b.minX = Math.min(b.minX, line[i]!);
      b.maxX = Math.max(b.maxX, line[i]!);
      b.minY = Math.min(b.minY, line[i + 1]!);
      b.maxY = Math.max(b.maxY, line[i + 1]!);
    }
  }
  return b.minX <= b.maxX ? b : null;
}
