/**
 * Session I/O: which groom is open (for session files and the autosave),
 * the autosave written after every edit and restored on reload, and session
 * files exported and imported.
 */
import type { MoverMethod } from '../core/tuft.js';
import type { StyleState } from '../core/session.js';
import { Autosave, type AutosaveRecord } from '../persist/Autosave.js';
import { describeGroom, fromJson, groomKey, toJson, type GroomRef, type SessionFile } from '../persist/sessionFile.js';
import type { EditOp, EditReply, FileBytes } from '../worker/protocol.js';
import type { Messages } from './Messages.js';
import { download, localTime, message } from './util.js';

/** What session I/O asks of the app. */
export interface SessionHost {
  /** Runs an edit in the worker, in order with every other. */
  edit(op: EditOp): Promise<EditReply>;
  /** The open groom's layer names as its file has them; null when none is open. */
  layerNames(): string[] | null;
  /** Sets the interpolation (as the panel does) before a session is loaded. */
  setMethod(method: MoverMethod | 'kernel', mode: 'pre' | 'post'): Promise<void>;
  /** The panel shows a restored method and mode. */
  showMethod(method: MoverMethod, mode: 'pre' | 'post'): void;
  /** What is on show counts as saved at `revision` (-1: not saved at any). */
  markSaved(revision?: number): void;
}

export class SessionIO {
  readonly autosave = new Autosave();
  #ref: GroomRef | null = null;
  /** The open groom's files (null for the demo), written with its first autosave. */
  #files: FileBytes[] | null = null;
  /** The groom key whose file bytes are already in the autosave. */
  #filesSavedFor: string | null = null;

  constructor(
    readonly host: SessionHost,
    readonly messages: Messages,
    /** Autosave after every edit (false: never). */
    readonly autosaves: boolean,
  ) {
    this.autosave.onSaved = (r) => {
      if (r.files) this.#filesSavedFor = r.key;
    };
  }

  /** The groom now open, and its files (null for the demo). */
  setGroom(ref: GroomRef, files: FileBytes[] | null): void {
    this.#ref = ref;
    this.#files = files;
  }

  /** The last autosave's groom files, when the groom edited last was opened from files. */
  async lastFiles(): Promise<FileBytes[] | null> {
    const last = await this.autosave.last().catch(() => undefined);
    return last?.files?.length && last.session.groom.kind === 'file' ? last.files : null;
  }

  /** Writes an autosave shortly (after the edits queued now). */
  schedule(): void {
    if (!this.autosaves) return;
    this.autosave.schedule(async () => {
      const s = await this.sessionFile();
      if (!s) return null;
      const rec: AutosaveRecord = { key: groomKey(s.groom), session: s };
      // A groom's file bytes are written with its first autosave only, not on every edit.
      if (this.#files && this.#filesSavedFor !== rec.key) rec.files = this.#files;
      return rec;
    });
  }

  /** Restores the open groom's autosave, if it has one, and says so. */
  async restore(): Promise<void> {
    if (!this.#ref) return;
    const rec = await this.autosave.load(groomKey(this.#ref)).catch(() => undefined);
    if (!rec) return;
    const s = rec.session;
    try {
      this.#check(s);
      await this.host.edit({ op: 'setMethod', method: s.method, mode: s.mode });
      await this.host.edit({ op: 'load', state: s.state, label: 'restore autosave', splits: s.splits ?? [] });
      this.host.showMethod(s.method, s.mode);
      // Restored work is still not exported.
      this.host.markSaved(-1);
      this.messages.showNotice(`Restored the autosaved sculpt from ${localTime(s.savedAt) ?? 'the last session'}`);
    } catch (e) {
      this.messages.showError(`Could not restore the autosave: ${message(e)}`);
    }
  }

  /** The session on show, as a session file; null when no groom is open. */
  async sessionFile(): Promise<SessionFile | null> {
    const layers = this.host.layerNames();
    if (!this.#ref || !layers) return null;
    const r = await this.host.edit({ op: 'state' });
    return {
      format: 'tuft-session',
      version: 1,
      groom: this.#ref,
      layers,
      method: r.history.method,
      mode: r.history.mode,
      state: r.state as StyleState,
      ...(r.splits?.length ? { splits: r.splits } : {}),
      savedAt: new Date().toISOString(),
    };
  }

  /** A session file of the groom on show from its JSON (throws, saying why, when it is not one). */
  checked(json: string, name = 'session file'): SessionFile {
    const s = fromJson(json, name);
    this.#check(s);
    return s;
  }

  /** Throws, saying why, when `s` is not a session of the groom on show. */
  #check(s: SessionFile): void {
    const ref = this.#ref;
    const names = this.host.layerNames();
    if (!ref || !names) throw new Error('no groom is loaded');
    if (groomKey(s.groom) !== groomKey(ref))
      throw new Error(`the session is for ${describeGroom(s.groom)}, but ${describeGroom(ref)} is open; open that groom first`);
    if (s.layers.join('\n') !== names.join('\n')) throw new Error(`the session's layers (${s.layers.join(', ')}) are not this groom's (${names.join(', ')})`);
  }

  /** The groom now open (null before the first). */
  get groom(): GroomRef | null {
    return this.#ref;
  }

  /** The session on show as JSON, without counting it as saved (a share link). */
  async json(): Promise<string> {
    const s = await this.sessionFile();
    if (!s) throw new Error('no groom is loaded');
    return toJson(s);
  }

  /** The session as JSON; what is on show counts as saved. */
  async exportJson(): Promise<string> {
    const s = await this.sessionFile();
    if (!s) throw new Error('no groom is loaded');
    this.host.markSaved();
    return toJson(s);
  }

  /** Downloads the session file, named after the groom's source. */
  async download(source: string): Promise<void> {
    try {
      const json = await this.exportJson();
      const base = source.split(' + ')[0].replace(/\.[^.]*$/, '') || 'groom';
      download(`${base.replace(/\s+/g, '-')}.tuft-session.json`, json, 'application/json');
    } catch (e) {
      this.messages.showError(`Could not export the session: ${message(e)}`);
    }
  }

  /** Loads a session file's sculpt onto the groom on show (one undoable step). */
  async import(json: string, name = 'session file'): Promise<void> {
    try {
      const s = fromJson(json, name);
      this.#check(s);
      await this.host.setMethod(s.method, s.mode);
      await this.host.edit({ op: 'load', state: s.state, label: `import ${name}`, splits: s.splits ?? [] });
    } catch (e) {
      this.messages.showError(`Could not import: ${message(e)}`);
      throw e;
    }
  }
}
