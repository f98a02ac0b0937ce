/**
 * Undo/redo over immutable snapshots. Every edit replaces the document with a new object, so a
 * snapshot is a reference and costs nothing to keep.
 *
 * A gesture (a drag, a slider move) is one step: `begin` remembers the state before it, the
 * gesture then replaces the present freely, and `end` records one step if anything changed.
 */
export class History<T> {
  private past: T[] = [];
  private future: T[] = [];
  private gestureStart: T | null = null;

  constructor(
    private present: T,
    private readonly limit = 500,
  ) {}

  get current(): T {
    return this.present;
  }

  get canUndo(): boolean {
    return this.past.length > 0 && this.gestureStart === null;
  }

  get canRedo(): boolean {
    return this.future.length > 0 && this.gestureStart === null;
  }

  /** The state before the gesture in progress, or null outside one. */
  get gestureBase(): T | null {
    return this.gestureStart;
  }

  get inGesture(): boolean {
    return this.gestureStart !== null;
  }

  /** One discrete edit: one undo step. */
  commit(next: T): void {
    if (next === this.present) return;
    if (this.gestureStart !== null) {
      this.present = next;
      return;
    }
    this.push(this.present);
    this.present = next;
  }

  begin(): void {
    if (this.gestureStart === null) this.gestureStart = this.present;
  }

  /** Replace the present inside a gesture (or outside one, without an undo step). */
  replace(next: T): void {
    this.present = next;
  }

  end(): void {
    const start = this.gestureStart;
    this.gestureStart = null;
    if (start !== null && start !== this.present) this.push(start);
  }

  /** Abandon a gesture and go back to the state before it. */
  cancel(): void {
    if (this.gestureStart !== null) this.present = this.gestureStart;
    this.gestureStart = null;
  }

  undo(): boolean {
    const previous = this.past.pop();
    if (previous === undefined || this.gestureStart !== null) {
      if (previous !== undefined) this.past.push(previous);
      return false;
    }
    this.future.push(this.present);
    this.present = previous;
    return true;
  }

  redo(): boolean {
    const next = this.future.pop();
    if (next === undefined || this.gestureStart !== null) {
      if (next !== undefined) this.future.push(next);
      return false;
    }
    this.past.push(this.present);
    this.present = next;
    return true;
  }

  /** Start over from `state` with no steps to undo (opening a file is undoable; a reset is not). */
  reset(state: T): void {
    this.past = [];
    this.future = [];
    this.gestureStart = null;
    this.present = state;
  }

  private push(state: T): void {
    this.past.push(state);
    if (this.past.length > this.limit) this.past.shift();
    this.future = [];
  }
}
