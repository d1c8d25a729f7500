/** Small helpers of the main screen: local times, file names, fetching and downloading files. */
import type { FileBytes } from '../worker/protocol.js';

/** An ISO time as the reader's clock shows it ("18 Dec 2026, 14:05"); undefined when it is not a time. */
export function localTime(iso: string | undefined): string | undefined {
  const t = iso ? new Date(iso) : null;
  return t && !Number.isNaN(t.getTime()) ? t.toLocaleString(undefined, { dateStyle: 'medium', timeStyle: 'short' }) : undefined;
}

export const extension = (name: string) => (name.includes('.') ? name.slice(name.lastIndexOf('.') + 1).toLowerCase() : '');
export const message = (e: unknown) => (e instanceof Error ? e.message : String(e));

/** Fetches a groom or scalp file by URL, named by the URL's last path part. */
export async function fetchFile(url: string): Promise<FileBytes> {
  const u = new URL(url, document.baseURI);
  const r = await fetch(u);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status} ${r.statusText}`.trim());
  const name = decodeURIComponent(u.pathname.split('/').pop() || 'groom');
  return { name, bytes: new Uint8Array(await r.arrayBuffer()) };
}

export function download(name: string, bytes: BlobPart, type: string): void {
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
