/**
 * Picking in the app: a click picks on the CPU in the core worker (its BVHs of what is drawn), a
 * box picks on the GPU id buffer; both apply the hits to the picker's selection. And the question
 * Regenerate asks before it changes the style guides.
 */
import type { CurveRef, SelectMode } from '../picker/PickerModel.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { CoreClient } from '../worker/CoreClient.js';
import type { EditOp, EditReply } from '../worker/protocol.js';
import type { GroomView } from './GroomView.js';

export interface PickHost {
  readonly viewport: Viewport;
  readonly view: GroomView;
  readonly core: CoreClient;
  readonly timings: { pickMs?: number; pickCoreMs?: number };
}

export async function pickAt(app: PickHost, x: number, y: number, mode: SelectMode): Promise<CurveRef | null> {
  const d = app.viewport.groom;
  const m = app.view.model;
  if (!d || !m) return null;
  // Picked on the CPU in the core worker, from its BVHs of what is drawn.
  const pickable = d.simGuides.layers.map((_, l) => ({
    renderHairs: m.isPickable('renderHairs', l),
    simGuides: m.isPickable('simGuides', l),
    styleGuides: m.isPickable('styleGuides', l),
  }));
  const hairsDrawn = d.renderHairs.layers.map((h) => h.geometry.instanceCount);
  const t0 = performance.now();
  const r = await app.core.pick(app.viewport.view(), {
    x,
    y,
    radius: 8,
    scalpOccludes: app.view.showScalp,
    pickable,
    hairsDrawn,
    pointsPerHair: d.renderHairs.pointsPerHair,
  });
  app.timings.pickMs = performance.now() - t0;
  app.timings.pickCoreMs = r.ms;
  const ref = r.hit ? app.view.hitRef(r.hit) : null;
  if (ref) m.select([ref], mode);
  else if (mode === 'replace') m.selectNone();
  await app.viewport.nextFrame();
  return ref;
}

export async function boxSelect(app: PickHost, x0: number, y0: number, x1: number, y1: number, mode: SelectMode): Promise<CurveRef[]> {
  const p = app.viewport.picker;
  const m = app.view.model;
  if (!p || !m) return [];
  const hits = await p.pickBox(x0, y0, x1, y1, app.viewport.cssSize(), (k, l) => m.isPickable(k, l), app.view.showScalp);
  app.timings.pickMs = p.lastMs;
  const refs = hits.map((h) => app.view.hitRef(h));
  m.select(refs, mode);
  await app.viewport.nextFrame();
  return refs;
}

/** Regenerate asks first when a carried sim guide would end farther than this (% of its length) from where it is. */
const CARRY_WARN_PERCENT = 25;

/**
 * Whether to regenerate at `percent` %: yes unless the new set would keep some layer's sculpt only
 * roughly (a sim guide more than CARRY_WARN_PERCENT of its length from where it is) and the artist
 * says no (then the prepared set is dropped).
 */
export async function askRegenerate(edit: (op: EditOp) => Promise<EditReply>, names: readonly { name: string }[], percent: number, seed: number): Promise<boolean> {
  const r = await edit({ op: 'previewRegenerate', percent, seed });
  const rough = (r.carry ?? []).filter((c) => c.worstPercent > CARRY_WARN_PERCENT);
  if (!rough.length) return true;
  const list = rough.map((c) => `${names[c.layer]?.name ?? `layer ${c.layer}`} (a guide up to ${Math.round(c.worstPercent)} % of its length off)`).join(', ');
  if (window.confirm(`At ${percent} % the new style guides keep the sculpt only roughly on ${list}. Regenerate anyway? (Undo brings the current sculpt back.)`)) return true;
  await edit({ op: 'cancelRegenerate' });
  return false;
}
