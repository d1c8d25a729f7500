/**
 * Opening grooms: the demo creature, a groom URL, files chosen or dropped
 * on the page (a groom and optionally its scalp mesh), and the last groom
 * edited on reload. Asks before replacing unsaved work, and says in the
 * browser's terms what is wrong with a file that does not open.
 */
import { GLTF_EXTENSIONS, gltfScalp } from '../files/gltfScalp.js';
import { hashBytes, type GroomRef } from '../persist/sessionFile.js';
import type { CoreClient } from '../worker/CoreClient.js';
import type { FileBytes, GroomPayload, OpenBody } from '../worker/protocol.js';
import type { AppOptions } from './api.js';
import type { Messages } from './Messages.js';
import { extension, fetchFile, message } from './util.js';

/** Extensions of files that can only be a scalp. */
const MESH_EXTENSIONS = ['obj', 'ply', 'tfxmesh', ...GLTF_EXTENSIONS];
const OPEN_ACCEPT = '.usda,.usdc,.usdz,.usd,.abc,.hair,.data,.tfx,.bin,.obj,.ply,.tfxmesh,.gltf,.glb';

/** The sample grooms the app offers (File → Open sample), in `public/samples/` with their licences. */
export const SAMPLES = [
  { id: 'sintel', label: 'Sintel (hair + bust)', files: ['sintel/sintel_hair.tfx', 'sintel/sintel.obj'] },
  { id: 'ratboy', label: 'Ratboy (mohawk + body)', files: ['ratboy/Ratboy_mohawk.tfx', 'ratboy/Ratboy_body.tfxmesh'] },
] as const;

export type SampleId = (typeof SAMPLES)[number]['id'];

/** What the loader asks of the app. */
export interface LoaderHost {
  /** Whether the groom on show has edits not exported (opening another asks first). */
  unsaved(): boolean;
  /** Puts a loaded groom on screen; `files` are what it was opened from (null for the demo). */
  show(g: GroomPayload, ref: GroomRef, files: FileBytes[] | null): Promise<void>;
  /** Imports a session file chosen in the File menu. */
  importSession(json: string, name: string): Promise<void>;
  /** The files of the groom edited last, from the autosave. */
  lastFiles(): Promise<FileBytes[] | null>;
}

export class GroomLoader {
  /** The URLs the groom on show was opened from (groom, scalp), or null (the demo, or local files). */
  sourceUrls: string[] | null = null;
  readonly #files: HTMLInputElement;
  readonly #session: HTMLInputElement;
  /**
   * The latest load, settled. Loads run one at a time in the order asked: each is on screen, its
   * autosave restored, before the next is sent, so the groom shown is always the one the worker holds.
   */
  #turn: Promise<unknown> = Promise.resolve();

  constructor(
    root: HTMLElement,
    readonly core: CoreClient,
    readonly options: AppOptions,
    readonly messages: Messages,
    readonly host: LoaderHost,
  ) {
    this.#files = this.#input(root, OPEN_ACCEPT, 'Open groom files', true, (files) => this.open(files));
    this.#session = this.#input(root, '.json,application/json', 'Import session file', false, async ([f]) => this.host.importSession(await f.text(), f.name));
    this.#installDrop(root);
  }

  /** Asks for groom files (File → Open groom…). */
  chooseGroom(): void {
    this.#files.click();
  }

  /** Asks for a session file (File → Import session…). */
  chooseSession(): void {
    this.#session.click();
  }

  #input(root: HTMLElement, accept: string, label: string, multiple: boolean, use: (files: File[]) => Promise<unknown>): HTMLInputElement {
    const input = document.createElement('input');
    input.type = 'file';
    input.multiple = multiple;
    input.accept = accept;
    input.hidden = true;
    input.setAttribute('aria-label', label);
    input.addEventListener('change', () => {
      const files = Array.from(input.files ?? []);
      input.value = '';
      // A failure is on screen already.
      if (files.length) use(files).catch(() => {});
    });
    root.appendChild(input);
    return input;
  }

  /** Drag and drop anywhere on the app opens what is dropped. */
  #installDrop(root: HTMLElement): void {
    const overlay = document.createElement('div');
    overlay.className = 'tuft-drop';
    overlay.textContent = 'Drop a groom file (and its scalp mesh) to open it';
    overlay.hidden = true;
    root.appendChild(overlay);
    let depth = 0;
    root.addEventListener('dragenter', (e) => {
      if (!e.dataTransfer?.types.includes('Files')) return;
      depth++;
      overlay.hidden = false;
    });
    root.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) overlay.hidden = true;
    });
    root.addEventListener('dragover', (e) => e.preventDefault());
    root.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      overlay.hidden = true;
      const files = Array.from(e.dataTransfer?.files ?? []);
      if (files.length) this.open(files).catch(() => {});
    });
  }

  /** Opens a sample groom with its scalp (asks first when the groom on show has unsaved edits). */
  async openSample(id: SampleId): Promise<void> {
    const s = SAMPLES.find((x) => x.id === id);
    const base = this.options.samplesUrl;
    if (!s || !base) throw new Error(`no sample '${id}' is offered here (expected ${SAMPLES.map((x) => x.id).join(' or ')})`);
    const root = new URL(base, document.baseURI);
    let files: FileBytes[];
    try {
      files = await Promise.all(s.files.map((f) => fetchFile(new URL(f, root).href)));
    } catch (e) {
      this.messages.showError(`Could not open the sample ${s.label}: ${message(e)}`);
      throw e;
    }
    await this.open(files);
  }

  /** What opens first: the options' groom URL, else the groom edited last, else the demo creature. */
  async start(): Promise<void> {
    const o = this.options;
    if (o.groomUrl) {
      const urls = [o.groomUrl, ...(o.scalpUrl ? [o.scalpUrl] : [])];
      let files: FileBytes[];
      try {
        files = await Promise.all(urls.map(fetchFile));
      } catch (e) {
        this.messages.error = message(e);
        this.messages.showError(`Could not open: ${this.messages.error}`);
        throw e;
      }
      await this.open(files, false);
      this.sourceUrls = urls;
      return;
    }
    // Reopen the groom edited last when it was a file (its bytes are in the autosave).
    if (o.restore) {
      const last = await this.host.lastFiles();
      if (last) {
        try {
          await this.open(last, false);
          return;
        } catch {
          // Fall back to the demo; the error is on screen.
        }
      }
    }
    await this.#loadDemo();
  }

  /** Runs one load (asking the core and showing what it made) after every load asked before it. */
  #inTurn(load: () => Promise<void>): Promise<void> {
    const mine = this.#turn.then(load);
    this.#turn = mine.catch(() => {});
    return mine;
  }

  #loadDemo(): Promise<void> {
    return this.#inTurn(() => this.#demo());
  }

  async #demo(): Promise<void> {
    const o = this.options;
    const show = (stage: string, fraction: number) => this.messages.report(stage, fraction);
    show('generating demo creature', 0);
    try {
      const g = await this.core.demo({ size: o.size, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent }, show);
      await this.host.show(g, { kind: 'demo', size: o.size, seed: o.seed, stylePercent: o.stylePercent }, null);
    } catch (e) {
      this.messages.hideProgress();
      this.messages.error = message(e);
      this.messages.showError(`Could not load the groom: ${this.messages.error}`);
      throw e;
    }
  }

  /** Opens a groom (and optionally its scalp); see TuftApi.open. Loads asked together open in turn: the last one stays on show. */
  open(files: (File | FileBytes)[], askIfUnsaved = true): Promise<void> {
    // The caller's bytes are copied now: it may reuse them before this load's turn.
    const own = files.map((f) => (f instanceof File ? f : { name: f.name, bytes: f.bytes.slice() }));
    return this.#inTurn(() => this.#open(own, askIfUnsaved));
  }

  async #open(files: (File | FileBytes)[], askIfUnsaved: boolean): Promise<void> {
    const read = async (f: File | FileBytes): Promise<FileBytes> => (f instanceof File ? { name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) } : f);
    const m = this.messages;
    const show = (stage: string, fraction: number) => m.report(stage, fraction);
    m.restart();
    this.sourceUrls = null;
    let groomFile: FileBytes | null = null;
    try {
      if (files.length === 0 || files.length > 2) throw new Error('open one groom file, and optionally one scalp mesh');
      const all = await Promise.all(files.map(read));
      const meshes = all.filter((f) => MESH_EXTENSIONS.includes(extension(f.name)));
      const grooms = all.filter((f) => !MESH_EXTENSIONS.includes(extension(f.name)));
      // Two grooms: the second one's mesh is the scalp (a USD scalp file).
      const groom = grooms[0] ?? null;
      const scalpFile = meshes[0] ?? grooms[1] ?? null;
      if (!groom) throw new Error(`${all.map((f) => f.name).join(', ')}: a scalp mesh alone is not a groom; open it together with a groom file`);
      groomFile = { name: groom.name, bytes: groom.bytes.slice() };
      // Kept for the autosave (the worker receives transferred copies).
      const keep = [groom, ...(scalpFile ? [scalpFile] : [])].map((f) => ({ name: f.name, bytes: f.bytes.slice() }));
      const ref: GroomRef = {
        kind: 'file',
        name: groom.name,
        bytes: groom.bytes.length,
        hash: hashBytes(groom.bytes),
        ...(scalpFile ? { scalp: { name: scalpFile.name, bytes: scalpFile.bytes.length, hash: hashBytes(scalpFile.bytes) } } : {}),
      };
      show(`reading ${groom.name}`, 0);
      let scalp: OpenBody['scalp'];
      if (scalpFile && GLTF_EXTENSIONS.includes(extension(scalpFile.name))) {
        scalp = { name: scalpFile.name, mesh: await gltfScalp(scalpFile.bytes, scalpFile.name) };
      } else if (scalpFile) {
        scalp = scalpFile;
      }
      const o = this.options;
      const req = { groom, scalp, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent };
      let g: GroomPayload;
      if (askIfUnsaved && this.host.unsaved()) {
        // Asked once the file is known to open (and what it holds), never for one that fails.
        const c = await this.core.check(req, show);
        m.hideProgress();
        const what = `${c.source} (${c.curves.toLocaleString()} curves in ${c.layers} layer${c.layers === 1 ? '' : 's'})`;
        if (!window.confirm(`Open ${what}? The sculpt on the groom on show is autosaved but not exported.`)) {
          await this.core.discard();
          return;
        }
        g = await this.core.commit(show);
      } else {
        g = await this.core.open(req, show);
      }
      await this.host.show(g, ref, keep);
    } catch (e) {
      m.hideProgress();
      const text = message(e);
      if (groomFile && /: no scalp mesh/.test(text)) {
        // Said in the browser's terms: the fix is a second file, chosen here.
        const g = groomFile;
        m.showError(`${g.name} has no scalp mesh, the surface its hair grows from. Choose the mesh to open it with (.obj, .ply, .usd or .glb).`, {
          label: 'Choose scalp mesh…',
          run: () => this.#chooseScalpFor(g),
        });
      } else {
        m.showError(`Could not open: ${text}`);
      }
      throw e;
    }
  }

  /** Asks for a scalp mesh file and opens `groom` with it. */
  #chooseScalpFor(groom: FileBytes): void {
    const input = document.createElement('input');
    input.type = 'file';
    input.accept = [...MESH_EXTENSIONS, 'usd', 'usda', 'usdc', 'usdz'].map((e) => `.${e}`).join(',');
    input.addEventListener('change', () => {
      const f = input.files?.[0];
      if (f) this.open([groom, f], false).catch(() => {});
    });
    input.click();
  }
}
