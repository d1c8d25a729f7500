/**
 * The timeline: where the sim guides' motion comes from (a demo motion run
 * by Tuft's solver, or the file's own animation), play/pause, back to the
 * rest pose, a frame slider to scrub, and the frame range that plays.
 * Every control's accessible name is the text it shows.
 *
 * The component owns no numerics: it asks its host for frames (the core
 * worker simulates and styles them) and draws nothing itself.
 *
 * With a shot (`setShot`), the slider runs over the shot's frames, each
 * frame is the shot's keyed emote blend on its motion (the host poses it),
 * key diamonds sit on the slider, and Key / Previous key / Next key /
 * Delete key work on the frame shown. Playback
 * keeps at most one request in flight and paces itself to the frame rate;
 * when the core is slower, frames are shown as fast as they come.
 */
import type { MotionName } from '../core/tuft.js';
import type { FrameReply, PlaybackSource } from '../worker/protocol.js';

export interface TimelineHost {
  /** Starts a playback (frame 0) and draws it. */
  start(source: PlaybackSource): Promise<FrameReply>;
  /** Goes to a frame and draws it. */
  seek(frame: number): Promise<FrameReply>;
  /** Back to the rest pose (the sculpt as made). */
  stop(): Promise<void>;
  /** A frame of the shot on the timeline, posed and drawn. */
  shotFrame(frame: number): Promise<{ ms: number; steps: number }>;
  /** Keys every emote's weight on show at `frame` of the shot, or deletes the key there. */
  key(what: 'key' | 'delete', frame: number): void;
}

/** A frame shown: its number, how many the slider runs over, the solver steps and core time it took. */
export interface ShownFrame {
  frame: number;
  frameCount: number;
  steps: number;
  ms: number;
}

/** A shot as the timeline shows it: its frames, what moves underneath, and its key frames. */
export interface TimelineShot {
  name: string;
  start: number;
  end: number;
  motion: string;
  keys: number[];
}

/** What the timeline plays: a solver motion, or the file's animation ("file"). */
export type TimelineSource = MotionName | 'file';

const MOTION_LABELS: [TimelineSource, string][] = [
  ['head-turn', 'Head turn'],
  ['nod', 'Nod'],
  ['shake', 'Shake'],
  ['jump', 'Jump'],
  ['still', 'Still (gravity only)'],
];

export interface TimelineState {
  active: boolean;
  playing: boolean;
  source: TimelineSource;
  frame: number;
  frameCount: number;
  start: number;
  end: number;
  fps: number;
  /** Core time of the last frame shown (ms). */
  lastMs: number;
  /** The shot on the timeline (null: the motion alone). */
  shot: TimelineShot | null;
}

let instances = 0;

export class Timeline {
  readonly el: HTMLElement;
  readonly #host: TimelineHost;
  readonly #source: HTMLSelectElement;
  readonly #play: HTMLButtonElement;
  readonly #rest: HTMLButtonElement;
  readonly #slider: HTMLInputElement;
  readonly #label: HTMLSpanElement;
  readonly #start: HTMLInputElement;
  readonly #end: HTMLInputElement;
  #state: TimelineState = { active: false, playing: false, source: 'head-turn', frame: 0, frameCount: 48, start: 0, end: 47, fps: 24, lastMs: 0, shot: null };
  readonly #keys: HTMLDivElement;
  readonly #keyButtons: HTMLButtonElement[];
  /** The request in flight, and the frame wanted after it (scrubbing coalesces). */
  #inflight: Promise<unknown> | null = null;
  #wanted: number | null = null;
  #raf = 0;
  #lastShown = 0;
  #onError: (e: unknown) => void;

  constructor(parent: HTMLElement, host: TimelineHost, onError: (e: unknown) => void) {
    this.#host = host;
    this.#onError = onError;
    const el = (this.el = document.createElement('div'));
    el.className = 'tuft-timeline';
    el.setAttribute('role', 'group');
    el.setAttribute('aria-label', 'Timeline');
    // Each field is named by the word shown beside it (aria-labelledby, so
    // the accessible name is exactly the visible text).
    const id = `tuft-timeline-${++instances}`;
    const labelled = (text: string, input: HTMLElement) => {
      const l = document.createElement('label');
      const span = Object.assign(document.createElement('span'), { id: `${id}-${text.toLowerCase()}`, textContent: text });
      input.setAttribute('aria-labelledby', span.id);
      l.append(span, input);
      return l;
    };
    this.#source = document.createElement('select');
    this.#setSources(0);
    this.#source.addEventListener('change', () => void this.#guard(this.setSource(this.#source.value as TimelineSource)));
    this.#play = button('Play', () => {
      if (this.#state.playing) this.pause();
      else void this.#guard(this.play());
    });
    this.#rest = button('Rest', () => void this.#guard(this.rest()));
    this.#rest.title = 'Back to the rest pose (the sculpt as made)';
    this.#slider = document.createElement('input');
    this.#slider.type = 'range';
    this.#slider.min = '0';
    this.#slider.step = '1';
    this.#slider.addEventListener('input', () => {
      this.pause();
      void this.#guard(this.seek(Number(this.#slider.value)));
    });
    this.#label = document.createElement('span');
    this.#label.className = 'tuft-frame-label';
    this.#label.setAttribute('aria-live', 'off');
    this.#start = numberInput(() => this.#setRange(Number(this.#start.value), this.#state.end));
    this.#end = numberInput(() => this.#setRange(this.#state.start, Number(this.#end.value)));
    // Key diamonds over the slider (each a button that goes to its frame).
    this.#keys = Object.assign(document.createElement('div'), { className: 'tuft-keys' });
    this.#keys.setAttribute('role', 'group');
    this.#keys.setAttribute('aria-label', 'Keys');
    const frameField = labelled('Frame', this.#slider);
    const track = Object.assign(document.createElement('span'), { className: 'tuft-track' });
    track.append(this.#slider, this.#keys);
    frameField.append(track);
    const key = button('Key', () => this.keyAction('key'));
    key.title = 'Key every emote weight at this frame (K)';
    const prev = button('Previous key', () => void this.#guard(this.toKey(-1)));
    prev.title = 'Alt+[';
    const next = button('Next key', () => void this.#guard(this.toKey(1)));
    next.title = 'Alt+]';
    const del = button('Delete key', () => this.keyAction('delete'));
    this.#keyButtons = [key, prev, next, del];
    const keyRow = Object.assign(document.createElement('span'), { className: 'tuft-key-buttons' });
    keyRow.append(...this.#keyButtons);
    const motionField = labelled('Motion', this.#source);
    motionField.classList.add('tuft-motion-field');
    el.append(
      motionField,
      this.#play,
      this.#rest,
      this.#label,
      keyRow,
      Object.assign(document.createElement('span'), { className: 'tuft-break' }),
      frameField,
      labelled('Start', this.#start),
      labelled('End', this.#end),
    );
    parent.appendChild(el);
    this.#render();
  }

  get state(): TimelineState {
    return { ...this.#state };
  }

  /**
   * A new groom: its own animation is offered (and chosen) when it has one. `motionFrames`: the
   * frames of each demo motion's playback (the core's count), so End is right before the first Play.
   */
  reset(fileFrames: number, fileFps: number, motionFrames: Record<string, number> = {}): void {
    this.pause();
    this.#state = { ...this.#state, active: false, frame: 0, lastMs: 0 };
    this.#setSources(fileFrames);
    const source: TimelineSource = fileFrames > 0 ? 'file' : 'head-turn';
    this.#state.source = source;
    this.#source.value = source;
    const frames = fileFrames > 0 ? fileFrames : (motionFrames[source] ?? 48);
    this.#state = { ...this.#state, frameCount: frames, start: 0, end: frames - 1, fps: fileFrames > 0 ? fileFps : 24, shot: null };
    this.#render();
  }

  /**
   * Puts a shot on the timeline (null: none). A new shot, or one whose frames changed, goes to its
   * first frame; the same shot with new keys stays on its frame, and no shot where there was none
   * leaves the playback as it is (every history change refreshes the shot on the timeline).
   */
  setShot(shot: TimelineShot | null): void {
    const was = this.#state.shot;
    const same = shot && was ? was.name === shot.name && was.start === shot.start && was.end === shot.end && was.motion === shot.motion : !shot && !was;
    this.#state.shot = shot ? { ...shot, keys: [...shot.keys] } : null;
    if (!same) {
      this.pause();
      if (shot) this.#state = { ...this.#state, frame: shot.start, start: shot.start, end: shot.end, active: false };
      else this.#state = { ...this.#state, frame: 0, start: 0, end: this.#state.frameCount - 1, active: false };
    }
    this.#render();
  }

  /** Keys every emote weight on show at the frame shown, or deletes the key there (a shot must be on the timeline). */
  keyAction(what: 'key' | 'delete'): void {
    const s = this.#state;
    if (!s.shot) return;
    if (what === 'delete' && !s.shot.keys.includes(s.frame)) return;
    this.#host.key(what, s.frame);
  }

  /** Goes to the shot's key before (-1) or after (+1) the frame shown. */
  async toKey(dir: -1 | 1): Promise<void> {
    const s = this.#state;
    if (!s.shot) return;
    const keys = s.shot.keys;
    const f = dir < 0 ? keys.filter((k) => k < s.frame).at(-1) : keys.find((k) => k > s.frame);
    if (f === undefined) return;
    this.pause();
    await this.seek(f);
  }

  /** Chooses what plays (back to frame 0). */
  async setSource(source: TimelineSource): Promise<FrameReply> {
    this.pause();
    if (this.#state.shot) throw new Error('a shot is on the timeline: its motion is set in the Shots panel');
    this.#state.source = source;
    this.#source.value = source;
    return this.#begin();
  }

  async #begin(): Promise<FrameReply> {
    const s = this.#state;
    // A demo motion plays its keys and half a second of settling (the core knows its length).
    const src: PlaybackSource = s.source === 'file' ? { kind: 'cache' } : { kind: 'sim', motion: s.source, fps: 24 };
    const r = await this.#run(() => this.#host.start(src));
    const keepRange = s.active && s.frameCount === r.frameCount;
    this.#state = { ...s, active: true, frame: r.frame, frameCount: r.frameCount, fps: r.fps, lastMs: r.ms, start: keepRange ? s.start : 0, end: keepRange ? s.end : r.frameCount - 1 };
    this.#render();
    return r;
  }

  /** Goes to a frame (clamped to the playback, or to the shot); starts a playback if none runs. */
  async seek(frame: number): Promise<ShownFrame> {
    if (this.#state.shot) return this.#coalesced(frame, (f) => this.#shotNow(f));
    if (!this.#state.active) await this.#begin();
    return this.#coalesced(frame, (f) => this.#seekNow(f));
  }

  /** Runs `go` for frame `frame` once the request in flight is done; while one waits, a newer frame replaces it. */
  async #coalesced<T>(frame: number, go: (f: number) => Promise<T>): Promise<T> {
    const [lo, hi] = this.#bounds();
    const f = Math.max(lo, Math.min(hi, Math.round(frame)));
    if (this.#inflight) {
      this.#wanted = f;
      await this.#inflight.catch(() => {});
      if (this.#wanted === null) return go(this.#state.frame);
      const w = this.#wanted;
      this.#wanted = null;
      return go(w);
    }
    return go(f);
  }

  /** The frames the slider runs over. */
  #bounds(): [number, number] {
    const s = this.#state;
    return s.shot ? [s.shot.start, s.shot.end] : [0, s.frameCount - 1];
  }

  async #shotNow(f: number): Promise<ShownFrame> {
    const r = await this.#run(() => this.#host.shotFrame(f));
    this.#state.frame = f;
    this.#state.lastMs = r.ms;
    this.#state.active = this.#state.shot?.motion !== 'none';
    this.#render();
    const [lo, hi] = this.#bounds();
    return { frame: f, frameCount: hi - lo + 1, steps: r.steps, ms: r.ms };
  }

  async #seekNow(f: number): Promise<ShownFrame> {
    const r = await this.#run(() => this.#host.seek(f));
    this.#state.frame = r.frame;
    this.#state.lastMs = r.ms;
    this.#render();
    return r;
  }

  async play(): Promise<void> {
    if (this.#state.playing) return;
    if (!this.#state.active && !this.#state.shot) await this.#begin();
    this.#state.playing = true;
    this.#render();
    this.#lastShown = 0;
    const tick = async (now: number) => {
      if (!this.#state.playing) return;
      const s = this.#state;
      if (!this.#inflight && now - this.#lastShown >= 1000 / s.fps - 2) {
        this.#lastShown = now;
        const next = s.frame >= s.end || s.frame < s.start ? s.start : s.frame + 1;
        await this.#guard(s.shot ? this.#shotNow(next) : this.#seekNow(next));
      }
      if (this.#state.playing) this.#raf = requestAnimationFrame((t) => void tick(t));
    };
    this.#raf = requestAnimationFrame((t) => void tick(t));
  }

  pause(): void {
    if (!this.#state.playing) return;
    this.#state.playing = false;
    cancelAnimationFrame(this.#raf);
    this.#render();
  }

  /** Back to the rest pose; the playback ends. */
  async rest(): Promise<void> {
    this.pause();
    if (!this.#state.active) return;
    await this.#run(() => this.#host.stop());
    this.#state.active = false;
    this.#state.frame = 0;
    this.#render();
  }

  /** Whether a playback shows a frame other than the rest pose. */
  get posed(): boolean {
    return this.#state.active;
  }

  dispose(): void {
    this.pause();
    this.el.remove();
  }

  async #run<T>(f: () => Promise<T>): Promise<T> {
    while (this.#inflight) await this.#inflight.catch(() => {});
    const p = f();
    this.#inflight = p;
    try {
      return await p;
    } finally {
      this.#inflight = null;
    }
  }

  async #guard(p: Promise<unknown>): Promise<void> {
    try {
      await p;
    } catch (e) {
      this.pause();
      this.#onError(e);
    }
  }

  #setRange(start: number, end: number): void {
    const [first, last] = this.#bounds();
    const a = Math.max(first, Math.min(last, Number.isFinite(start) ? Math.round(start) : first));
    const b = Math.max(a, Math.min(last, Number.isFinite(end) ? Math.round(end) : last));
    this.#state.start = a;
    this.#state.end = b;
    this.#render();
  }

  #setSources(fileFrames: number): void {
    this.#source.replaceChildren();
    const opts: [TimelineSource, string][] = fileFrames > 0 ? [['file', `File animation (${fileFrames} frames)`], ...MOTION_LABELS] : MOTION_LABELS;
    for (const [v, text] of opts) {
      const o = document.createElement('option');
      o.value = v;
      o.textContent = text;
      this.#source.appendChild(o);
    }
  }

  #render(): void {
    const s = this.#state;
    const [lo, hi] = this.#bounds();
    this.#play.textContent = s.playing ? 'Pause' : 'Play';
    this.#rest.disabled = !s.active;
    this.#source.disabled = !!s.shot;
    this.#slider.min = String(lo);
    this.#slider.max = String(hi);
    this.#slider.value = String(s.frame);
    this.#label.textContent = s.shot ? `Shot ${s.shot.name} (${s.shot.motion === 'none' ? 'no motion' : s.shot.motion}): ${s.frame} / ${hi}` : s.active ? `${s.frame} / ${hi}` : 'rest';
    for (const [input, v] of [
      [this.#start, s.start],
      [this.#end, s.end],
    ] as const) {
      input.min = String(lo);
      input.max = String(hi);
      if (document.activeElement !== input) input.value = String(v);
    }
    for (const b of this.#keyButtons) b.disabled = !s.shot;
    this.#keyButtons[3].disabled = !s.shot?.keys.includes(s.frame);
    this.#renderKeys(lo, hi);
    this.el.classList.toggle('tuft-timeline-active', s.active);
    this.el.classList.toggle('tuft-timeline-shot', !!s.shot);
  }

  /** One diamond per key of the shot, at its frame along the slider. */
  #renderKeys(lo: number, hi: number): void {
    const keys = this.#state.shot?.keys ?? [];
    const shown = [...this.#keys.children].map((c) => (c as HTMLElement).dataset.frame).join(',');
    if (shown !== keys.join(',')) {
      this.#keys.replaceChildren(
        ...keys.map((k) => {
          const b = button('', () => {
            this.pause();
            void this.#guard(this.seek(k));
          });
          b.className = 'tuft-key';
          b.dataset.frame = String(k);
          b.setAttribute('aria-label', `Key at frame ${k}`);
          b.style.left = `${hi > lo ? ((k - lo) / (hi - lo)) * 100 : 0}%`;
          return b;
        }),
      );
    }
    for (const c of this.#keys.children) (c as HTMLElement).classList.toggle('tuft-key-current', Number((c as HTMLElement).dataset.frame) === this.#state.frame);
  }
}

function button(text: string, onClick: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.addEventListener('click', onClick);
  return b;
}

function numberInput(onChange: () => void): HTMLInputElement {
  const i = document.createElement('input');
  i.type = 'number';
  i.min = '0';
  i.step = '1';
  i.addEventListener('change', onChange);
  return i;
}
