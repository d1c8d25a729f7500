/**
 * Share links in the app: `link()` gathers the view on show into a URL (see `persist/share`),
 * `apply()` opens one on load — asking first when it would replace a restored sculpt (which stays
 * one Undo away) and saying what it could not restore.
 */
import { CURVE_KINDS, SCOPES } from '../core/tuft.js';
import type { GroomRef } from '../persist/sessionFile.js';
import { decodeShare, encodeShare, shareFragment, SHARE_LIMIT, SHARE_VERSION, type ShareState } from '../persist/share.js';

import type { Timeline, TimelineSource } from '../ui/Timeline.js';
import type { Look, Viewport } from '../viewport/Viewport.js';
import type { GroomView } from './GroomView.js';
import type { Messages } from './Messages.js';
import { message } from './util.js';

export interface ShareHost {
  readonly viewport: Viewport;
  readonly view: GroomView;
  readonly timeline: Timeline;
  readonly messages: Messages;
  /** The session on show as a session file's JSON (nothing counts as saved by it). */
  sessionJson(): Promise<string>;
  importSession(json: string, name: string): Promise<void>;
  /** The groom on show and, when it was opened from URLs, those URLs. */
  groom(): { ref: GroomRef | null; urls: string[] | null; renderHairs: number };
  /** Whether the sculpt on show is work the link would replace (an autosave was restored, or edits were made). */
  hasWork(): boolean;
}

export interface ShareOptions {
  /** Serves a session file too large for a link and resolves with its URL (a dashboard's store). */
  publish?: (json: string) => Promise<string>;
  /** The page the link opens (default: this page, without its query and fragment). */
  base?: string;
}

export class ShareIO {
  constructor(readonly host: ShareHost) {}

  /** A URL that reopens the view on show in a fresh browser. */
  async link(options: ShareOptions = {}): Promise<string> {
    const h = this.host;
    const m = h.view.model;
    const g = h.groom();
    if (!m || !g.ref) throw new Error('no groom is loaded');
    const q = new URLSearchParams();
    if (g.ref.kind === 'demo') {
      q.set('size', String(g.ref.size));
      q.set('seed', String(g.ref.seed));
      q.set('style', String(g.ref.stylePercent));
    } else if (g.urls) {
      q.set('groom', new URL(g.urls[0], document.baseURI).href);
      if (g.urls[1]) q.set('scalp', new URL(g.urls[1], document.baseURI).href);
    } else {
      throw new Error(`${g.ref.name} was opened from a file on this computer, which a link cannot reach: open it from a URL (?groom=URL), or share a session file`);
    }
    q.set('hairs', String(g.renderHairs));
    const cam = h.viewport.camera;
    const t = h.timeline.state;
    const state: ShareState = {
      v: SHARE_VERSION,
      session: await h.sessionJson(),
      camera: { position: cam.position.toArray(), target: h.viewport.controls.target.toArray(), fov: cam.fov },
      scalp: h.view.showScalp,
      picker: { scopes: structuredClone(m.scopes), layers: structuredClone(m.layers), isolated: m.isolated },
      lod: { ...h.view.lod },
      timeline: { frame: t.frame, source: t.source, active: t.active },
      selection: m.selection(),
      look: { ...h.viewport.look },
    };
    const base = options.base ?? `${location.origin}${location.pathname}`;
    let url = `${base}?${q}#tuft=${await encodeShare(state)}`;
    if (url.length > SHARE_LIMIT) {
      if (!options.publish)
        throw new Error(`the view is ${Math.round(url.length / 1024)} KB as a link (over ${SHARE_LIMIT / 1024} KB): pass a publish function that serves the session file (its URL goes in the link as session-src), or share a session file`);
      q.set('session-src', await options.publish(state.session!));
      url = `${base}?${q}#tuft=${await encodeShare({ ...state, session: undefined })}`;
    }
    return url;
  }

  /**
   * A session file's JSON from what a reviewer pastes: the JSON itself, a share link (its session,
   * from the fragment or its `session-src`), or the URL a session file is served at.
   */
  async sessionText(text: string): Promise<string> {
    const t = text.trim();
    if (t.startsWith('{')) return t;
    let url: URL;
    try {
      url = new URL(t, document.baseURI);
    } catch {
      throw new Error(`'${t.slice(0, 60)}' is neither a session file's JSON nor a link`);
    }
    const fetched = async (u: string) => {
      const r = await fetch(u);
      if (!r.ok) throw new Error(`the session ${u} answered ${r.status} ${r.statusText}`);
      return r.text();
    };
    const src = url.searchParams.get('session-src');
    if (src) return fetched(new URL(src, url).href);
    const frag = shareFragment(url.hash);
    if (frag) {
      const s = await decodeShare(frag);
      if (!s.session) throw new Error('the share link holds no session');
      return s.session;
    }
    return fetched(url.href);
  }

  /** Copies a link of the view on show to the clipboard (File → Copy link) and says so, or why not. */
  async copy(): Promise<void> {
    try {
      const url = await this.link();
      await navigator.clipboard.writeText(url);
      this.host.messages.showNotice(`Copied a link to this view (${Math.round(url.length / 1024) || 1} KB): it opens the same groom, sculpt, camera and toggles in any browser`);
    } catch (e) {
      this.host.messages.showError(`Could not copy a link: ${message(e)}`);
    }
  }

  /**
   * Opens a link's view on the groom just loaded: its session (from the fragment or `sessionSrc`),
   * then camera, toggles, level of detail, frame and selection.
   */
  async apply(fragment: string | null, sessionSrc: string | null): Promise<void> {
    if (!fragment && !sessionSrc) return;
    const h = this.host;
    try {
      const s: Partial<ShareState> = fragment ? await decodeShare(fragment) : { v: SHARE_VERSION };
      let session = s.session ?? null;
      if (sessionSrc) {
        const r = await fetch(sessionSrc);
        if (!r.ok) throw new Error(`the shared session ${sessionSrc} answered ${r.status} ${r.statusText}`);
        session = await r.text();
      }
      if (session && (!h.hasWork() || window.confirm('Open the shared view? It replaces the sculpt on show (Undo brings it back).'))) await h.importSession(session, 'shared link');
      const missed = this.#view(s);
      if (missed.length) h.messages.showNotice(`Opened the shared view; not restored: ${missed.join(', ')}`);
    } catch (e) {
      h.messages.showError(`Could not open the shared link: ${message(e)}`);
    }
  }

  /** Applies the view parts of a link; returns what it could not restore. */
  #view(s: Partial<ShareState>): string[] {
    const h = this.host;
    const m = h.view.model;
    const missed: string[] = [];
    if (!m) return ['everything (no groom)'];
    const c = s.camera;
    if (c && c.position?.length === 3 && c.target?.length === 3 && Number.isFinite(c.fov)) {
      h.viewport.camera.position.fromArray(c.position);
      h.viewport.controls.target.fromArray(c.target);
      h.viewport.camera.fov = c.fov;
      h.viewport.camera.updateProjectionMatrix();
      h.viewport.controls.update();
    } else missed.push('the camera');
    if (typeof s.scalp === 'boolean') h.view.setVisible('scalp', s.scalp);
    const p = s.picker;
    if (p?.scopes) {
      for (const sc of SCOPES) for (const k of CURVE_KINDS) for (const w of ['visible', 'pickable'] as const) if (typeof p.scopes[sc]?.[k]?.[w] === 'boolean') m.setScope(sc, k, w, p.scopes[sc][k][w]);
      if (p.layers?.length === m.layers.length) p.layers.forEach((t, l) => CURVE_KINDS.forEach((k) => (['visible', 'pickable'] as const).forEach((w) => typeof t[k]?.[w] === 'boolean' && m.setLayer(l, k, w, t[k][w]))));
      else missed.push(`the layer toggles (the link has ${p.layers?.length ?? 0} layers, this groom ${m.layers.length})`);
      m.isolated = p.isolated ?? null;
    } else missed.push('the toggles');
    if (s.lod) h.view.setLod(s.lod);
    if (s.look) {
      try {
        h.viewport.setLook(s.look as Partial<Look>);
      } catch {
        missed.push(`the look (${s.look.light}, ${s.look.background})`);
      }
    }
    if (s.selection) m.select(s.selection.filter((r) => r.layer < m.layers.length), 'replace');
    const t = s.timeline;
    if (t && (t.active || h.timeline.state.shot)) {
      const go = h.timeline.state.shot ? h.timeline.seek(t.frame) : h.timeline.setSource(t.source as TimelineSource).then(() => h.timeline.seek(t.frame));
      void go.catch((e: unknown) => h.messages.showError(`Could not show frame ${t.frame}: ${message(e)}`));
    }
    h.viewport.requestRender();
    return missed;
  }
}
