/**
 * Share links: the view on show (groom, session, camera, toggles, level of detail, frame, shot,
 * selection) as a URL that reopens it in a fresh browser. The state travels in the URL fragment,
 * compressed with the browser's `CompressionStream` (deflate-raw, base64url), when it fits in
 * 32 KB; a larger session goes to a file the embedding dashboard serves (`session-src`), and the
 * fragment keeps the rest.
 */
import type { Scope } from '../core/tuft.js';
import type { CurveRef, Toggles } from '../picker/PickerModel.js';

/** The fragment's format version this Tuft writes and reads. */
export const SHARE_VERSION = 1;
/** Links longer than this put the session in a served file instead. */
export const SHARE_LIMIT = 32 * 1024;

/** What a share link holds besides the groom (which is in the query: demo size and seed, or its URL). */
export interface ShareState {
  v: number;
  /** The session file's JSON text, or where it is served (`session-src`). */
  session?: string;
  camera: { position: number[]; target: number[]; fov: number };
  scalp: boolean;
  picker: { scopes: Record<Scope, Toggles>; layers: Toggles[]; isolated: Scope | null };
  lod: { fraction: number; pointsPerHair: number };
  /** The frame on the timeline: the shot's, or the motion's when `active`. */
  timeline: { frame: number; source: string; active: boolean };
  selection: CurveRef[];
  /** The light rig and background (absent in links from before them). */
  look?: { light: string; background: string };
}

const toBase64Url = (b: Uint8Array): string => {
  let s = '';
  for (let i = 0; i < b.length; i += 0x8000) s += String.fromCharCode(...b.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
};

const fromBase64Url = (t: string): Uint8Array => {
  const s = atob(t.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
};

async function pipe(bytes: Uint8Array, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Response(new Blob([bytes as BlobPart]).stream().pipeThrough(stream));
  return new Uint8Array(await out.arrayBuffer());
}

/** The state as a fragment value (deflate-raw, base64url). */
export async function encodeShare(s: ShareState): Promise<string> {
  return toBase64Url(await pipe(new TextEncoder().encode(JSON.stringify(s)), new CompressionStream('deflate-raw')));
}

/** Reads a fragment value; an error says what is wrong (not a Tuft link, a newer format). */
export async function decodeShare(text: string): Promise<ShareState> {
  let s: Partial<ShareState>;
  try {
    s = JSON.parse(new TextDecoder().decode(await pipe(fromBase64Url(text), new DecompressionStream('deflate-raw')))) as Partial<ShareState>;
  } catch {
    throw new Error('the link is not a Tuft share link, or it was cut short (its #tuft= part does not decode)');
  }
  if (!s || typeof s !== 'object' || typeof s.v !== 'number') throw new Error('the link holds no Tuft view');
  if (s.v > SHARE_VERSION) throw new Error(`the link was made by a newer Tuft (share format ${s.v}; this one reads up to ${SHARE_VERSION}): update Tuft to open it`);
  return s as ShareState;
}

/** The share state in a URL's fragment (`#tuft=…`), or null. */
export function shareFragment(hash: string): string | null {
  const m = /(?:^#|&)tuft=([^&]+)/.exec(hash);
  return m ? m[1] : null;
}
