/**
 * Scenes sent to the workers as edits of the last one sent (`SceneSender`, `SceneReceiver`):
 * what the receiver makes of each message is the scene sent, in a sequence of edits as a user
 * makes them, and only small edits go as edits.
 */
import { describe, expect, it } from "vitest";
import { SceneReceiver, SceneSender, type SceneMessage } from "../src/core/sceneMessage";
import { warmUpScene } from "../src/core/warmUp";
import type { SceneDoc } from "../src/doc/scene";

/** `scene` with the middle point of stroke `index` moved, the other strokes the same objects. */
function dragged(scene: SceneDoc, index: number, dx: number): SceneDoc {
  const strokes = scene.strokes.slice();
  const stroke = strokes[index]!;
  strokes[index] = { ...stroke, points: stroke.points.map((p, i) => (i === 2 ? { ...p, x: p.x + dx } : p)) };
  return { ...scene, strokes };
}

describe("scenes sent as edits", () => {
  it("a drag, a second drag, an unchanged scene, an undo, a stroke added and most strokes changed: each received as sent", () => {
    const sender = new SceneSender();
    const receiver = new SceneReceiver();
    const start = warmUpScene(12, 1, 160, 120);
    const once = dragged(start, 3, 5);
    const twice = dragged(once, 3, 4);
    const added = { ...twice, strokes: [...twice.strokes, warmUpScene(1, 2, 160, 120).strokes[0]!] };
    let most = added;
    for (let i = 0; i < 9; i++) most = dragged(most, i, 1);
    const sequence: Array<[SceneDoc, "whole" | number[]]> = [
      [start, "whole"],
      [once, [3]],
      [twice, [3]],
      [twice, []],
      [once, [3]],
      [added, "whole"],
      [most, "whole"],
    ];
    for (const [scene, kind] of sequence) {
      const message: SceneMessage = structuredClone(sender.message(scene));
      expect("whole" in message ? "whole" : message.replaced.map(([i]) => i)).toEqual(kind);
      expect(receiver.received(message)).toEqual(scene);
    }
    expect(sender.wholeScenes).toBe(3);
  });

  it("an edit before any whole scene is refused", () => {
    const receiver = new SceneReceiver();
    const { strokes: _strokes, ...fields } = warmUpScene(2, 1, 160, 120);
    expect(() => receiver.received({ fields, replaced: [] })).toThrow(/before any scene/);
  });
});
