/**
 * Keeps the worker's pick scene in step with what the viewport draws, at the
 * least cost: an edit's rows are handed over as they are made; a playback
 * frame only when a pick (or an idle refit) needs it, so playing costs no
 * copies; and the boxes are refitted once the worker has been idle (300 ms
 * after an edit, a second after a frame, i.e. a paused timeline), so a click
 * then pays no refit. A message arriving first puts the refit off again, so
 * brush steps and playback never wait behind it.
 */
import type { Groom, PickScene, Playback } from '../core/tuft.js';
import type { Change } from '../core/session.js';
import type { FrameReply } from './protocol.js';

export class PickSync {
  #timer: ReturnType<typeof setTimeout> | undefined;
  #delay = 0;
  /** The playback frame on show, not yet told to the pick scene. */
  #pending: Playback | null = null;
  /** Points per render hair the last pick asked for (the refit prepares for it). */
  pointsPerHair = 16;

  /**
   * `scene`: the groom and pick scene on show (null before one is loaded);
   * `layersOf`: what a frame draws of each sim layer.
   */
  constructor(
    readonly scene: () => { groom: Groom; pick: PickScene } | null,
    readonly layersOf: (pb: Playback) => FrameReply['layers'],
  ) {}

  /** Asks for a refit once the worker has been idle `ms` (the shortest asked for wins). */
  refitWhenIdle(ms: number): void {
    this.#delay = this.#delay ? Math.min(this.#delay, ms) : ms;
  }

  /** A message arrived: the refit waits. */
  hold(): void {
    clearTimeout(this.#timer);
  }

  /** The message is answered: the refit asked for runs if nothing else comes first. */
  schedule(): void {
    clearTimeout(this.#timer);
    if (!this.#delay) return;
    this.#timer = setTimeout(() => {
      this.#delay = 0;
      this.sync();
      this.scene()?.pick.prepare(this.pointsPerHair);
    }, this.#delay);
  }

  /** A playback frame is on show (handed over when needed). */
  framePlayed(pb: Playback): void {
    this.#pending = pb;
    this.refitWhenIdle(1000);
  }

  /** The playback stopped or was replaced: no frame is pending. */
  dropFrame(): void {
    this.#pending = null;
  }

  /** Hands the pending playback frame to the pick scene. */
  sync(): void {
    const pb = this.#pending;
    const s = this.scene();
    if (!pb || !s) return;
    this.#pending = null;
    const p = s.pick;
    p.setScalp(pb.scalp(), pb.scalpNormals());
    for (const l of this.layersOf(pb)) {
      p.setPoints(l.layer, l.points);
      p.setRootNormals(l.layer, l.rootNormals);
      p.setStyle(l.layer, l.styleSources.length, l.stylePoints);
    }
  }

  /** Tells the pick scene what a change redraws (before its arrays are transferred). */
  change(change: Change): void {
    const p = this.scene()?.pick;
    if (!p) return;
    for (const l of change.layers) {
      p.setRows(l.layer, l.rows, l.points);
      p.setStyle(l.layer, l.styleSources.length, l.stylePoints);
    }
    if (change.layers.length) this.refitWhenIdle(300);
  }

  /** Back to the rest scalp and root normals (the playback stopped). */
  rest(): void {
    const s = this.scene();
    if (!s) return;
    const scalp = s.groom.scalp();
    s.pick.setScalp(scalp.positions, scalp.normals);
    s.groom.layers.forEach((_, i) => s.pick.setRootNormals(i, s.groom.curves(i).rootNormals));
  }
}
