/**
 * Review notes in the app: the Notes folder of the settings panel (your name, set once and kept
 * in this browser; the note's text; *Pin note to selection*; per note *Go to* and *Delete*) and
 * a marker in the viewport for each note (a numbered dot at its point, over the groom; clicking
 * it goes to the note). Notes live in the session: undoable, autosaved, in session files, share
 * links and USD exports.
 */
import type GUI from 'lil-gui';
import type { SessionNote } from '../core/session.js';
import type { CurveRef } from '../picker/PickerModel.js';
import type { Timeline } from '../ui/Timeline.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { EditOp } from '../worker/protocol.js';

export interface NotesHost {
  edit(op: EditOp): Promise<unknown>;
  /** The curves selected now. */
  selection(): CurveRef[];
  showError(text: string): void;
}

const AUTHOR_KEY = 'tuft-author';

export class NotesPanel {
  #notes: SessionNote[] = [];
  #shown = '';
  readonly #form = { author: '', text: '', pin: () => void this.#pin() };
  readonly #list: GUI;
  readonly #markers: HTMLDivElement;

  constructor(
    folder: GUI,
    root: HTMLElement,
    private readonly viewport: Viewport,
    private readonly timeline: Timeline,
    private readonly host: NotesHost,
  ) {
    try {
      this.#form.author = localStorage.getItem(AUTHOR_KEY) ?? '';
    } catch {
      // No storage (a sandboxed frame): the name lasts for the page.
    }
    folder
      .add(this.#form, 'author')
      .name('Your name')
      .onFinishChange((v: string) => {
        try {
          localStorage.setItem(AUTHOR_KEY, v.trim());
        } catch {
          // As above.
        }
      });
    folder.add(this.#form, 'text').name('Note');
    folder.add(this.#form, 'pin').name('Pin note to selection');
    this.#list = folder.addFolder('Pinned notes');
    this.#markers = Object.assign(document.createElement('div'), { className: 'tuft-note-markers' });
    root.append(this.#markers);
    this.#label(folder);
  }

  /**
   * A note at the frame shown, written by the name in the panel, with the camera as it is: pinned
   * to `at` (a point, or a guide; its marker sits at `position`).
   */
  note(text: string, at: SessionNote['at'], position: SessionNote['position'], frame = this.timeline.state.frame): SessionNote {
    const cam = this.viewport.camera;
    return {
      id: `n${Date.now().toString(36)}${Math.random().toString(36).slice(2, 6)}`,
      text: text.trim(),
      author: this.#form.author.trim(),
      time: new Date().toISOString(),
      frame,
      at,
      position,
      view: { position: cam.position.toArray(), target: this.viewport.controls.target.toArray(), fov: cam.fov },
    };
  }

  async #pin(): Promise<void> {
    const text = this.#form.text.trim();
    if (!text) return this.host.showError('Type the note first (Notes → Note)');
    const ref = this.host.selection().find((r) => r.kind !== 'renderHairs');
    if (!ref) return this.host.showError('Select a sim guide or a style guide to pin the note to (or pin it to a point with addNote in the API)');
    const p = this.viewport.groom?.simGuides.curvePoints(ref.layer, ref.index);
    if (!p) return;
    const note = this.note(text, { curve: { kind: ref.kind as 'simGuides' | 'styleGuides', layer: ref.layer, index: ref.index } }, [p[0], p[1], p[2]]);
    await this.host.edit({ op: 'addNote', note }).catch(() => {});
    this.#form.text = '';
    this.#list.parent?.controllersRecursive().forEach((c) => c.updateDisplay());
  }

  /** Goes to a note: its frame and the view it was written in. */
  async goTo(id: string): Promise<void> {
    const n = this.#notes.find((x) => x.id === id);
    if (!n) throw new Error(`there is no note '${id}'`);
    if (n.view) {
      this.viewport.camera.position.fromArray(n.view.position);
      this.viewport.controls.target.fromArray(n.view.target);
      this.viewport.camera.fov = n.view.fov;
      this.viewport.camera.updateProjectionMatrix();
      this.viewport.controls.update();
    }
    if (this.timeline.state.shot || this.timeline.state.active || n.frame !== 0) await this.timeline.seek(n.frame).catch(() => {});
    this.viewport.requestRender();
  }

  /** Follows the session's notes: the list and the markers. */
  refresh(notes: SessionNote[]): void {
    this.#notes = notes;
    const key = JSON.stringify(notes.map((n) => [n.id, n.text]));
    if (key !== this.#shown) {
      this.#shown = key;
      for (const c of [...this.#list.controllers]) c.destroy();
      notes.forEach((n, i) => {
        const label = `${i + 1}. ${n.text.length > 28 ? `${n.text.slice(0, 27)}…` : n.text}`;
        const o = { go: () => void this.goTo(n.id), remove: () => void this.host.edit({ op: 'removeNote', note: n.id }).catch(() => {}) };
        this.#list.add(o, 'go').name(`Go to ${label}`);
        this.#list.add(o, 'remove').name(`Delete note ${i + 1}`);
      });
      this.#markers.replaceChildren(
        ...notes.map((n, i) => {
          const b = document.createElement('button');
          b.type = 'button';
          b.className = 'tuft-note-marker';
          b.textContent = String(i + 1);
          b.title = `${n.text}${n.author ? ` — ${n.author}` : ''}${n.time ? `, ${new Date(n.time).toLocaleString()}` : ''} (frame ${n.frame})`;
          b.setAttribute('aria-label', `Note ${i + 1}: ${n.text}`);
          b.addEventListener('click', () => void this.goTo(n.id));
          return b;
        }),
      );
      this.#label(this.#list);
    }
    this.place();
  }

  /** Puts each marker over its note's point (every frame drawn). */
  place(): void {
    const marks = this.#markers.children;
    this.#notes.forEach((n, i) => {
      const m = marks[i] as HTMLElement | undefined;
      if (!m) return;
      const s = this.viewport.toScreen(n.position[0], n.position[1], n.position[2]);
      m.style.transform = `translate(${s.x}px, ${s.y}px)`;
    });
  }

  /** Every input gets the accessible name it shows. */
  #label(g: GUI): void {
    for (const c of g.controllersRecursive()) {
      for (const input of c.domElement.querySelectorAll('input, select')) input.setAttribute('aria-label', c._name);
    }
  }
}
