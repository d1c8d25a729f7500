/**
 * The Look folder's pictures: *Save image* (a PNG download at the window's size or the size set)
 * and *Record turntable* (one turn of the camera as a WebM download), with progress and errors
 * shown. The API calls the same functions (`saveImage`, `turntable`) for their bytes.
 */
import { saveImage, turntable, type ImageSize, type TurntableOptions } from '../viewport/Capture.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { Messages } from './Messages.js';
import { download, message } from './util.js';

/** What the Look folder holds for pictures: the size (0 = the window's) and the turntable's frames. */
export interface PictureSettings {
  width: number;
  height: number;
  frames: number;
}

export class Pictures {
  readonly settings: PictureSettings = { width: 0, height: 0, frames: 36 };

  constructor(
    private readonly viewport: Viewport,
    private readonly messages: Messages,
    private readonly name: () => string,
  ) {}

  #size(): ImageSize {
    return { width: this.settings.width || undefined, height: this.settings.height || undefined };
  }

  /** The view as PNG bytes. */
  async image(size: ImageSize = {}): Promise<Uint8Array> {
    return new Uint8Array(await (await saveImage(this.viewport, size)).arrayBuffer());
  }

  /** One turn of the camera: PNG frames, or WebM bytes; the progress bar shows how far it is. */
  async turntable(o: TurntableOptions = {}): Promise<Uint8Array | Uint8Array[]> {
    try {
      const r = await turntable(this.viewport, { ...o, onProgress: (f) => (this.messages.progress.show('recording the turntable', f), o.onProgress?.(f)) });
      if (Array.isArray(r)) return Promise.all(r.map(async (b) => new Uint8Array(await b.arrayBuffer())));
      return new Uint8Array(await r.arrayBuffer());
    } finally {
      this.messages.hideProgress();
    }
  }

  /** File download of the view as a PNG (Look → Save image). */
  async downloadImage(): Promise<void> {
    try {
      download(`${this.name()}.png`, (await this.image(this.#size())) as BlobPart, 'image/png');
    } catch (e) {
      this.messages.showError(`Could not save the image: ${message(e)}`);
    }
  }

  /** File download of a turntable recording (Look → Record turntable). */
  async downloadTurntable(): Promise<void> {
    try {
      const webm = (await this.turntable({ ...this.#size(), frames: this.settings.frames, format: 'webm' })) as Uint8Array;
      download(`${this.name()}-turntable.webm`, webm as BlobPart, 'video/webm');
    } catch (e) {
      this.messages.showError(`Could not record the turntable: ${message(e)}`);
    }
  }
}
