/** A small readout of frame time and drawn counts. */
export interface StatsValues {
  frameMs: number;
  renderHairsDrawn: number;
  renderHairsTotal: number;
  pointsPerHair: number;
  simGuidesDrawn: number;
  styleGuidesDrawn: number;
  scalpVertices: number;
  scalpFaces: number;
  gpuBytesPerHair: number;
}

const fmt = (n: number) => n.toLocaleString('en-US');

export class StatsReadout {
  readonly el: HTMLElement;

  constructor(parent: HTMLElement) {
    this.el = document.createElement('div');
    this.el.className = 'tuft-stats';
    this.el.setAttribute('role', 'status');
    this.el.setAttribute('aria-label', 'Viewport statistics');
    parent.appendChild(this.el);
  }

  update(s: StatsValues): void {
    this.el.innerHTML = '';
    const rows: [string, string][] = [
      ['frame', `${s.frameMs.toFixed(1)} ms`],
      ['render hairs', `${fmt(s.renderHairsDrawn)} / ${fmt(s.renderHairsTotal)} × ${s.pointsPerHair} pts`],
      ['sim guides', fmt(s.simGuidesDrawn)],
      ['style guides', fmt(s.styleGuidesDrawn)],
      ['scalp', `${fmt(s.scalpVertices)} verts, ${fmt(s.scalpFaces)} faces`],
      ['GPU / hair', `${s.gpuBytesPerHair} B`],
    ];
    for (const [k, v] of rows) {
      const row = document.createElement('div');
      const a = document.createElement('span');
      a.textContent = k;
      const b = document.createElement('b');
      b.textContent = v;
      b.dataset.stat = k.replace(/[^a-z]+/g, '-');
      row.append(a, b);
      this.el.appendChild(row);
    }
  }
}
