// Page object for opening and exporting grooms: the File panel, the hidden
// file input behind "Open groom…", drag and drop, and the error alert.
import { readFileSync } from 'node:fs';

export const FIXTURES = new URL('../fixtures/grooms/', import.meta.url).pathname;

export class FilesPage {
  constructor(page) {
    this.page = page;
    this.openButton = page.getByRole('button', { name: 'Open groom…' });
    this.exportUsda = page.getByRole('button', { name: 'Export USD (.usda)' });
    this.input = page.getByLabel('Open groom files');
    this.alert = page.getByRole('alert');
    this.title = page.locator('.tuft-groom-name');
  }

  /** Opens files through the file picker (as a user clicking "Open groom…"). */
  async pick(paths) {
    const chooser = this.page.waitForEvent('filechooser');
    await this.openButton.click();
    await (await chooser).setFiles(paths);
  }

  /** Drops files (name + bytes) onto the page, as a drag from the desktop. */
  async drop(files) {
    const payload = files.map((f) => ({ name: f.name, bytes: Array.from(f.bytes) }));
    const dt = await this.page.evaluateHandle((fs) => {
      const d = new DataTransfer();
      for (const f of fs) d.items.add(new File([new Uint8Array(f.bytes)], f.name));
      return d;
    }, payload);
    await this.page.dispatchEvent('.tuft-viewport', 'dragenter', { dataTransfer: dt });
    await this.page.dispatchEvent('.tuft-viewport', 'drop', { dataTransfer: dt });
  }

  fixture(rel) {
    return { name: rel.split('/').pop(), bytes: readFileSync(FIXTURES + rel) };
  }

  /** Waits until the groom from `source` is on show. */
  async waitForSource(source) {
    await this.page.waitForFunction((s) => window.tuft.state().source === s, source, { timeout: 30_000 });
  }
}

/** A minimal GLB (glTF 2.0 binary) of an n × n grid of quads as triangles in y = 0. */
export function gridGlb(n) {
  const pos = [];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) pos.push(i / n, 0, j / n);
  const idx = [];
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const v = j * (n + 1) + i;
      idx.push(v, v + n + 1, v + n + 2, v, v + n + 2, v + 1);
    }
  const p = Buffer.from(new Float32Array(pos).buffer);
  const ix = Buffer.from(new Uint16Array(idx).buffer);
  const pad = (b, c) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, c)]);
  const bin = pad(Buffer.concat([p, pad(ix, 0)]), 0);
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0, translation: [0, 0, 0] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [{ byteLength: bin.length }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: p.length },
      { buffer: 0, byteOffset: p.length, byteLength: ix.length },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: pos.length / 3, type: 'VEC3', min: [0, 0, 0], max: [1, 0, 1] },
      { bufferView: 1, componentType: 5123, count: idx.length, type: 'SCALAR' },
    ],
  };
  const j = pad(Buffer.from(JSON.stringify(json)), 0x20);
  const header = Buffer.alloc(12);
  header.write('glTF', 0, 'latin1');
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + j.length + 8 + bin.length, 8);
  const chunk = (b, type) => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(b.length, 0);
    h.writeUInt32LE(type, 4);
    return Buffer.concat([h, b]);
  };
  return Buffer.concat([header, chunk(j, 0x4e4f534a), chunk(bin, 0x004e4942)]);
}

/** A .hair file (Cem Yuksel) of k × k strands growing up from the unit square. */
export function hairGrid(k, points = 6) {
  const strands = [];
  for (let j = 0; j < k; j++)
    for (let i = 0; i < k; i++) {
      const x = (i + 0.5) / k;
      const z = (j + 0.5) / k;
      strands.push(Array.from({ length: points }, (_, t) => [x + 0.02 * t, 0.05 * t, z]));
    }
  const total = strands.length * points;
  const b = Buffer.alloc(128 + 2 * strands.length + 12 * total);
  b.write('HAIR', 0, 'latin1');
  b.writeUInt32LE(strands.length, 4);
  b.writeUInt32LE(total, 8);
  b.writeUInt32LE(3, 12);
  let o = 128;
  for (const s of strands) (b.writeUInt16LE(s.length - 1, o), (o += 2));
  for (const s of strands) for (const p of s) for (const x of p) (b.writeFloatLE(x, o), (o += 4));
  return b;
}
