/**
 * The timeline: where the sim guides' motion comes from (a demo motion run
 * by Tuft's solver, or the file's own animation), play/pause, back to the
 * rest pose, a frame slider to scrub, and the frame range that plays.
 * Every control's accessible name is the text it shows.
 *
 * The component owns no numerics: it asks its host for frames (the core
 * worker simulates and styles them) and draws nothing itself. Playback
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
  #state: TimelineState = { active: false, playing: false, source: 'head-turn', frame: 0, frameCount: 48, start: 0, end: 47, fps: 24, lastMs: 0 };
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
    el.append(
      labelled('Motion', this.#source),
      this.#play,
      this.#rest,
      this.#label,
      Object.assign(document.createElement('span'), { className: 'tuft-break' }),
      labelled('Frame', this.#slider),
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
    this.#state = { ...this.#state, frameCount: frames, start: 0, end: frames - 1, fps: fileFrames > 0 ? fileFps : 24 };
    this.#render();
  }

  /** Chooses what plays (back to frame 0). */
  async setSource(source: TimelineSource): Promise<FrameReply> {
    this.pause();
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

  /** Goes to a frame (clamped to the playback); starts a playback if none runs. */
  async seek(frame: number): Promise<FrameReply> {
    if (!this.#state.active) await this.#begin();
    const f = Math.max(0, Math.min(this.#state.frameCount - 1, Math.round(frame)));
    if (this.#inflight) {
      this.#wanted = f;
      await this.#inflight.catch(() => {});
      if (this.#wanted === null) return this.#seekNow(this.#state.frame);
      const w = this.#wanted;
      this.#wanted = null;
      return this.#seekNow(w);
    }
    return this.#seekNow(f);
  }

  async #seekNow(f: number): Promise<FrameReply> {
    const r = await this.#run(() => this.#host.seek(f));
    this.#state.frame = r.frame;
    this.#state.lastMs = r.ms;
    this.#render();
    return r;
  }

  async play(): Promise<void> {
    if (this.#state.playing) return;
    if (!this.#state.active) await this.#begin();
    this.#state.playing = true;
    this.#render();
    this.#lastShown = 0;
    const tick = async (now: number) => {
      if (!this.#state.playing) return;
      const s = this.#state;
      if (!this.#inflight && now - this.#lastShown >= 1000 / s.fps - 2) {
        this.#lastShown = now;
        const next = s.frame >= s.end || s.frame < s.start ? s.start : s.frame + 1;
        await this.#guard(this.#seekNow(next));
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
    const last = this.#state.frameCount - 1;
    const a = Math.max(0, Math.min(last, Number.isFinite(start) ? Math.round(start) : 0));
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
    this.#play.textContent = s.playing ? 'Pause' : 'Play';
    this.#rest.disabled = !s.active;
    this.#slider.max = String(s.frameCount - 1);
    this.#slider.value = String(s.frame);
    this.#label.textContent = s.active ? `${s.frame} / ${s.frameCount - 1}` : 'rest';
    for (const [input, v] of [
      [this.#start, s.start],
      [this.#end, s.end],
    ] as const) {
      input.max = String(s.frameCount - 1);
      if (document.activeElement !== input) input.value = String(v);
    }
    this.el.classList.toggle('tuft-timeline-active', s.active);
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
