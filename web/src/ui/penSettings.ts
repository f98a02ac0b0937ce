/**
 * The side panel's Pen section: the Pen tool's tolerance, width range, pressure mode and taper
 * (`editor.pen`). A value the fit could not use is refused with a message and shown as it was.
 */
import type { Editor } from "../editor/editor";
import type { PenPressure, PenSettings } from "../editor/freehand";
import { byId } from "./dom";

export function mountPenSettings(editor: Editor): void {
  const tolerance = byId<HTMLInputElement>("pen-tolerance");
  const min = byId<HTMLInputElement>("pen-width-min");
  const max = byId<HTMLInputElement>("pen-width-max");
  const pressure = byId<HTMLSelectElement>("pen-pressure");
  const taper = byId<HTMLInputElement>("pen-taper");
  const show = (s: PenSettings) => {
    tolerance.value = String(s.tolerance);
    min.value = String(s.width[0]);
    max.value = String(s.width[1]);
    pressure.value = s.pressure;
    taper.value = s.taper === null ? "" : String(s.taper);
  };
  const change = (patch: Partial<PenSettings>) => {
    if (!editor.setPenSettings(patch)) show(editor.pen);
  };
  tolerance.addEventListener("change", () => change({ tolerance: tolerance.valueAsNumber }));
  const width = () => change({ width: [min.valueAsNumber, max.valueAsNumber] });
  min.addEventListener("change", width);
  max.addEventListener("change", width);
  pressure.addEventListener("change", () => change({ pressure: pressure.value as PenPressure }));
  taper.addEventListener("change", () => change({ taper: taper.value.trim() === "" ? null : taper.valueAsNumber }));
  show(editor.pen);
}
