/**
 * Canvas and keyboard input: pointer events become tool input in canvas coordinates; wheel and
 * pinch zoom about the cursor; Space held pans; the shortcuts of the help dialog.
 */
import type { Editor } from "../editor/editor";
import type { PenSample, PointerInput } from "../editor/tools/tool";
import type { ToolBox } from "../editor/toolbox";
import type { SceneDoc } from "../doc/scene";
import { pasteText, takeSelection } from "../editor/clipboard";

export interface Shortcuts {
  save(): void;
  open(): void;
  fit(): void;
  /** The core's scene validation, for pasted text. */
  validate(json: string): SceneDoc;
  /** Play or pause the timeline (a tap of Space, not held to pan). */
  play?(): void;
  /** Add a key at the timeline's time (K). */
  key?(): void;
}

/** Arrow keys nudge by this many canvas pixels, with Shift by the larger step. */
export const NUDGE_PX = 1;
export const NUDGE_SHIFT_PX = 10;

const ARROWS: Record<string, [number, number] | undefined> = {
  ArrowLeft: [-1, 0],
  ArrowRight: [1, 0],
  ArrowUp: [0, -1],
  ArrowDown: [0, 1],
};

export function attachInput(canvas: HTMLCanvasElement, editor: Editor, tool: ToolBox, shortcuts: Shortcuts, coords: HTMLElement): void {
  let space = false;
  /** Whether the canvas was pressed while Space was held: then Space panned, and does not play. */
  let spacePanned = false;
  const toInput = (e: PointerEvent | MouseEvent): PointerInput => {
    const rect = canvas.getBoundingClientRect();
    const sx = e.clientX - rect.left;
    const sy = e.clientY - rect.top;
    const p = editor.toCanvas(sx, sy);
    const input: PointerInput = { sx, sy, x: p.x, y: p.y, button: e.button, shift: e.shiftKey, alt: e.altKey, mod: e.ctrlKey || e.metaKey, space };
    if (e instanceof PointerEvent) {
      input.pointerId = e.pointerId;
      input.pointerType = e.pointerType;
      input.pressure = e.pressure;
      input.tiltX = e.tiltX;
      input.tiltY = e.tiltY;
      input.time = e.timeStamp;
    }
    return input;
  };
  // Every sample of a fast stroke: the browser coalesces moves into one event a frame.
  const coalesced = (e: PointerEvent): PenSample[] => {
    const list = typeof e.getCoalescedEvents === "function" ? e.getCoalescedEvents() : [];
    const rect = canvas.getBoundingClientRect();
    return list.map((c) => {
      const p = editor.toCanvas(c.clientX - rect.left, c.clientY - rect.top);
      return { x: p.x, y: p.y, pressure: c.pressure, tiltX: c.tiltX, tiltY: c.tiltY, time: c.timeStamp };
    });
  };
  // Palm rejection: while a pen is in use, the active tool may ignore touches altogether.
  const rejected = (e: PointerEvent) => e.pointerType === "touch" && tool.rejectsTouch(e.timeStamp);

  // Touch pinch: with two pointers down the gesture zooms and pans, and the tool lets go.
  const touches = new Map<number, { x: number; y: number }>();
  let pinch: { distance: number; x: number; y: number } | null = null;
  const local = (e: PointerEvent) => {
    const rect = canvas.getBoundingClientRect();
    return { x: e.clientX - rect.left, y: e.clientY - rect.top };
  };
  const pinchState = () => {
    const [a, b] = [...touches.values()];
    if (!a || !b) return null;
    return { distance: Math.hypot(a.x - b.x, a.y - b.y), x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
  };

  canvas.addEventListener("pointerdown", (e) => {
    if (space) spacePanned = true;
    canvas.focus();
    if (e.button === 2) return; // the context menu event groups
    if (rejected(e)) return;
    try {
      canvas.setPointerCapture(e.pointerId);
    } catch {
      // A pointer that is no longer active (or a synthetic one) cannot be captured; draw anyway.
    }
    if (e.pointerType === "touch") {
      touches.set(e.pointerId, local(e));
      if (touches.size === 2) {
        tool.cancel();
        pinch = pinchState();
        return;
      }
    }
    if (pinch) return;
    tool.down(toInput(e));
    e.preventDefault();
  });
  canvas.addEventListener("pointermove", (e) => {
    if (rejected(e) && !touches.has(e.pointerId)) return;
    if (touches.has(e.pointerId)) touches.set(e.pointerId, local(e));
    if (pinch) {
      const next = pinchState();
      if (next && pinch.distance > 0) {
        const { zoom, x, y } = editor.camera;
        editor.setCamera({ zoom, x: x + next.x - pinch.x, y: y + next.y - pinch.y });
        editor.zoomAt(next.x, next.y, next.distance / pinch.distance);
        pinch = next;
      }
      return;
    }
    const input = toInput(e);
    input.coalesced = coalesced(e);
    coords.textContent = `${input.x.toFixed(1)}, ${input.y.toFixed(1)} · ${Math.round(editor.camera.zoom * 100)}%`;
    tool.move(input);
    // Say what a press would grab: a point moves, a circle sets a radius.
    if (!space && tool.state === "idle") canvas.style.cursor = tool.cursor(input.x, input.y);
  });
  canvas.addEventListener("pointerleave", () => editor.clearHover());
  const release = (e: PointerEvent) => {
    touches.delete(e.pointerId);
    if (pinch) {
      if (touches.size === 0) pinch = null;
      return true;
    }
    return false;
  };
  canvas.addEventListener("pointerup", (e) => {
    if (rejected(e) && !touches.has(e.pointerId)) return;
    if (release(e) || e.button === 2) return;
    tool.up(toInput(e));
  });
  canvas.addEventListener("pointercancel", (e) => {
    if (rejected(e) && !touches.has(e.pointerId)) return;
    release(e);
    tool.cancel();
  });
  canvas.addEventListener("dblclick", (e) => tool.doubleClick(toInput(e)));
  canvas.addEventListener("contextmenu", (e) => {
    e.preventDefault();
    tool.contextMenu(toInput(e));
  });
  canvas.addEventListener(
    "wheel",
    (e) => {
      e.preventDefault();
      const rect = canvas.getBoundingClientRect();
      // A trackpad pinch arrives as a wheel event with ctrlKey; its deltas are small.
      const speed = e.ctrlKey ? 0.01 : 0.0015;
      const delta = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaY;
      editor.zoomAt(e.clientX - rect.left, e.clientY - rect.top, Math.exp(-delta * speed));
    },
    { passive: false },
  );

  window.addEventListener("keydown", (e) => {
    const target = e.target as HTMLElement | null;
    const typing = target && (target.tagName === "INPUT" || target.tagName === "SELECT" || target.tagName === "TEXTAREA");
    const mod = e.ctrlKey || e.metaKey;
    if (mod && (e.key === "z" || e.key === "Z")) {
      if (typing && target?.getAttribute("type") === "number") return;
      e.preventDefault();
      if (e.shiftKey) editor.redo();
      else editor.undo();
      return;
    }
    if (mod && (e.key === "y" || e.key === "Y")) {
      e.preventDefault();
      editor.redo();
      return;
    }
    if (mod && (e.key === "s" || e.key === "S")) {
      e.preventDefault();
      shortcuts.save();
      return;
    }
    if (mod && (e.key === "o" || e.key === "O")) {
      e.preventDefault();
      shortcuts.open();
      return;
    }
    if (typing) return;
    if (e.code === "Space") {
      if (!space) spacePanned = false;
      space = true;
      canvas.style.cursor = "grab";
      e.preventDefault();
      return;
    }
    if (e.shiftKey && e.code === "Digit1") {
      e.preventDefault();
      shortcuts.fit();
      return;
    }
    if (e.key === "Delete" || e.key === "Backspace") {
      e.preventDefault();
      editor.deleteSelection();
      return;
    }
    if (e.key === "Escape") {
      tool.cancel();
      if (editor.placement) editor.cancelPlacement();
      else editor.select([]);
      return;
    }
    if (mod && !e.altKey) {
      const key = e.key.toLowerCase();
      if (key === "a") {
        e.preventDefault(); // not the page's text
        editor.selectAll();
      } else if (key === "d") {
        e.preventDefault();
        editor.duplicate();
      } else if (e.code === "BracketRight") {
        e.preventDefault();
        editor.reorder(e.shiftKey ? "front" : "forward");
      } else if (e.code === "BracketLeft") {
        e.preventDefault();
        editor.reorder(e.shiftKey ? "back" : "backward");
      }
      return;
    }
    const arrow = ARROWS[e.key];
    if (arrow && !e.altKey) {
      e.preventDefault();
      const step = e.shiftKey ? NUDGE_SHIFT_PX : NUDGE_PX;
      editor.nudge(arrow[0] * step, arrow[1] * step);
      return;
    }
    if (!e.shiftKey && !e.altKey) {
      if (e.key === "1") editor.setView("construction");
      if (e.key === "2") editor.setView("flat");
      if (e.key === "3") editor.setView("diffused");
      if (e.key === "k" || e.key === "K") {
        shortcuts.key?.();
        return;
      }
      const spec = tool.byShortcut(e.key);
      if (spec) tool.use(spec.id);
    }
  });
  // Copy, cut and paste: the system clipboard's own events, so no permission is asked.
  const typingIn = (target: EventTarget | null) => {
    const el = target as HTMLElement | null;
    return !!el && (el.tagName === "INPUT" || el.tagName === "TEXTAREA" || el.isContentEditable);
  };
  for (const kind of ["copy", "cut"] as const) {
    document.addEventListener(kind, (e) => {
      if (typingIn(e.target) || !e.clipboardData) return;
      const text = takeSelection(editor, kind === "cut");
      if (text === null) return;
      e.clipboardData.setData("text/plain", text);
      e.preventDefault();
    });
  }
  document.addEventListener("paste", (e) => {
    if (typingIn(e.target) || !e.clipboardData) return;
    e.preventDefault();
    pasteText(editor, e.clipboardData.getData("text/plain"), shortcuts.validate);
  });
  window.addEventListener("keyup", (e) => {
    if (e.code === "Space") {
      const tapped = space && !spacePanned;
      space = false;
      canvas.style.cursor = "";
      const target = e.target as HTMLElement | null;
      const onControl = target && (target.tagName === "INPUT" || target.tagName === "SELECT" || target.tagName === "TEXTAREA");
      if (tapped && !onControl) shortcuts.play?.();
    }
  });
  window.addEventListener("blur", () => {
    space = false;
    tool.cancel();
  });
}
