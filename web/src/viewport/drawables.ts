/**
 * What the viewport draws of a groom: its textures, the scalp, the render
 * hairs and the two kinds of guides (a file of its own so the GPU picker and
 * the viewport both import it without importing each other).
 */
import type { GroomTextures } from './GroomTextures.js';
import type { RenderHairs } from './RenderHairs.js';
import type { Scalp } from './Scalp.js';
import type { SimGuides, StyleGuides } from './Guides.js';

export interface GroomDrawables {
  textures: GroomTextures;
  scalp: Scalp;
  renderHairs: RenderHairs;
  simGuides: SimGuides;
  styleGuides: StyleGuides;
}
