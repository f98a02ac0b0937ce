/**
 * Canvas and keyboard input: pointer events become tool input in canvas coordinates; wheel and
 * pinch zoom about the cursor; Space held pans; the shortcuts of the help dialog.
 */
import type { Editor } from "../editor/editor";
import type { PointerInput, Tool } from "../editor/tools/tool";
import { hitTest } from "../editor/hit";

export interface Shortcuts {
  save(): void;
  open(): void;
  fit(): void;
}

export function attachInput(canvas: HTMLCanvasElement, editor: Editor, tool: Tool, shortcuts: Shortcuts, coords: HTMLElement): void {
  let space = false;
  const toInput = (e: PointerEvent | MouseEvent): PointerInput => {
    const rect = canvas.getBoundingClientRect();
    const sx = e.clientX - rect.left;
    const sy = e.clientY - rect.top;
    const p = editor.toCanvas(sx, sy);
    return { sx, sy, x: p.x, y: p.y, button: e.button, shift: e.shiftKey || e.ctrlKey || e.metaKey, space };
  };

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
    canvas.focus();
    if (e.button === 2) return; // the context menu event groups
    canvas.setPointerCapture(e.pointerId);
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
    coords.textContent = `${input.x.toFixed(1)}, ${input.y.toFixed(1)} · ${Math.round(editor.camera.zoom * 100)}%`;
    tool.move(input);
    if (!space && tool.state === "idle") {
      // Say what a press would grab: a point moves, a circle sets a radius.
      const hit = hitTest(editor, input.x, input.y);
      canvas.style.cursor = hit?.kind === "point" ? "move" : hit ? "ew-resize" : "";
    }
  });
  const release = (e: PointerEvent) => {
    touches.delete(e.pointerId);
    if (pinch) {
      if (touches.size === 0) pinch = null;
      return true;
    }
    return false;
  };
  canvas.addEventListener("pointerup", (e) => {
    if (release(e) || e.button === 2) return;
    tool.up(toInput(e));
  });
  canvas.addEventListener("pointercancel", (e) => {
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
    if (!mod && !e.shiftKey && !e.altKey) {
      if (e.key === "1") editor.setView("construction");
      if (e.key === "2") editor.setView("flat");
      if (e.key === "3") editor.setView("diffused");
    }
  });
  window.addEventListener("keyup", (e) => {
    if (e.code === "Space") {
      space = false;
      canvas.style.cursor = "";
    }
  });
  window.addEventListener("blur", () => {
    space = false;
    tool.cancel();
  });
}
