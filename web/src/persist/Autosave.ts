/**
 * The autosave: the session (and, for an opened file, the file's bytes) in
 * IndexedDB, keyed by the groom, written shortly after every edit. On
 * reload the app reopens the last groom and restores its sculpt.
 */
import type { FileBytes } from '../worker/protocol.js';
import type { SessionFile } from './sessionFile.js';

const DB = 'tuft';
const STORE = 'autosave';
const LAST = 'last';
const FILES = 'files:';

export interface AutosaveRecord {
  key: string;
  session: SessionFile;
  /** The groom's files, for a groom opened from files (written only when given). */
  files?: FileBytes[];
}

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const r = indexedDB.open(DB, 1);
    r.onupgradeneeded = () => r.result.createObjectStore(STORE);
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error('IndexedDB could not be opened'));
  });
}

async function tx<T>(mode: IDBTransactionMode, f: (s: IDBObjectStore) => IDBRequest<T> | void): Promise<T | undefined> {
  const db = await open();
  try {
    return await new Promise<T | undefined>((resolve, reject) => {
      const t = db.transaction(STORE, mode);
      const req = f(t.objectStore(STORE));
      t.oncomplete = () => resolve(req ? req.result : undefined);
      t.onerror = () => reject(t.error ?? new Error('IndexedDB transaction failed'));
      t.onabort = () => reject(t.error ?? new Error('IndexedDB transaction aborted (is the disk full?)'));
    });
  } finally {
    db.close();
  }
}

export class Autosave {
  #timer: ReturnType<typeof setTimeout> | null = null;
  #pending: (() => Promise<AutosaveRecord | null>) | null = null;
  /** Resolves when the last scheduled save has been written. */
  idle: Promise<void> = Promise.resolve();
  lastError: string | null = null;
  onSaved: (r: AutosaveRecord) => void = () => {};

  constructor(readonly delayMs = 400) {}

  /** Schedules a save; `make` is called when it runs (it may fetch the state from the worker). */
  schedule(make: () => Promise<AutosaveRecord | null>): void {
    this.#pending = make;
    if (this.#timer) clearTimeout(this.#timer);
    let done!: () => void;
    this.idle = new Promise((r) => (done = r));
    this.#timer = setTimeout(async () => {
      this.#timer = null;
      const m = this.#pending;
      this.#pending = null;
      try {
        const rec = m ? await m() : null;
        if (rec) {
          await this.save(rec);
          this.onSaved(rec);
        }
        this.lastError = null;
      } catch (e) {
        this.lastError = e instanceof Error ? e.message : String(e);
      }
      done();
    }, this.delayMs);
  }

  /** Writes the session; a groom's file bytes, when given, are stored under their own key (once per groom). */
  async save(r: AutosaveRecord): Promise<void> {
    await tx('readwrite', (s) => {
      s.put(r.session, r.key);
      if (r.files) s.put(r.files, FILES + r.key);
      s.put(r.key, LAST);
    });
  }

  async load(key: string): Promise<AutosaveRecord | undefined> {
    const db = await open();
    try {
      return await new Promise<AutosaveRecord | undefined>((resolve, reject) => {
        const st = db.transaction(STORE, 'readonly').objectStore(STORE);
        const session = st.get(key);
        const files = st.get(FILES + key);
        files.onsuccess = () =>
          resolve(session.result ? { key, session: session.result as SessionFile, files: (files.result as FileBytes[] | undefined) ?? undefined } : undefined);
        files.onerror = session.onerror = () => reject(files.error ?? session.error ?? new Error('IndexedDB read failed'));
      });
    } finally {
      db.close();
    }
  }

  /** The record of the groom edited last. */
  async last(): Promise<AutosaveRecord | undefined> {
    const key = await tx<string>('readonly', (s) => s.get(LAST));
    return key ? this.load(key) : undefined;
  }

  async remove(key: string): Promise<void> {
    await tx('readwrite', (s) => {
      s.delete(key);
      s.delete(FILES + key);
    });
  }
}
