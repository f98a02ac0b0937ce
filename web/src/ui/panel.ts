/**
 * The side panel: the list of strokes (click to select, Shift/Ctrl-click to add), the selected
 * stroke's caps, degree, colour mode and outline mode, and squash & stretch of the selection.
 */
import type { Editor } from "../editor/editor";
import { capOfShape, strokeCaps, type CapShape, type ColorMode, type OutlineMode, formatRules, minimumPoints } from "../doc/scene";
import type { Core } from "../core/types";
import { SquashSession, type DeformSettings } from "../editor/squash";
import type { Stage } from "../view/stage";
import { byId } from "./dom";
import { messageOf } from "../util/errors";

const areaText = (a: number) => (Number.isFinite(a) ? a.toFixed(1) : "—");

/** The stroke list's row height and its greatest height (style.css), and rows kept beyond view. */
const LIST_ROW_PX = 26;
const LIST_MAX_PX = 220;
const LIST_OVERSCAN = 10;

export class Panel {
  private readonly list = byId<HTMLUListElement>("stroke-list");
  private readonly props = byId("stroke-props");
  private readonly deformSection = byId("deform");
  private readonly capStart = byId<HTMLSelectElement>("cap-start");
  private readonly capEnd = byId<HTMLSelectElement>("cap-end");
  private readonly degree = byId<HTMLSelectElement>("degree");
  private readonly colorMode = byId<HTMLSelectElement>("color-mode");
  private readonly outlineMode = byId<HTMLSelectElement>("outline-mode");
  private readonly factor = byId<HTMLInputElement>("deform-factor");
  private readonly factorValue = byId<HTMLOutputElement>("deform-factor-value");
  /** What the list's visible rows show, so that an unchanged window is not rebuilt. */
  private listedKey = "";
  /** Squash & stretch from the rest shape. */
  readonly squash: SquashSession;
  /** A slider drag (one undo step) is in progress. */
  private dragging = false;

  constructor(
    private readonly editor: Editor,
    private readonly core: Core,
    private readonly stage: Stage,
  ) {
    const selected = () => this.single();
    this.capStart.addEventListener("change", () => {
      const s = selected();
      if (s) editor.setStroke(s.id, { start: capOfShape(this.capStart.value as CapShape, strokeCaps(s).start) });
    });
    this.capEnd.addEventListener("change", () => {
      const s = selected();
      if (s) editor.setStroke(s.id, { end: capOfShape(this.capEnd.value as CapShape, strokeCaps(s).end) });
    });
    for (const end of ["start", "end"] as const) {
      const input = byId<HTMLInputElement>(`cap-${end}-length`);
      input.addEventListener("change", () => {
        const s = selected();
        const length = input.valueAsNumber;
        if (!s) return;
        if (!(Number.isFinite(length) && length > 0 && length <= 100)) {
          editor.say(`A pointed cap's length is a number above 0 and at most 100 (end radii), not ${input.value}`, true);
          return;
        }
        editor.setStroke(s.id, { [end]: { shape: "point", length } });
      });
    }
    this.degree.addEventListener("change", () => {
      const s = selected();
      if (s && !editor.setStroke(s.id, { degree: Number(this.degree.value) })) this.degree.value = String(s.degree);
    });
    this.colorMode.addEventListener("change", () => {
      const s = selected();
      if (s) editor.setStroke(s.id, { colorMode: this.colorMode.value as ColorMode });
    });
    this.outlineMode.addEventListener("change", () => {
      const s = selected();
      if (s) editor.setStroke(s.id, { outlineMode: this.outlineMode.value as OutlineMode });
    });
    byId("group").addEventListener("click", () => editor.group());
    byId("delete").addEventListener("click", () => editor.deleteSelection());
    byId<HTMLInputElement>("lock-mode").addEventListener("change", (e) => {
      editor.setLockMode((e.target as HTMLInputElement).checked);
      editor.say(editor.lockMode ? "Lock mode: click a circle to lock that radius, a point to fix it" : "Lock mode off");
    });

    this.squash = new SquashSession(editor, core);
    byId("deform-apply").addEventListener("click", () => {
      this.squash.apply();
      this.showFactor();
    });
    byId("deform-reset").addEventListener("click", () => {
      this.squash.reset();
      this.showFactor();
    });
    byId("clear-locks").addEventListener("click", () => editor.clearLocks());
    this.factor.addEventListener("pointerdown", () => this.beginDeform());
    this.factor.addEventListener("keydown", (e) => {
      if (/^(Arrow|Page|Home|End)/.test(e.key)) this.beginDeform();
    });
    this.factor.addEventListener("input", () => this.deform());
    this.factor.addEventListener("change", () => this.endDeform());
    editor.subscribe(() => this.sync());
    // Only the rows in view exist (see `syncList`): scrolling shows others.
    let scrollQueued = false;
    this.list.addEventListener("scroll", () => {
      if (scrollQueued) return;
      scrollQueued = true;
      requestAnimationFrame(() => {
        scrollQueued = false;
        this.syncList();
      });
    });
    this.sync();
  }

  /**
   * The stroke list, virtualised: rows of a fixed height (`LIST_ROW_PX`), of which only those in
   * the scrolled window (and `LIST_OVERSCAN` on either side) are in the page, between two
   * spacers of the height of the rows left out. A thousand strokes cost as much as thirty.
   */
  private syncList(): void {
    const editor = this.editor;
    const strokes = editor.scene.strokes;
    const rowsInView = Math.ceil((this.list.clientHeight || LIST_MAX_PX) / LIST_ROW_PX);
    const first = Math.max(0, Math.floor(this.list.scrollTop / LIST_ROW_PX) - LIST_OVERSCAN);
    const last = Math.min(strokes.length, first + rowsInView + 2 * LIST_OVERSCAN);
    const shown = strokes.slice(first, last);
    const key = JSON.stringify([
      strokes.length,
      first,
      shown.map((s) => [s.id, s.parent ?? null, s.points.length, editor.selection.has(s.id), s.hidden === true, s.locked === true]),
    ]);
    if (key === this.listedKey) return;
    this.listedKey = key;
    const spacer = (rows: number) => {
      const li = document.createElement("li");
      li.className = "spacer";
      li.setAttribute("aria-hidden", "true");
      li.style.height = `${rows * LIST_ROW_PX}px`;
      return li;
    };
    const rows = shown.map((s, i) => this.listItem(s.id, s.parent, s.points.length, first + i));
    this.list.replaceChildren(spacer(first), ...rows, spacer(strokes.length - last));
  }

  /**
   * One row of the stroke list: a checkbox (select, adds), the id as a text field (rename),
   * hide and lock toggles; rows can be dragged to change the drawing order.
   */
  private listItem(id: string, parent: string | undefined, points: number, index: number): HTMLLIElement {
    const editor = this.editor;
    const li = document.createElement("li");
    li.className = editor.selection.has(id) ? "selected" : "";
    li.draggable = true;
    li.dataset.stroke = id;
    li.setAttribute("aria-label", `Stroke ${id}`);
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = editor.selection.has(id);
    box.setAttribute("aria-label", `Select stroke ${id}`);
    // A checkbox list: each click adds or removes that stroke.
    box.addEventListener("change", () => editor.select([id], true));
    const name = document.createElement("input");
    name.type = "text";
    name.value = id;
    name.className = "stroke-name";
    name.setAttribute("aria-label", `Name of stroke ${id}`);
    name.addEventListener("change", () => {
      if (!editor.renameStroke(id, name.value)) name.value = id;
    });
    name.addEventListener("keydown", (e) => {
      if (e.key === "Escape") {
        name.value = id;
        name.blur();
      } else if (e.key === "Enter") name.blur();
    });
    const info = document.createElement("span");
    info.className = "hint";
    info.textContent = `${parent ? `in ${parent} · ` : ""}${points} pts`;
    const toggle = (on: boolean, label: string, text: string, act: () => void) => {
      const b = document.createElement("button");
      b.type = "button";
      b.className = "small";
      b.textContent = text;
      b.setAttribute("aria-label", label);
      b.setAttribute("aria-pressed", String(on));
      b.addEventListener("click", act);
      return b;
    };
    const hidden = editor.hidden.has(id);
    const locked = editor.locked.has(id);
    li.append(
      box,
      name,
      info,
      toggle(hidden, `Hide stroke ${id}`, hidden ? "shown: no" : "hide", () => editor.setHidden(id, !hidden)),
      toggle(locked, `Lock stroke ${id}`, locked ? "locked" : "lock", () => editor.setLocked(id, !locked)),
    );
    li.addEventListener("dragstart", (e) => {
      e.dataTransfer?.setData("application/x-xbsc-stroke", id);
      if (e.dataTransfer) e.dataTransfer.effectAllowed = "move";
    });
    li.addEventListener("dragover", (e) => {
      if (e.dataTransfer?.types.includes("application/x-xbsc-stroke")) e.preventDefault();
    });
    li.addEventListener("drop", (e) => {
      const dragged = e.dataTransfer?.getData("application/x-xbsc-stroke");
      if (!dragged) return;
      e.preventDefault();
      editor.moveStrokeTo(dragged, index);
    });
    return li;
  }

  private single() {
    if (this.editor.selection.size !== 1) return undefined;
    const [id] = this.editor.selection;
    return id === undefined ? undefined : this.editor.stroke(id);
  }

  private beginDeform(): void {
    if (this.dragging || this.editor.selection.size === 0) return;
    this.dragging = true;
    // Bring the rest shape up to date before the gesture starts.
    void this.squash.rest;
    this.editor.beginGesture();
  }

  /** The panel's deformation settings besides the factor. */
  settings(): DeformSettings {
    const num = (id: string, fallback: number) => {
      const v = byId<HTMLInputElement>(id).valueAsNumber;
      return Number.isFinite(v) ? v : fallback;
    };
    return {
      axisDegrees: Number(byId<HTMLSelectElement>("deform-axis").value),
      method: byId<HTMLSelectElement>("deform-method").value === "annealing" ? "annealing" : "exact",
      mode: byId<HTMLSelectElement>("deform-mode").value === "skeleton" ? "skeleton" : "classic",
      iterations: Math.round(num("deform-iterations", 200)),
      rate: num("deform-rate", 0.02),
    };
  }

  /** The rest shape deformed by the slider's factor. */
  private deform(): void {
    const factor = this.factor.valueAsNumber;
    this.beginDeform();
    this.squash.setFactor(factor, this.settings());
    this.showFactor();
  }

  private endDeform(): void {
    if (!this.dragging) return;
    this.dragging = false;
    this.editor.endGesture();
  }

  /** Show the squash session's factor on the slider (the timeline sets it to a track's). */
  refreshFactor(): void {
    if (!this.dragging) this.showFactor();
  }

  private showFactor(): void {
    const f = this.squash.factor;
    if (document.activeElement !== this.factor || !this.dragging) this.factor.value = String(f);
    this.factorValue.value = f.toFixed(2);
    byId<HTMLOutputElement>("area-before").value = areaText(this.squash.areas.before);
    byId<HTMLOutputElement>("area-after").value = areaText(this.squash.areas.after);
  }

  private sync(): void {
    const editor = this.editor;
    // A new selection or an outside edit starts from a new rest shape, the slider at 1.00.
    if (!this.dragging && editor.selection.size > 0) {
      void this.squash.rest;
      this.showFactor();
    }
    this.syncList();
    const n = editor.pending.length;
    const need = minimumPoints(formatRules().defaultDegree) - n;
    byId("pending-info").textContent =
      n === 0 ? "Click the canvas to place control points." : need > 0 ? `${n} ungrouped point(s): ${need} more for a stroke.` : `${n} ungrouped points: right-click to make a stroke.`;

    const s = this.single();
    this.props.hidden = !s;
    if (s) {
      byId("props-id").textContent = s.id;
      const caps = strokeCaps(s);
      this.capStart.value = caps.start.shape;
      this.capEnd.value = caps.end.shape;
      for (const [end, cap] of [["start", caps.start], ["end", caps.end]] as const) {
        byId(`cap-${end}-length-row`).hidden = cap.shape !== "point";
        const input = byId<HTMLInputElement>(`cap-${end}-length`);
        if (cap.shape === "point" && document.activeElement !== input) input.value = String(cap.length ?? 1);
      }
      this.degree.value = String(s.degree);
      this.colorMode.value = s.colorMode ?? "linear";
      this.outlineMode.value = s.outlineMode ?? "exact";
      const g = this.stage.geometry.get(editor.scene, s);
      byId<HTMLOutputElement>("stroke-area").value = g instanceof Error ? "—" : areaText(g.meshArea);
    }
    this.deformSection.hidden = editor.selection.size === 0;
    (byId("delete") as HTMLButtonElement).disabled = editor.selection.size === 0 && n === 0;
  }
}
