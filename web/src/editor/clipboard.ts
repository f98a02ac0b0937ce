/**
 * Copy, cut and paste through the system clipboard as scene JSON: a copy is a scene file of
 * the selected strokes (and their markings), so a paste works between tabs and from a scene
 * file's text. What is pasted goes through the core's validation first.
 */
import type { Editor } from "./editor";
import type { SceneDoc } from "../doc/scene";
import { copyStrokes } from "../doc/edit";
import { messageOf } from "../util/errors";

/** The part of `navigator.clipboard` used here, so tests can pass a fake. */
export interface TextClipboard {
  writeText(text: string): Promise<void>;
  readText(): Promise<string>;
}

/** The selection as the text of a scene file, or null with nothing selected. */
export function selectionAsSceneText(editor: Editor): string | null {
  if (editor.selection.size === 0) return null;
  const scene: SceneDoc = { ...editor.scene, strokes: copyStrokes(editor.scene, editor.selection) };
  return JSON.stringify(scene, null, 2);
}

/**
 * Copy (or cut) the selection: its scene text for the clipboard, or null (and a message) with
 * nothing selected. A cut deletes the selection as one undo step.
 */
export function takeSelection(editor: Editor, cut = false): string | null {
  const text = selectionAsSceneText(editor);
  if (text === null) {
    editor.say(`Select strokes to ${cut ? "cut" : "copy"}`, true);
    return null;
  }
  const n = editor.selection.size;
  if (cut) editor.deleteSelection();
  editor.say(`${cut ? "Cut" : "Copied"} ${n} stroke${n === 1 ? "" : "s"}`);
  return text;
}

/** Paste a scene file's strokes on top, under fresh ids, selected; one undo step. */
export function pasteText(editor: Editor, text: string, validate: (json: string) => SceneDoc): boolean {
  let scene: SceneDoc;
  try {
    scene = validate(text);
  } catch (e) {
    editor.say(`Nothing pasted: the clipboard holds no scene file.\n${messageOf(e)}`, true);
    return false;
  }
  if (scene.strokes.length === 0) {
    editor.say("Nothing pasted: the scene on the clipboard has no strokes", true);
    return false;
  }
  editor.insertStrokes(scene.strokes);
  return true;
}

/** Copy or cut through an asynchronous clipboard (`navigator.clipboard`, or a test's fake). */
export async function copySelection(editor: Editor, clipboard: TextClipboard, cut = false): Promise<boolean> {
  const text = selectionAsSceneText(editor);
  if (text === null) return takeSelection(editor, cut) !== null;
  try {
    await clipboard.writeText(text);
  } catch (e) {
    editor.say(`Nothing ${cut ? "cut" : "copied"}: the clipboard refused (${messageOf(e)})`, true);
    return false;
  }
  return takeSelection(editor, cut) !== null;
}

export async function pasteScene(editor: Editor, clipboard: TextClipboard, validate: (json: string) => SceneDoc): Promise<boolean> {
  let text: string;
  try {
    text = await clipboard.readText();
  } catch (e) {
    editor.say(`Nothing pasted: the clipboard could not be read (${messageOf(e)})`, true);
    return false;
  }
  return pasteText(editor, text, validate);
}
