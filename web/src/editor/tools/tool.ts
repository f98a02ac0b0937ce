/** Pointer input as tools see it: screen position (for panning) and canvas position. */
export interface PointerInput {
  sx: number;
  sy: number;
  x: number;
  y: number;
  /** 0 primary, 1 middle, 2 secondary. */
  button: number;
  shift: boolean;
  /** Space held: the pointer pans. */
  space: boolean;
}

/** A tool is a small state machine; `state` names where it is, for the UI and tests. */
export interface Tool {
  readonly state: string;
  down(e: PointerInput): void;
  move(e: PointerInput): void;
  up(e: PointerInput): void;
  doubleClick(e: PointerInput): void;
  contextMenu(e: PointerInput): void;
  /** Escape or lost pointer: drop whatever is in progress. */
  cancel(): void;
}
