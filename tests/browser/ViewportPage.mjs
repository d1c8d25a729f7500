// Page object for the main screen: the display / LOD panel, the stats and the automation API.
export class ViewportPage {
  constructor(page) {
    this.page = page;
    this.canvas = page.getByLabel('Groom viewport');
    this.progress = page.getByRole('progressbar', { name: 'Loading groom' });
    this.stats = page.getByRole('status', { name: 'Viewport statistics' });
  }

  async open(query = 'size=0.02&hairs=20000&lod=1&points=8') {
    await this.page.goto(`./?${query}`);
    await this.page.evaluate(() => window.tuft.ready);
  }

  state() {
    return this.page.evaluate(() => window.tuft.state());
  }

  /** The drawn render hairs: the SHA-256 of their instance data, their count, layer starts and dropped roots. */
  renderHairsHash() {
    return this.page.evaluate(async () => {
      const r = window.tuft.renderHairData();
      const arrays = [r.layerStart, r.triangle, r.uv, r.guides, r.weights];
      const bytes = new Uint8Array(arrays.reduce((n, a) => n + a.byteLength, 0));
      let at = 0;
      for (const a of arrays) {
        bytes.set(new Uint8Array(a.buffer, a.byteOffset, a.byteLength), at);
        at += a.byteLength;
      }
      const hash = Array.from(new Uint8Array(await crypto.subtle.digest('SHA-256', bytes)), (b) => b.toString(16).padStart(2, '0')).join('');
      return { hash, count: r.triangle.length, layerStart: Array.from(r.layerStart), dropped: r.dropped };
    });
  }

  toggle(name) {
    return this.page.getByRole('checkbox', { name, exact: true });
  }

  slider(name) {
    return this.page.getByRole('textbox', { name }).or(this.page.getByRole('spinbutton', { name }));
  }

  /** Counts pixels of the rendered canvas that differ from the background. */
  async foregroundPixels() {
    await this.page.evaluate(() => window.tuft.frame());
    return this.page.evaluate(() => {
      const c = document.querySelector('.tuft-viewport canvas');
      const gl = c.getContext('webgl2');
      const w = gl.drawingBufferWidth;
      const h = gl.drawingBufferHeight;
      const px = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      let n = 0;
      let warm = 0;
      for (let i = 0; i < px.length; i += 4) {
        const [r, g, b] = [px[i], px[i + 1], px[i + 2]];
        if (Math.abs(r - 0x1d) + Math.abs(g - 0x21) + Math.abs(b - 0x26) > 24) n++;
        if (r > g + 40 && r > b + 60) warm++;
      }
      return { total: w * h, foreground: n, warm };
    });
  }
}
