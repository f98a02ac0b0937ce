/**
 * Scenes sent to a worker, or from a worker to its partner, as edits of the last one sent where
 * they are: each frame of a drag sends its scene, and the structured copy of a thousand strokes
 * costs the sender's thread some milliseconds (and the receiver's as many), where the one stroke
 * dragged costs nothing. Messages on one port arrive in the order sent, so the receiver always
 * has the scene an edit was made from.
 */
import type { SceneDoc, StrokeDoc } from "../doc/scene";
import { replacedAt } from "../doc/edit";

/**
 * A scene as sent: whole, or as the scene of the sender's last message with the strokes at
 * some indices replaced (its other fields whole).
 */
export type SceneMessage = { whole: SceneDoc } | { fields: Omit<SceneDoc, "strokes">; replaced: Array<[number, StrokeDoc]> };

/** The sending side of a port: what it last sent. */
export class SceneSender {
  private sent: SceneDoc | null = null;
  /** How many messages sent their scene whole (the e2e test of a drag counts them). */
  wholeScenes = 0;

  /**
   * `scene` as the strokes that replace some of the last scene's (a drag's, an edit's, up to a
   * quarter of them), or whole.
   */
  message(scene: SceneDoc): SceneMessage {
    const last = this.sent;
    this.sent = scene;
    const replaced = last ? replacedAt(last, scene) : null;
    if (!replaced || replaced.length > Math.max(1, scene.strokes.length / 4)) {
      this.wholeScenes++;
      return { whole: scene };
    }
    const { strokes: _strokes, ...fields } = scene;
    return { fields, replaced };
  }
}

/** The receiving side of a port: the scene of each message, taken in the order sent. */
export class SceneReceiver {
  private last: SceneDoc | null = null;

  received(message: SceneMessage): SceneDoc {
    if ("whole" in message) return (this.last = message.whole);
    if (!this.last) throw new Error("a scene's edit came before any scene");
    const strokes = this.last.strokes.slice();
    for (const [index, stroke] of message.replaced) strokes[index] = stroke;
    return (this.last = { ...message.fields, strokes });
  }
}
