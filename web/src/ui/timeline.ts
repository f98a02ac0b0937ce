/**
 * The timeline panel: play/pause (Space, or the Play button), a scrubber, the time, fps and
 * duration, one lane per track with its keys as diamonds (drag to move in time, click to pick,
 * then an easing or Delete key), Add key (K), onion skin, and export (GIF and APNG from the
 * core, WebM from the browser's MediaRecorder).
 *
 * The editor shows and edits the pose at the timeline's time (`Editor.setTime`); every key edit
 * here is one undo step.
 */
import type { Editor } from "../editor/editor";
import type { Core, RenderMode } from "../core/types";
import type { Stage } from "../view/stage";
import type { Panel } from "./panel";
import type { SceneDoc } from "../doc/scene";
import {
  type AnimationDoc,
  type EasingDoc,
  type TimelineRow,
  EASING_NAMES,
  SAME_TIME,
  deformTrackOf,
  deleteRowKey,
  easeRowKey,
  formatTime,
  isDeformTrack,
  keyDeformation,
  keyPoints,
  moveRowKey,
  newAnimation,
  rowKeyEasing,
  timelineRows,
} from "../doc/animation";
import { byId, download } from "./dom";
import { messageOf } from "../util/errors";

/** Pointer travel (px) before a press on a diamond becomes a drag. */
const DRAG_SLOP_PX = 3;

export class Timeline {
  /** The key picked for the easing menu and Delete key: a row's keys at a time. */
  picked: { row: number; time: number } | null = null;
  private playing = false;
  private playStart = 0;
  private playFrom = 0;
  private frameRequest = 0;
  private shownAnimation: AnimationDoc | undefined | null = null;
  private shownTime = Number.NaN;
  private shownSelection: ReadonlySet<string> | null = null;
  private readonly play = byId<HTMLButtonElement>("tl-play");
  private readonly timeOut = byId<HTMLOutputElement>("tl-time");
  private readonly scrub = byId<HTMLInputElement>("tl-scrub");
  private readonly fps = byId<HTMLInputElement>("tl-fps");
  private readonly duration = byId<HTMLInputElement>("tl-duration");
  private readonly loop = byId<HTMLInputElement>("tl-loop");
  private readonly easing = byId<HTMLSelectElement>("tl-easing");
  private readonly deleteKey = byId<HTMLButtonElement>("tl-delete-key");
  private readonly onion = byId<HTMLInputElement>("tl-onion");
  private readonly tracks = byId<HTMLDivElement>("tl-tracks");

  constructor(
    private readonly editor: Editor,
    private readonly core: Core,
    private readonly stage: Stage,
    private readonly panel: Panel,
  ) {
    this.play.addEventListener("click", () => this.togglePlay());
    this.scrub.addEventListener("input", () => this.seek(this.scrub.valueAsNumber));
    this.fps.addEventListener("change", () => this.setTiming({ fps: this.fps.valueAsNumber }));
    this.duration.addEventListener("change", () => this.setTiming({ duration: this.duration.valueAsNumber }));
    this.loop.addEventListener("change", () => this.setTiming({ loop: this.loop.checked }));
    byId("tl-add-key").addEventListener("click", () => this.addKey());
    this.easing.addEventListener("change", () => this.setEasing(this.easing.value));
    this.deleteKey.addEventListener("click", () => this.deletePicked());
    this.onion.addEventListener("change", () => this.updateOnion());
    byId("tl-export-gif").addEventListener("click", () => this.exportCore("gif"));
    byId("tl-export-apng").addEventListener("click", () => this.exportCore("apng"));
    byId("tl-export-webm").addEventListener("click", () => void this.exportWebm());
    // The squash slider keys the factor of a deformation track of the selection.
    panel.squash.keyed = (factor) => this.keySquash(factor, false);
    editor.subscribe(() => this.sync());
    this.sync();
  }

  private get animation(): AnimationDoc | undefined {
    return this.editor.document.scene.animation;
  }

  /** The animation's timing, or a new animation's when there is none yet. */
  private get timing(): AnimationDoc {
    return this.animation ?? newAnimation();
  }

  // ---- time ----

  /** Go to `t` seconds, on a frame of the animation. */
  seek(t: number): void {
    const { fps, duration } = this.timing;
    const frame = Math.round(Math.min(duration, Math.max(0, Number.isFinite(t) ? t : 0)) * fps);
    this.editor.setTime(frame / fps);
  }

  togglePlay(): void {
    if (this.playing) this.pause();
    else this.start();
  }

  private start(): void {
    if (this.playing) return;
    const { duration } = this.timing;
    this.playing = true;
    // A one-shot animation at its end plays again from the start.
    this.playFrom = this.editor.time >= duration - SAME_TIME && !this.timing.loop ? 0 : this.editor.time;
    this.playStart = performance.now();
    this.play.textContent = "❚❚";
    this.play.setAttribute("aria-label", "Pause");
    const step = () => {
      if (!this.playing) return;
      const { fps, duration: d, loop } = this.timing;
      let t = this.playFrom + (performance.now() - this.playStart) / 1000;
      if (loop) t %= d;
      else if (t >= d) {
        this.seek(d);
        this.pause();
        return;
      }
      this.editor.setTime(Math.floor(t * fps + 1e-9) / fps);
      this.frameRequest = requestAnimationFrame(step);
    };
    this.frameRequest = requestAnimationFrame(step);
  }

  pause(): void {
    if (!this.playing) return;
    this.playing = false;
    cancelAnimationFrame(this.frameRequest);
    this.play.textContent = "▶";
    this.play.setAttribute("aria-label", "Play");
  }

  get isPlaying(): boolean {
    return this.playing;
  }

  // ---- keys ----

  private commit(animation: AnimationDoc, message: string): void {
    this.editor.setAnimation(animation, message);
  }

  /**
   * A new fps, duration or loop: the duration goes to the nearest whole frame (the format wants
   * a whole number of them), and the core checks the result (the fps and duration ranges, keys
   * after the end) and names what is wrong.
   */
  private setTiming(change: Partial<Pick<AnimationDoc, "fps" | "duration" | "loop">>): void {
    const next = { ...this.timing, ...change };
    const frames = Math.max(1, Math.round(next.duration * next.fps));
    const duration = Number.isFinite(frames) && next.fps > 0 ? frames / next.fps : next.duration;
    const animation = { ...next, duration };
    try {
      this.core.normalizeScene(JSON.stringify({ ...this.editor.document.scene, version: 2, animation }));
    } catch (e) {
      this.editor.say(messageOf(e), true);
      this.showTiming();
      return;
    }
    const rounded = Math.abs(duration - next.duration) > 1e-9 ? ` (${frames} frames: ${formatTime(duration)})` : "";
    this.commit(animation, `Animation: ${next.fps} fps, ${formatTime(duration)}${next.loop ? ", looping" : ""}${rounded}`);
    this.showTiming();
  }

  /** The document's fps, duration and loop in their fields, the one just typed into too. */
  private showTiming(): void {
    const { fps, duration, loop } = this.timing;
    this.fps.value = String(fps);
    this.duration.value = String(Number(duration.toFixed(6)));
    this.loop.checked = loop ?? false;
  }

  /**
   * Add key (K): the squash factor of the selected strokes when the slider is off 1 or they
   * have a deformation track; else the pose (x, y, r1, r2) of the picked control points, or of
   * every point of the selected strokes.
   */
  addKey(): void {
    const editor = this.editor;
    if (editor.selection.size === 0) {
      editor.say("Select strokes (or control points) to key them at this time", true);
      return;
    }
    const squash = this.panel.squash;
    if (squash.factor !== 1 || this.deformTrackOfSelection() >= 0) {
      this.keySquash(squash.factor, true);
      return;
    }
    const refs =
      editor.selectedPoints.length > 0
        ? editor.selectedPoints
        : [...editor.selection].flatMap((id) => (editor.stroke(id)?.points ?? []).map((_, index) => ({ stroke: id, index })));
    const animation = keyPoints(this.timing, editor.scene, refs, editor.time);
    this.commit(animation, `Keyed ${refs.length} control point${refs.length === 1 ? "" : "s"} at ${formatTime(editor.time)}`);
  }

  /** The selection's deformation track's factor at the current time, on the squash slider. */
  private showTrackFactor(): void {
    const track = this.deformTrackOfSelection();
    if (track < 0) return;
    const animation = this.animation!;
    const nth = animation.tracks.slice(0, track).filter(isDeformTrack).length;
    try {
      const factor = this.core.factorsAt(this.editor.document.scene, this.editor.time)[nth];
      if (factor === undefined) return;
      this.panel.squash.factor = factor;
      this.panel.refreshFactor();
    } catch {
      // The pose's own error is on the status line already.
    }
  }

  private deformTrackOfSelection(): number {
    const animation = this.animation;
    return animation ? deformTrackOf(animation, this.editor.selection) : -1;
  }

  /**
   * Key `factor` on the selection's deformation track at the current time (a new track when
   * `create` and there is none). The slider's own deformation of the rest shape is undone, as
   * the track now deforms it. False when the selection has no track and none is made.
   */
  private keySquash(factor: number, create: boolean): boolean {
    const editor = this.editor;
    if (!create && this.deformTrackOfSelection() < 0) return false;
    const axis = this.panel.settings().axisDegrees;
    const animation = keyDeformation(this.timing, [...editor.selection], axis, factor, editor.time);
    const squash = this.panel.squash;
    const inGesture = editor.inGesture;
    if (!inGesture) editor.beginGesture();
    if (squash.factor !== 1 && create) squash.reset();
    this.commit(animation, `Keyed squash ${factor.toFixed(2)} of ${[...editor.selection].join(", ")} at ${formatTime(editor.time)}`);
    if (!inGesture) editor.endGesture();
    return true;
  }

  private rows(): TimelineRow[] {
    const animation = this.animation;
    return animation ? timelineRows(animation) : [];
  }

  private setEasing(value: string): void {
    const picked = this.picked;
    const animation = this.animation;
    const row = picked && this.rows()[picked.row];
    if (!picked || !animation || !row) return;
    if (!(EASING_NAMES as readonly string[]).includes(value)) return;
    this.commit(easeRowKey(animation, row, picked.time, value as EasingDoc), `Key at ${formatTime(picked.time)} of ${row.label}: ${value}`);
  }

  deletePicked(): void {
    const picked = this.picked;
    const animation = this.animation;
    const row = picked && this.rows()[picked.row];
    if (!picked || !animation || !row) return;
    this.picked = null;
    this.commit(deleteRowKey(animation, row, picked.time), `Deleted the key at ${formatTime(picked.time)} of ${row.label}`);
  }

  // ---- drawing the panel ----

  private sync(): void {
    const editor = this.editor;
    const { fps, duration, loop } = this.timing;
    const time = editor.time;
    this.timeOut.value = formatTime(time);
    this.scrub.max = String(duration);
    this.scrub.step = String(1 / fps);
    if (document.activeElement !== this.scrub) this.scrub.value = String(time);
    const animation = this.animation;
    if (editor.selection !== this.shownSelection || time !== this.shownTime) {
      this.shownSelection = editor.selection;
      // Not on every frame of playback: the slider is not used while playing.
      if (!editor.inGesture && !this.playing) this.showTrackFactor();
    }
    if (animation !== this.shownAnimation) {
      // Not into a field being typed in (its change event shows the result).
      if (document.activeElement !== this.fps) this.fps.value = String(fps);
      if (document.activeElement !== this.duration) this.duration.value = String(Number(duration.toFixed(6)));
      this.loop.checked = loop ?? false;
      this.shownAnimation = animation;
      this.shownTime = time;
      this.drawTracks();
      this.updateOnion();
    } else if (time !== this.shownTime) {
      // Only the playhead moves.
      this.shownTime = time;
      for (const head of this.tracks.querySelectorAll<HTMLElement>(".tl-head")) head.style.left = `${(100 * time) / duration}%`;
      this.updateOnion();
    }
    const rows = this.rows();
    const picked = this.picked && rows[this.picked.row]?.times.some((t) => Math.abs(t - this.picked!.time) <= SAME_TIME) ? this.picked : null;
    this.picked = picked;
    this.easing.disabled = picked === null;
    this.deleteKey.disabled = picked === null;
    if (picked && animation) {
      const easing = rowKeyEasing(animation, rows[picked.row]!, picked.time);
      this.easing.value = typeof easing === "string" ? easing : "custom";
    }
  }

  private drawTracks(): void {
    const rows = this.rows();
    const { duration } = this.timing;
    const at = (t: number) => `${(100 * t) / duration}%`;
    if (rows.length === 0) {
      const empty = document.createElement("p");
      empty.className = "empty";
      empty.textContent = "No keys yet: select a stroke and press K (or move the squash slider and press K) to key it here.";
      this.tracks.replaceChildren(empty);
      return;
    }
    this.tracks.replaceChildren(
      ...rows.map((row, index) => {
        const el = document.createElement("div");
        el.className = "tl-row";
        const label = document.createElement("span");
        label.className = "tl-label";
        label.textContent = row.label;
        label.title = row.label;
        const lane = document.createElement("div");
        lane.className = "tl-lane";
        lane.setAttribute("aria-label", `Track ${row.label}`);
        lane.addEventListener("pointerdown", (e) => {
          if (e.target !== lane) return;
          const box = lane.getBoundingClientRect();
          this.seek(((e.clientX - box.left) / box.width) * duration);
        });
        const head = document.createElement("div");
        head.className = "tl-head";
        head.style.left = at(this.editor.time);
        lane.append(head);
        for (const time of row.times) lane.append(this.diamond(index, row, time, at(time)));
        el.append(label, lane);
        return el;
      }),
    );
  }

  private diamond(rowIndex: number, row: TimelineRow, time: number, left: string): HTMLButtonElement {
    const key = document.createElement("button");
    key.type = "button";
    key.className = "tl-key";
    const picked = this.picked && this.picked.row === rowIndex && Math.abs(this.picked.time - time) <= SAME_TIME;
    if (picked) key.classList.add("selected");
    key.style.left = left;
    key.setAttribute("aria-label", `Key of ${row.label} at ${formatTime(time)}`);
    key.addEventListener("pointerdown", (e) => {
      e.preventDefault();
      e.stopPropagation();
      const lane = key.parentElement!;
      const box = lane.getBoundingClientRect();
      const startX = e.clientX;
      let dragged = false;
      key.setPointerCapture(e.pointerId);
      const { fps, duration } = this.timing;
      const toTime = (clientX: number) => Math.round(Math.min(1, Math.max(0, (clientX - box.left) / box.width)) * duration * fps) / fps;
      const move = (m: PointerEvent) => {
        if (!dragged && Math.abs(m.clientX - startX) < DRAG_SLOP_PX) return;
        dragged = true;
        key.style.left = `${(100 * toTime(m.clientX)) / duration}%`;
      };
      const up = (u: PointerEvent) => {
        key.removeEventListener("pointermove", move);
        key.removeEventListener("pointerup", up);
        key.removeEventListener("pointercancel", up);
        const animation = this.animation;
        if (!animation) return;
        if (!dragged || u.type === "pointercancel") {
          this.picked = { row: rowIndex, time };
          this.seek(time);
          this.shownAnimation = null;
          this.sync();
          return;
        }
        const out = moveRowKey(animation, row, time, toTime(u.clientX));
        if (!out.ok) {
          this.editor.say(out.message, true);
          this.shownAnimation = null;
          this.sync();
          return;
        }
        this.picked = { row: rowIndex, time: out.time };
        this.commit(out.animation, `Moved the key of ${row.label} from ${formatTime(time)} to ${formatTime(out.time)}`);
      };
      key.addEventListener("pointermove", move);
      key.addEventListener("pointerup", up);
      key.addEventListener("pointercancel", up);
    });
    return key;
  }

  /** The previous and next frames, faint, under the construction lines. */
  private updateOnion(): void {
    const scene = this.editor.document.scene;
    if (!this.onion.checked || !this.animation || this.animation.tracks.length === 0) {
      this.stage.setOnion([]);
      return;
    }
    const { fps, duration, loop } = this.animation;
    const frames: SceneDoc[] = [];
    for (const dt of [-1 / fps, 1 / fps]) {
      let t = this.editor.time + dt;
      if (loop) t = ((t % duration) + duration) % duration;
      if (t < -SAME_TIME || t > duration + SAME_TIME) continue;
      try {
        frames.push(this.core.sceneAt(scene, t));
      } catch {
        // A frame the core refuses has nothing to show; the status line names the error.
      }
    }
    this.stage.setOnion(frames);
  }

  // ---- export ----

  private fileBase(): string {
    return "animation";
  }

  private exportMode(): RenderMode {
    return this.editor.view === "diffused" ? "diffuse" : "flat";
  }

  private exportCore(format: "gif" | "apng"): void {
    const scene = this.editor.document.scene;
    if (!scene.animation) {
      this.editor.say("Nothing to export: key something first (K)", true);
      return;
    }
    try {
      const bytes = this.core.exportAnimation(scene, format, this.exportMode());
      download(`${this.fileBase()}.${format === "gif" ? "gif" : "png"}`, bytes as Uint8Array<ArrayBuffer>, format === "gif" ? "image/gif" : "image/apng");
      this.editor.say(`Exported ${format.toUpperCase()}: ${this.core.frameTimes(scene).length} frames, ${(bytes.length / 1024).toFixed(0)} KiB`);
    } catch (e) {
      this.editor.say(`Export ${format.toUpperCase()}: ${messageOf(e)}`, true);
    }
  }

  /** WebM through the browser's MediaRecorder: frames drawn at the animation's pace. */
  private async exportWebm(): Promise<void> {
    const scene = this.editor.document.scene;
    const animation = scene.animation;
    if (!animation) {
      this.editor.say("Nothing to export: key something first (K)", true);
      return;
    }
    if (typeof MediaRecorder === "undefined") {
      this.editor.say("This browser has no MediaRecorder: export GIF or APNG instead", true);
      return;
    }
    const canvas = document.createElement("canvas");
    canvas.width = scene.canvas.width;
    canvas.height = scene.canvas.height;
    const ctx = canvas.getContext("2d");
    if (!ctx) return;
    try {
      const times = this.core.frameTimes(scene);
      const stream = canvas.captureStream(animation.fps);
      const recorder = new MediaRecorder(stream, { mimeType: "video/webm" });
      const chunks: Blob[] = [];
      recorder.ondataavailable = (e) => chunks.push(e.data);
      const done = new Promise<void>((resolve) => (recorder.onstop = () => resolve()));
      const draw = (t: number) => {
        const picture = this.core.render(this.core.sceneAt(scene, t), this.exportMode(), 1);
        ctx.putImageData(new ImageData(new Uint8ClampedArray(picture.pixels), picture.width, picture.height), 0, 0);
      };
      draw(times[0] ?? 0);
      recorder.start();
      for (const t of times) {
        draw(t);
        await new Promise((r) => setTimeout(r, 1000 / animation.fps));
      }
      recorder.stop();
      await done;
      download(`${this.fileBase()}.webm`, new Blob(chunks, { type: "video/webm" }), "video/webm");
      this.editor.say(`Exported WebM: ${times.length} frames`);
    } catch (e) {
      this.editor.say(`Export WebM: ${messageOf(e)}`, true);
    }
  }
}

