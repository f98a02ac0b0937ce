/**
 * Tools are small state machines (the tldraw way): one file per tool under this folder, each
 * registered by one line in `index.ts`. The toolbox forwards canvas input to the active tool;
 * tests drive a tool headlessly through the same calls.
 */
import type { Editor } from "../editor";

/** Pointer input as tools see it: screen position (for panning) and canvas position. */
export interface PointerInput {
  sx: number;
  sy: number;
  x: number;
  y: number;
  /** 0 primary, 1 middle, 2 secondary. */
  button: number;
  shift: boolean;
  /** Alt (Option on a Mac). */
  alt: boolean;
  /** Ctrl, or Cmd on a Mac. */
  mod: boolean;
  /** Space held: the pointer pans. */
  space: boolean;
  /** The pointer's id and kind ("mouse", "pen", "touch"); absent means a mouse. */
  pointerId?: number;
  pointerType?: string;
  /** Pen data as a `PointerEvent` gives it: pressure 0..1, tilt in degrees, time in ms. */
  pressure?: number;
  tiltX?: number;
  tiltY?: number;
  time?: number;
  /** The samples the browser coalesced into this move (`getCoalescedEvents()`), oldest first. */
  coalesced?: readonly PenSample[];
}

/** One pointer sample in canvas coordinates, for freehand drawing. */
export interface PenSample {
  x: number;
  y: number;
  pressure?: number;
  tiltX?: number;
  tiltY?: number;
  time?: number;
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
  /** The mouse cursor over (x, y) while idle. */
  cursor?(x: number, y: number): string;
  /** Palm rejection: whether a touch at `time` (ms) is to be ignored, since a pen is in use. */
  rejectsTouch?(time: number): boolean;
}

/** What the registry knows of a tool: its button, its shortcut and how to make one. */
export interface ToolSpec {
  /** Stable id, e.g. "select". */
  readonly id: string;
  /** The toolbar button's accessible name, e.g. "Select". */
  readonly label: string;
  /** The key that picks the tool, lower case, e.g. "v". */
  readonly shortcut: string;
  /** One line for the button's tooltip and the help. */
  readonly hint: string;
  create(editor: Editor): Tool;
}

/** Movement in screen pixels below which a press is a click. */
export const CLICK_SLOP_PX = 3;

export function movedBeyondSlop(e: PointerInput, sx: number, sy: number): boolean {
  return Math.hypot(e.sx - sx, e.sy - sy) >= CLICK_SLOP_PX;
}
