/**
 * The control point window (paper Fig. 7): opens at the cursor, sets the point's two radii and
 * two inner colours, with a small button for the two outer colours (none by default), and
 * OK / Cancel. Every change goes to the editor at once, so the circles on the canvas follow.
 */
import type { Editor, PointAttributes } from "../editor/editor";
import { alphaOf, parseRadius, withAlpha, type Pair } from "../doc/scene";
import { byId } from "./dom";

/** A colour input holds `#rrggbb`; the format's alpha, if any, is kept aside. */
function rgbOf(hex: string): string {
  return /^#[0-9a-fA-F]{6}/.test(hex) ? hex.slice(0, 7).toLowerCase() : "#000000";
}

export class PointWindow {
  private readonly form = byId<HTMLFormElement>("point-window");
  private readonly r = [byId<HTMLInputElement>("pw-r0"), byId<HTMLInputElement>("pw-r1")] as const;
  private readonly c = [byId<HTMLInputElement>("pw-c0"), byId<HTMLInputElement>("pw-c1")] as const;
  private readonly a = [byId<HTMLInputElement>("pw-a0"), byId<HTMLInputElement>("pw-a1")] as const;
  private readonly recent = byId("pw-recent");
  private readonly o = [byId<HTMLInputElement>("pw-o0"), byId<HTMLInputElement>("pw-o1")] as const;
  private readonly oOn = [byId<HTMLInputElement>("pw-o0-on"), byId<HTMLInputElement>("pw-o1-on")] as const;
  private readonly outerRow = byId("pw-outer-row");
  private readonly outerButton = byId<HTMLButtonElement>("pw-outer");
  private shownSerial = 0;

  constructor(private readonly editor: Editor) {
    const send = () => this.send();
    for (const input of [...this.r, ...this.c, ...this.a, ...this.o, ...this.oOn]) input.addEventListener("input", send);
    this.o.forEach((input, side) =>
      input.addEventListener("input", () => {
        this.oOn[side as 0 | 1].checked = true;
        this.send();
      }),
    );
    this.outerButton.addEventListener("click", () => {
      this.outerRow.hidden = !this.outerRow.hidden;
      this.outerButton.setAttribute("aria-expanded", String(!this.outerRow.hidden));
    });
    this.form.addEventListener("submit", (e) => {
      e.preventDefault();
      // OK with a field that holds no radius says so and keeps the window open.
      if (this.radius(0) === null || this.radius(1) === null) return;
      editor.confirmPlacement();
    });
    byId("pw-cancel").addEventListener("click", () => editor.cancelPlacement());
    this.form.addEventListener("keydown", (e) => {
      if (e.key === "Escape") {
        e.preventDefault();
        e.stopPropagation();
        editor.cancelPlacement();
      }
      if (e.key === "Enter" && (e.target as HTMLInputElement | null)?.type === "color") {
        // Enter confirms the window, as in the radius fields, instead of opening the picker.
        e.preventDefault();
        this.form.requestSubmit();
      }
      e.stopPropagation(); // typing in the window is not a shortcut
    });
    this.form.addEventListener("pointerdown", (e) => e.stopPropagation());
    editor.subscribe(() => this.sync());
  }

  /** The radius in field `i`, or null (the field marked, the reason on the status line). */
  private radius(i: 0 | 1): number | null {
    const input = this.r[i];
    const parsed = parseRadius(input.value);
    input.setAttribute("aria-invalid", String(!parsed.ok));
    if (parsed.ok) return parsed.value;
    this.editor.say(`Side ${i + 1} radius ${parsed.message}`, true);
    return null;
  }

  private send(): void {
    const placement = this.editor.placement;
    if (!placement) return;
    // A field that holds no valid radius changes nothing until it does.
    const radius = (i: 0 | 1) => this.radius(i) ?? placement.attrs.r[i];
    const attrs: PointAttributes = {
      r: [radius(0), radius(1)],
      color: [withAlpha(this.c[0].value, this.a[0].valueAsNumber), withAlpha(this.c[1].value, this.a[1].valueAsNumber)],
      outer: [this.oOn[0].checked ? this.o[0].value : null, this.oOn[1].checked ? this.o[1].value : null] as Pair<string | null>,
    };
    this.editor.updatePlacement(attrs);
  }

  /** Show, place and fill the window when the editor opens one; hide it when it closes. */
  private sync(): void {
    const placement = this.editor.placement;
    if (!placement) {
      if (!this.form.hidden && this.form.contains(document.activeElement)) {
        // Hand the keyboard back to the canvas, so shortcuts work at once.
        document.getElementById("stage")?.focus();
      }
      this.form.hidden = true;
      this.shownSerial = 0;
      return;
    }
    if (this.shownSerial === placement.serial) return; // open already: the user is editing it
    this.shownSerial = placement.serial;
    this.fill(placement.attrs);
    this.showRecent();
    this.outerRow.hidden = placement.attrs.outer[0] === null && placement.attrs.outer[1] === null;
    this.outerButton.setAttribute("aria-expanded", String(!this.outerRow.hidden));
    this.form.hidden = false;
    this.position(placement.x, placement.y);
    this.r[0].focus();
    this.r[0].select();
  }

  /** The recently confirmed colours as swatches: a click gives side 1 that colour, Shift+click side 2. */
  private showRecent(): void {
    this.recent.replaceChildren(
      ...this.editor.recentColors.map((hex) => {
        const b = document.createElement("button");
        b.type = "button";
        b.className = "swatch";
        b.style.background = rgbOf(hex);
        b.style.opacity = String(Math.max(0.25, alphaOf(hex)));
        b.setAttribute("aria-label", `Recent colour ${hex}`);
        b.title = `${hex}: side 1 (Shift: side 2)`;
        b.addEventListener("click", (e) => {
          const side = e.shiftKey ? 1 : 0;
          this.c[side].value = rgbOf(hex);
          this.a[side].value = String(alphaOf(hex));
          this.send();
        });
        return b;
      }),
    );
  }

  private fill(attrs: PointAttributes): void {
    for (const side of [0, 1] as const) {
      this.r[side].value = String(Math.round(attrs.r[side] * 100) / 100);
      this.r[side].setAttribute("aria-invalid", "false");
      this.c[side].value = rgbOf(attrs.color[side]);
      this.a[side].value = String(alphaOf(attrs.color[side]));
      const outer = attrs.outer[side];
      this.oOn[side].checked = outer !== null;
      this.o[side].value = outer === null ? "#000000" : rgbOf(outer);
    }
  }

  /** Next to the point, kept inside the stage. */
  private position(x: number, y: number): void {
    const { zoom, x: ox, y: oy } = this.editor.camera;
    const wrap = this.form.parentElement;
    const sx = x * zoom + ox;
    const sy = y * zoom + oy;
    const w = this.form.offsetWidth || 260;
    const h = this.form.offsetHeight || 140;
    const maxX = (wrap?.clientWidth ?? 800) - w - 4;
    const maxY = (wrap?.clientHeight ?? 600) - h - 4;
    this.form.style.left = `${Math.max(4, Math.min(maxX, sx + 18))}px`;
    this.form.style.top = `${Math.max(4, Math.min(maxY, sy + 18))}px`;
  }
}
