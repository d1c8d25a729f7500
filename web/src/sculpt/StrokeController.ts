/**
 * The stroke pipeline: turns the pointer's events into brush steps for the
 * core worker, one in flight at a time (the latest position waits, older
 * ones merge), grow, puff and smooth spaced by distance travelled, and a
 * record of every step (its targets, brush, view and timings) for tests.
 */
import type { BrushKind, BrushStep } from '../core/tuft.js';
import type { BrushSettings, StrokeRecord } from '../app/api.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { EditOp, EditReply, StrokeTargets } from '../worker/protocol.js';
import { TOOL_LABELS } from './PointerTool.js';

export const BRUSHES: BrushKind[] = ['comb', 'grow', 'puff', 'smooth', 'rotate'];

/** What a stroke asks of the app. */
export interface StrokeHost {
  /** Runs an edit in the worker, in order with every other. */
  edit(op: EditOp): Promise<EditReply>;
  /** Style guides a brush acts on: the selected ones if any are selected, else every pickable one. */
  targets(): StrokeTargets[];
  /** Whether any style guide is selected (rotate then turns the selection, whatever the radius). */
  anyStyleSelected(): boolean;
}

/** The latest brush step's timings, as `state().timings` reports them. */
export interface StrokeTimings {
  brushCoreMs?: number;
  brushFrameMs?: number;
}

interface StrokeState {
  kind: BrushKind;
  invert: boolean;
  /** The pen's pressure at the latest event (1 for a mouse). */
  pressure: number;
  /** Pixels travelled since the last step (grow, puff, smooth: spaced steps). */
  travel: number;
  /** The pointer's latest position. */
  at: [number, number];
  last: [number, number];
  pending: [number, number] | null;
  inflight: Promise<void> | null;
  record: StrokeRecord[];
  /** Pointer time of the oldest event in the step being sent. */
  t0: number;
}

const drags = (k: BrushKind) => k === 'comb' || k === 'rotate';

export class StrokeController {
  #stroke: StrokeState | null = null;

  constructor(
    readonly viewport: Viewport,
    readonly brush: BrushSettings,
    readonly host: StrokeHost,
    readonly timings: StrokeTimings,
  ) {}

  begin(kind: BrushKind, x: number, y: number, invert: boolean, pressure = 1): void {
    if (!this.#stroke) this.viewport.beginInteraction();
    this.#stroke = { kind, invert, pressure, travel: 0, at: [x, y], last: [x, y], pending: null, inflight: null, record: [], t0: performance.now() };
    void this.host.edit({ op: 'strokeBegin', label: TOOL_LABELS[kind].toLowerCase() }).catch(() => {});
    // Brushes that act where they are (not by dragging) act on the press too.
    if (!drags(kind)) this.#send([x, y], [x, y]);
  }

  /** Pixels between the steps of grow, puff and smooth (a quarter of the radius). */
  #spacing(): number {
    return Math.max(2, this.brush.radius / 4);
  }

  move(x: number, y: number, pressure = 1): void {
    const s = this.#stroke;
    if (!s) return;
    s.pressure = pressure;
    if (!drags(s.kind)) {
      // Spaced by distance, not by events: a fast drag acts as much as a slow one.
      s.travel += Math.hypot(x - s.at[0], y - s.at[1]);
      s.at = [x, y];
      if (s.travel < this.#spacing()) return;
    }
    if (!s.pending) s.t0 = performance.now();
    s.pending = [x, y];
    this.#pump();
  }

  #pump(): void {
    const s = this.#stroke;
    if (!s || s.inflight || !s.pending) return;
    const to = s.pending;
    s.pending = null;
    this.#send(s.last, to);
  }

  #send(from: [number, number], to: [number, number]): void {
    const s = this.#stroke!;
    const b = this.brush;
    const targets = this.host.targets();
    const sign = s.kind === 'grow' && b.shrink !== s.invert ? -1 : 1;
    const drag = drags(s.kind);
    const brush: BrushStep = {
      kind: s.kind,
      // Dragging brushes act from where the pointer was; the others where it is.
      center: drag ? from : to,
      delta: [to[0] - from[0], to[1] - from[1]],
      radius: b.radius,
      // Grow's own step bound (4 % × strength a step) sets its pace; a pen's pressure scales it.
      strength: sign * b.strength * s.pressure,
      falloff: b.falloff,
      bend: b.bend,
      ignoreRadius: s.kind === 'rotate' && this.host.anyStyleSelected(),
      symmetry: b.symmetry,
    };
    if (!drag && s.travel > 0) {
      const n = Math.min(16, Math.max(1, Math.floor(s.travel / this.#spacing())));
      s.travel = Math.max(0, s.travel - n * this.#spacing());
      brush.repeat = n;
    }
    s.last = to;
    const view = this.viewport.view();
    const record: StrokeRecord = { targets: targets.map((t) => ({ layer: t.layer, sources: Array.from(t.sources) })), brush: { ...brush }, view };
    s.record.push(record);
    const t0 = s.t0;
    s.inflight = this.host
      .edit({ op: 'strokeStep', targets, brush, view })
      .then(async (r) => {
        this.timings.brushCoreMs = record.coreMs = r.ms;
        await this.viewport.nextFrame();
        this.timings.brushFrameMs = record.frameMs = performance.now() - t0;
      })
      .catch(() => {})
      .finally(() => {
        s.inflight = null;
        s.t0 = performance.now();
        this.#pump();
      });
  }

  /** Ends the stroke once its steps are done (one undoable edit); its record. */
  async end(): Promise<StrokeRecord[]> {
    const s = this.#stroke;
    if (!s) return [];
    while (s.inflight || s.pending) {
      if (s.inflight) await s.inflight;
      else this.#pump();
    }
    this.#stroke = null;
    this.viewport.endInteraction();
    await this.host.edit({ op: 'strokeEnd' });
    await this.viewport.nextFrame();
    return s.record;
  }

  /** A scripted stroke through `points` (CSS pixels), one step per point; see TuftApi.stroke. */
  async stroke(tool: BrushKind, points: [number, number][], brush: Partial<BrushSettings> = {}): Promise<StrokeRecord[]> {
    if (!BRUSHES.includes(tool)) throw new Error(`'${tool}' is not a brush; expected ${BRUSHES.join(', ')}`);
    if (points.length < 1) throw new Error('a stroke needs at least one point');
    Object.assign(this.brush, brush);
    this.begin(tool, points[0][0], points[0][1], false);
    for (const p of points.slice(1)) {
      this.move(p[0], p[1]);
      // One step per point: wait for it before the next.
      while (this.#stroke?.inflight) await this.#stroke.inflight;
    }
    return this.end();
  }
}
