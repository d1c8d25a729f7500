/**
 * An undo history: a bounded stack of labelled entries to undo and the stack of those undone, which
 * any new entry forgets. What an entry holds and how it is replayed is the owner's (`SculptSession`).
 */
export class History<E extends { label: string }> {
  readonly #undo: E[] = [];
  readonly #redo: E[] = [];

  /** At most `limit` entries are kept to undo (the oldest go first). */
  constructor(readonly limit: number) {}

  get canUndo(): boolean {
    return this.#undo.length > 0;
  }
  get canRedo(): boolean {
    return this.#redo.length > 0;
  }
  get undoLabel(): string | null {
    return this.#undo.at(-1)?.label ?? null;
  }
  get redoLabel(): string | null {
    return this.#redo.at(-1)?.label ?? null;
  }
  /** Entries that can be undone. */
  get length(): number {
    return this.#undo.length;
  }

  /** A new entry: what could be redone is forgotten. */
  push(e: E): void {
    this.#undo.push(e);
    if (this.#undo.length > this.limit) this.#undo.shift();
    this.#redo.length = 0;
  }

  /** The entry to undo, now the first to redo (undefined: none). */
  undo(): E | undefined {
    const e = this.#undo.pop();
    if (e) this.#redo.push(e);
    return e;
  }

  /** The entry to redo, now the first to undo (undefined: none). */
  redo(): E | undefined {
    const e = this.#redo.pop();
    if (e) this.#undo.push(e);
    return e;
  }

  /** Forgets what could be redone. */
  dropRedo(): void {
    this.#redo.length = 0;
  }
}
