/**
 * Shots in the app: the Shots folder of the settings panel (the shot on the timeline; add,
 * change, duplicate and delete shots: name, frames, mode, motion), the timeline's shot frames
 * (the keyed blend posed in the worker, on the shot's motion) and its keys (Key, Delete key, the
 * ease of a new key). Every edit goes through the app's edit chain, so it is undoable and autosaved.
 */
import type GUI from 'lil-gui';
import type { SessionShot } from '../core/session.js';
import type { Ease, ShotMotion } from '../core/tuft.js';
import { SHOT_MOTIONS } from '../core/shots.js';
import type { Timeline } from '../ui/Timeline.js';
import type { CoreClient } from '../worker/CoreClient.js';
import type { EditOp, HistoryInfo, ShotFrameReply, ShotOp } from '../worker/protocol.js';

export interface ShotsHost {
  /** Runs an edit in order with every other edit (undoable unless it is `setActiveShot`). */
  edit(op: EditOp): Promise<unknown>;
  /** Runs a request to the worker in order with the edits. */
  inOrder<T>(f: () => Promise<T>): Promise<T>;
  /** Draws what a shot frame changed. */
  draw(r: ShotFrameReply): void;
}

const MOTION_LABELS: Record<ShotMotion, string> = {
  none: 'None (only the weights)',
  'head-turn': 'Head turn',
  nod: 'Nod',
  shake: 'Shake',
  jump: 'Jump',
  still: 'Still (gravity only)',
  file: 'File animation',
};

export class ShotsPanel {
  #shots: SessionShot[] = [];
  #active: string | null = null;
  #shownKey = '';
  #keying = false;
  readonly #pick: { shot: string } = { shot: '' };
  readonly #form = { name: '', start: 1, end: 48, mode: 'post' as 'pre' | 'post', motion: 'none' as ShotMotion, ownSet: false, percent: 20, seed: 1, ease: 'linear' as Ease };
  readonly #folder: GUI;
  #chooser: ReturnType<GUI['add']> | null = null;

  constructor(
    folder: GUI,
    private readonly core: CoreClient,
    private readonly timeline: Timeline,
    private readonly host: ShotsHost,
  ) {
    this.#folder = folder;
    const f = this.#form;
    const run = (op: ShotOp) => void this.host.edit(op).catch(() => {});
    const fields = () => ({ name: f.name.trim(), start: f.start, end: f.end, mode: f.mode, motion: f.motion, set: f.ownSet ? { percent: f.percent, seed: Math.round(f.seed) } : null });
    const buttons = {
      add: () => run({ op: 'addShot', shot: { ...fields(), name: fields().name || `shot ${this.#shots.length + 1}` } }),
      apply: () => this.#active && run({ op: 'setShot', name: this.#active, to: fields() }),
      duplicate: () => this.#active && run({ op: 'duplicateShot', name: this.#active }),
      remove: () => this.#active && run({ op: 'removeShot', name: this.#active }),
    };
    folder.add(f, 'name').name('Shot name');
    folder.add(f, 'start', -100000, 100000, 1).name('First frame');
    folder.add(f, 'end', -100000, 100000, 1).name('Last frame');
    folder.add(f, 'mode', { 'Pre-simulation': 'pre', 'Post-simulation': 'post' }).name('Shot mode');
    folder.add(f, 'motion', Object.fromEntries(SHOT_MOTIONS.map((m) => [MOTION_LABELS[m], m]))).name('Shot motion');
    // A shot's own style guides (k-means at a percentage, holding the rig's): a denser set to refine a pose.
    folder.add(f, 'ownSet').name('Own style guides');
    folder.add(f, 'percent', 0.1, 100, 0.1).name('Shot style guides (%)');
    folder.add(f, 'seed', 0, 100000, 1).name('Shot seed');
    folder.add(buttons, 'add').name('Add shot');
    folder.add(buttons, 'apply').name('Apply to shot');
    folder.add(buttons, 'duplicate').name('Duplicate shot');
    folder.add(buttons, 'remove').name('Delete shot');
    folder.add(f, 'ease', { Linear: 'linear', 'Smooth (ease in/out)': 'smooth' }).name('Key ease');
    this.#rebuildChooser();
    this.#label();
  }

  /** Frame `frame` of the shot on the timeline, posed in the worker and drawn. */
  async frame(frame: number): Promise<{ ms: number; steps: number }> {
    const shot = this.#active;
    if (!shot) throw new Error('no shot is on the timeline');
    const r = await this.host.inOrder(() => this.core.shotFrame(shot, frame));
    this.host.draw(r);
    return { ms: r.ms, steps: r.frame?.steps ?? 0 };
  }

  /** Keys every emote's weight on show at `frame` (with the panel's ease), or deletes the key there. */
  key(what: 'key' | 'delete', frame: number, weights?: Record<string, number>): Promise<unknown> {
    const shot = this.#active;
    if (!shot) return Promise.reject(new Error('no shot is on the timeline: add one in the Shots panel'));
    // A key made on the frame shown keeps every weight on show (re-posing from the keys would drop
    // the weights of emotes not keyed yet).
    this.#keying = what === 'key';
    const op: ShotOp = what === 'key' ? { op: 'keyShot', shot, frame, ease: this.#form.ease, ...(weights ? { weights } : {}) } : { op: 'deleteKey', shot, frame };
    return this.host.edit(op).finally(() => (this.#keying = false));
  }

  get active(): string | null {
    return this.#active;
  }

  /** Follows the session: the shot list, the shot on the timeline and its keys. */
  refresh(h: HistoryInfo): void {
    const before = this.#shots.find((s) => s.name === this.#active);
    this.#shots = h.shots;
    const now = h.shots.find((s) => s.name === h.shot) ?? null;
    const changed = this.#active !== (now?.name ?? null);
    this.#active = now?.name ?? null;
    const names = JSON.stringify(h.shots.map((s) => s.name));
    if (names !== this.#shownKey) {
      this.#shownKey = names;
      this.#rebuildChooser();
    }
    this.#pick.shot = this.#active ?? '';
    this.#chooser?.updateDisplay();
    if (changed && now) Object.assign(this.#form, { name: now.name, start: now.start, end: now.end, mode: now.mode, motion: now.motion, ownSet: !!now.set, ...(now.set ?? {}) });
    this.#folder.controllersRecursive().forEach((c) => c.updateDisplay());
    this.timeline.setShot(now ? { name: now.name, start: now.start, end: now.end, motion: now.motion, keys: now.keys.map((k) => k.frame) } : null);
    // A new shot on the timeline, new frames or other keys: show the frame as the keys now give it.
    const keysChanged = !!now && !this.#keying && JSON.stringify(before?.keys) !== JSON.stringify(now.keys);
    const framesChanged = !!now && (!before || before.start !== now.start || before.end !== now.end || before.motion !== now.motion || before.mode !== now.mode);
    if (now && (changed || framesChanged || keysChanged)) void this.timeline.seek(this.timeline.state.frame).catch(() => {});
  }

  #rebuildChooser(): void {
    this.#chooser?.destroy();
    const options: Record<string, string> = { '(no shot)': '' };
    for (const s of this.#shots) options[s.name] = s.name;
    this.#chooser = this.#folder
      .add(this.#pick, 'shot', options)
      .name('Shot on the timeline')
      .onChange((name: string) => void this.host.edit({ op: 'setActiveShot', name: name || null }).catch(() => {}));
    // lil-gui appends: move it to the top of the folder.
    const list = this.#chooser.domElement.parentElement;
    list?.prepend(this.#chooser.domElement);
    this.#label();
  }

  /** Every input gets the accessible name it shows. */
  #label(): void {
    for (const c of this.#folder.controllersRecursive()) {
      for (const input of c.domElement.querySelectorAll('input, select')) input.setAttribute('aria-label', c._name);
    }
  }
}
