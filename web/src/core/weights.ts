/** Mover weights out of the core as plain arrays (shared by the groom's and the mover's facades; not exported). */
import type { WasmMoverWeights } from './pkg/tuft_wasm.js';
import type { MoverWeights } from './types.js';

/** Plain arrays of the layers' weights in `w` (which is freed). */
export function takeWeights(w: WasmMoverWeights): MoverWeights[] {
  try {
    return Array.from(w.layers(), (layer) => ({
      layer,
      style: w.style(layer),
      offsets: w.offsets(layer),
      indices: w.indices(layer),
      real: w.real(layer),
      complex: w.complex(layer),
      identity: w.identity(layer),
      report: w.report(layer),
    }));
  } finally {
    w.free();
  }
}
