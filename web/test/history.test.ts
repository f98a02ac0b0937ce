import { describe, expect, it } from "vitest";
import { History } from "../src/doc/history";

describe("History", () => {
  it("undoes and redoes discrete commits in order", () => {
    const h = new History("a");
    h.commit("b");
    h.commit("c");
    expect(h.undo()).toBe(true);
    expect(h.current).toBe("b");
    expect(h.undo()).toBe(true);
    expect(h.current).toBe("a");
    expect(h.undo()).toBe(false);
    expect(h.redo()).toBe(true);
    expect(h.redo()).toBe(true);
    expect(h.current).toBe("c");
    expect(h.redo()).toBe(false);
  });

  it("records a gesture as one step, and none when nothing changed", () => {
    const h = new History(0);
    h.begin();
    for (let i = 1; i <= 10; i++) h.replace(i);
    h.end();
    expect(h.current).toBe(10);
    h.begin();
    h.end();
    expect(h.undo()).toBe(true);
    expect(h.current).toBe(0);
    expect(h.canUndo).toBe(false);
  });

  it("a new commit clears the redo future", () => {
    const h = new History("a");
    h.commit("b");
    h.undo();
    h.commit("x");
    expect(h.canRedo).toBe(false);
    expect(h.redo()).toBe(false);
    expect(h.current).toBe("x");
  });

  it("cancel goes back to the state before the gesture", () => {
    const h = new History("a");
    h.begin();
    h.replace("b");
    h.cancel();
    expect(h.current).toBe("a");
    expect(h.canUndo).toBe(false);
  });

  it("keeps at most `limit` steps", () => {
    const h = new History(0, 3);
    for (let i = 1; i <= 10; i++) h.commit(i);
    let undone = 0;
    while (h.undo()) undone++;
    expect(undone).toBe(3);
    expect(h.current).toBe(7);
  });
});
