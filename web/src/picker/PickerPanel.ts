/**
 * The hair picker panel: the scope silhouette, the scope × kind grid of
 * visibility and pickability toggles, the layer list with the same toggles
 * and per-layer select all / none / invert, and the selection list.
 *
 * Toggles are checkboxes named by the visible headers of their row and
 * columns (aria-labelledby), e.g. "Head Render hairs Show", so the panel can
 * be driven by role and name; every button is named by its own text plus
 * its row header, e.g. "Isolate Head", "All hair_head".
 */
import { SCOPES, type Scope } from '../core/tuft.js';
import { CURVE_KINDS, type CurveKind } from '../core/tuft.js';
import { KIND_LABELS, SCOPE_LABELS, type PickerModel, type Toggle } from './PickerModel.js';
import { Silhouette, SCOPE_COLORS } from './Silhouette.js';

let uid = 0;
const id = (p: string) => `tuft-${p}-${++uid}`;

function el<K extends keyof HTMLElementTagNameMap>(tag: K, props: Partial<HTMLElementTagNameMap[K]> = {}, children: (Node | string)[] = []): HTMLElementTagNameMap[K] {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

const WHAT: [keyof Toggle, string][] = [
  ['visible', 'Show'],
  ['pickable', 'Pick'],
];

export interface PickerPanelHooks {
  /** Style-guide sources of a layer (for select all / invert). */
  styleSources(layer: number): ArrayLike<number>;
  /** Render hairs, sim guides and style guides of a layer. */
  counts(layer: number): Record<CurveKind, number>;
  hoverScope(scope: Scope | null): void;
  selectScope(scope: Scope): void;
  /** Renames a layer (an undoable edit; the panel is told by `relayer`). */
  renameLayer(layer: number, name: string): void;
  /** Puts a layer under another scope (an undoable edit). */
  setLayerScope(layer: number, scope: Scope): void;
  /** The scalp parts holding roots of a layer. */
  layerParts(layer: number): Promise<{ part: number; curves: number; faces: number }[]>;
  /** Splits a layer's sim guides (the selected ones, or those on a scalp part) off to a new layer (undoable; the panel is rebuilt). */
  splitLayer(layer: number, to: { name: string; curves?: number[]; part?: number }): Promise<unknown>;
}

export class PickerPanel {
  readonly root: HTMLElement;
  readonly silhouette = new Silhouette();
  #boxes: { input: HTMLInputElement; get: () => boolean }[] = [];
  #layersEl: HTMLElement | null = null;
  readonly #isolateButtons = new Map<Scope, HTMLButtonElement>();
  readonly #selectionList: HTMLElement;
  readonly #selectionTitle: HTMLElement;
  readonly #layerCounts: HTMLElement[] = [];
  /** The width the user gave the panel before folding it. */
  #width = '';

  constructor(parent: HTMLElement, readonly model: PickerModel, readonly hooks: PickerPanelHooks) {
    this.root = el('section', { className: 'tuft-picker' });
    this.root.setAttribute('aria-label', 'Hair picker');
    const title = el('h2', { textContent: 'Hair picker' });
    // Folds to its title so the viewport gets the room; drag the corner to resize.
    const fold = el('button', { type: 'button', textContent: 'Fold', className: 'tuft-picker-fold' });
    fold.setAttribute('aria-expanded', 'true');
    fold.title = 'Fold the picker panel (the viewport gets the room)';
    fold.addEventListener('click', () => {
      const folded = parent.classList.toggle('tuft-picker-folded');
      fold.textContent = folded ? 'Unfold' : 'Fold';
      fold.setAttribute('aria-expanded', String(!folded));
      if (folded) {
        this.#width = this.root.style.width;
        this.root.style.width = '';
      } else {
        this.root.style.width = this.#width;
      }
    });
    title.append(fold);
    this.root.append(title);
    // The panel's width (resized by its corner) is the layout's: the viewport starts after it.
    new ResizeObserver(() => {
      if (!parent.classList.contains('tuft-picker-folded') && this.root.style.width) {
        parent.style.setProperty('--tuft-picker-w', this.root.style.width);
      }
    }).observe(this.root);
    this.silhouette.onHover = (s) => hooks.hoverScope(s);
    this.silhouette.onClick = (s, e) => (e.shiftKey ? hooks.selectScope(s) : model.isolate(s));
    this.root.append(el('div', { className: 'tuft-silhouette-wrap' }, [this.silhouette.canvas]));
    this.root.append(this.#scopeGrid());
    this.#layersEl = this.#layerTable();
    this.root.append(this.#layersEl);
    this.#selectionTitle = el('h3', { textContent: 'Selection' });
    const clear = el('button', { textContent: 'Clear selection', type: 'button' });
    clear.addEventListener('click', () => model.selectNone());
    this.#selectionList = el('ul', { className: 'tuft-selection' });
    this.#selectionList.setAttribute('aria-label', 'Selected curves');
    this.root.append(el('div', { className: 'tuft-selection-head' }, [this.#selectionTitle, clear]), this.#selectionList);
    parent.append(this.root);
    model.onChange((what) => (what === 'toggles' ? this.refreshToggles() : this.refreshSelection()));
    this.refreshSelection();
  }

  /** Builds the layer table again (a layer was renamed or moved to another scope). */
  relayer(): void {
    const old = this.#layersEl;
    this.#layerCounts.length = 0;
    this.#layersEl = this.#layerTable();
    old?.replaceWith(this.#layersEl);
    this.#boxes = this.#boxes.filter((b) => b.input.isConnected);
    this.refreshToggles();
  }

  #checkbox(labelledBy: string[], get: () => boolean, set: (v: boolean) => void): HTMLElement {
    const input = el('input', { type: 'checkbox', checked: get() });
    input.setAttribute('aria-labelledby', labelledBy.join(' '));
    input.addEventListener('change', () => set(input.checked));
    this.#boxes.push({ input, get });
    return el('td', {}, [input]);
  }

  /** The 4 × 3 × 2 grid: scopes by kind by show/pick. */
  #scopeGrid(): HTMLElement {
    const m = this.model;
    const table = el('table', { className: 'tuft-grid' });
    table.setAttribute('aria-label', 'Scopes');
    const kindIds = Object.fromEntries(CURVE_KINDS.map((k) => [k, id('kind')])) as Record<CurveKind, string>;
    const whatIds = CURVE_KINDS.map(() => WHAT.map(() => id('what')));
    const head1 = el('tr', {}, [el('th', { textContent: 'Scope' })]);
    const head2 = el('tr', {}, [el('th')]);
    CURVE_KINDS.forEach((k, ki) => {
      const th = el('th', { textContent: KIND_LABELS[k], colSpan: 2, id: kindIds[k] });
      head1.append(th);
      WHAT.forEach(([, label], wi) => head2.append(el('th', { textContent: label, id: whatIds[ki][wi], className: 'tuft-sub' })));
    });
    head1.append(el('th'));
    head2.append(el('th'));
    table.append(el('thead', {}, [head1, head2]));
    const body = el('tbody');
    for (const s of SCOPES) {
      const rowId = id('scope');
      const swatch = el('span', { className: 'tuft-swatch' });
      swatch.style.background = `rgb(${SCOPE_COLORS[s].join(',')})`;
      swatch.setAttribute('aria-hidden', 'true');
      const th = el('th', { scope: 'row' }, [swatch, el('span', { id: rowId, textContent: SCOPE_LABELS[s] })]);
      const tr = el('tr', {}, [th]);
      tr.addEventListener('pointerenter', () => this.hooks.hoverScope(s));
      tr.addEventListener('pointerleave', () => this.hooks.hoverScope(null));
      CURVE_KINDS.forEach((k, ki) =>
        WHAT.forEach(([what], wi) => tr.append(this.#checkbox([rowId, kindIds[k], whatIds[ki][wi]], () => m.scopes[s][k][what], (v) => m.setScope(s, k, what, v)))),
      );
      const bid = id('isolate');
      const iso = el('button', { type: 'button', textContent: 'Isolate', id: bid });
      iso.setAttribute('aria-labelledby', `${bid} ${rowId}`);
      iso.setAttribute('aria-pressed', 'false');
      iso.addEventListener('click', () => m.isolate(s));
      this.#isolateButtons.set(s, iso);
      tr.append(el('td', {}, [iso]));
      body.append(tr);
    }
    table.append(body);
    return table;
  }

  /**
   * Every layer: name and scope, the same toggles, and under them its counts and select all / none /
   * invert (a second row, so the table fits the panel at any width it gets).
   */
  #layerTable(): HTMLElement {
    const m = this.model;
    const wrap = el('div', { className: 'tuft-layers' });
    const table = el('table', { className: 'tuft-grid tuft-layer-grid' });
    table.setAttribute('aria-label', 'Layers');
    const kindIds = Object.fromEntries(CURVE_KINDS.map((k) => [k, id('lkind')])) as Record<CurveKind, string>;
    const whatIds = CURVE_KINDS.map(() => WHAT.map(() => id('lwhat')));
    const head1 = el('tr', {}, [el('th', { textContent: 'Layer' })]);
    const head2 = el('tr', {}, [el('th')]);
    CURVE_KINDS.forEach((k, ki) => {
      head1.append(el('th', { textContent: KIND_LABELS[k], colSpan: 2, id: kindIds[k] }));
      WHAT.forEach(([, label], wi) => head2.append(el('th', { textContent: label, id: whatIds[ki][wi], className: 'tuft-sub' })));
    });
    table.append(el('thead', {}, [head1, head2]));
    const body = el('tbody');
    const span = 1 + CURVE_KINDS.length * WHAT.length;
    m.layerInfo.forEach((info, l) => {
      const rowId = id('layer');
      const swatch = el('span', { className: 'tuft-swatch' });
      swatch.style.background = `rgb(${SCOPE_COLORS[info.scope].join(',')})`;
      swatch.setAttribute('aria-hidden', 'true');
      const label = el('span', { id: rowId, textContent: info.name, className: 'tuft-layer-name' });
      label.title = info.name;
      const name = el('th', { scope: 'row' }, [swatch, label]);
      // The layer's scope (imported layers land in head) and its name, both editable.
      const scopeId = id('lscope');
      const scopeLabel = el('span', { id: scopeId, textContent: 'scope', className: 'tuft-sub' });
      const scope = el('select', { className: 'tuft-layer-scope' });
      scope.setAttribute('aria-labelledby', `${scopeId} ${rowId}`);
      for (const sc of SCOPES) scope.append(el('option', { value: sc, textContent: sc, selected: sc === info.scope }));
      scope.addEventListener('change', () => this.hooks.setLayerScope(l, scope.value as Scope));
      const renameId = id('lrename');
      const rename = el('button', { type: 'button', textContent: 'Rename', className: 'tuft-layer-rename', id: renameId });
      rename.setAttribute('aria-labelledby', `${renameId} ${rowId}`);
      rename.addEventListener('click', () => {
        const to = window.prompt(`New name for the layer ${info.name}`, info.name);
        if (to !== null && to.trim() && to.trim() !== info.name) this.hooks.renameLayer(l, to);
      });
      const splitId = id('lsplit');
      const split = el('button', { type: 'button', textContent: 'Split…', className: 'tuft-layer-split', id: splitId });
      split.setAttribute('aria-labelledby', `${splitId} ${rowId}`);
      split.title = 'Split sim guides off to a new layer: the selected ones, or those on one part of the scalp';
      split.disabled = info.role !== 'sim';
      const splitRow = el('tr', { className: 'tuft-layer-split-row' });
      splitRow.hidden = true;
      split.addEventListener('click', () => void this.#splitForm(l, info.name, splitRow, span));
      const tr = el('tr', { className: 'tuft-layer-row' }, [name]);
      CURVE_KINDS.forEach((k, ki) =>
        WHAT.forEach(([what], wi) => tr.append(this.#checkbox([rowId, kindIds[k], whatIds[ki][wi]], () => m.layers[l][k][what], (v) => m.setLayer(l, k, what, v)))),
      );
      const counts = el('span', { className: 'tuft-counts' });
      counts.title = 'render hairs / sim guides / style guides';
      this.#layerCounts.push(counts);
      const buttons = el('span', { className: 'tuft-select-buttons' });
      for (const [text, f] of [
        ['All', () => m.selectAll(l, this.hooks.styleSources(l))],
        ['None', () => m.selectNone(l)],
        ['Invert', () => m.invert(l, this.hooks.styleSources(l))],
      ] as [string, () => void][]) {
        const bid = id('sel');
        const b = el('button', { type: 'button', textContent: text, id: bid });
        b.setAttribute('aria-labelledby', `${bid} ${rowId}`);
        b.addEventListener('click', f);
        buttons.append(b);
      }
      const more = el('td', { colSpan: span, className: 'tuft-layer-more' }, [scopeLabel, ' ', scope, ' ', rename, ' ', split, ' ', counts, el('span', { textContent: ' select ', className: 'tuft-sub' }), buttons]);
      body.append(tr, el('tr', { className: 'tuft-layer-detail' }, [more]), splitRow);
    });
    table.append(body);
    wrap.append(table);
    this.refreshCounts();
    return wrap;
  }

  /** The split form under a layer: what to split off (the selection or a scalp part), the new layer's name. */
  async #splitForm(l: number, layerName: string, row: HTMLElement, span: number): Promise<void> {
    if (!row.hidden) {
      row.hidden = true;
      return;
    }
    const selected = [...this.model.selected('simGuides', l)];
    const parts = await this.hooks.layerParts(l).catch(() => []);
    const from = el('select', { className: 'tuft-split-from' });
    from.setAttribute('aria-label', `What to split off ${layerName}`);
    from.append(el('option', { value: 'selection', textContent: `the selected sim guides (${selected.length})`, disabled: selected.length === 0 }));
    parts.forEach((p, i) =>
      from.append(el('option', { value: `part:${p.part}`, textContent: `scalp part ${i + 1} (${p.curves.toLocaleString()} sim guides)`, disabled: parts.length < 2 })),
    );
    if (!selected.length && parts.length > 1) from.value = `part:${parts.reduce((a, b) => (b.curves < a.curves ? b : a)).part}`;
    const name = el('input', { type: 'text', value: `${layerName}_split`, className: 'tuft-split-name' });
    name.setAttribute('aria-label', 'Name of the new layer');
    const go = el('button', { type: 'button', textContent: 'Split', className: 'tuft-split-go' });
    const cancel = el('button', { type: 'button', textContent: 'Cancel' });
    const why = el('span', { className: 'tuft-sub' });
    const check = () => {
      const ok = from.value === 'selection' ? selected.length > 0 : parts.length > 1;
      go.disabled = !ok || !name.value.trim();
      why.textContent = ok ? '' : from.value === 'selection' ? ' select sim guides of this layer first' : ' this layer is on one part of the scalp';
    };
    from.addEventListener('change', check);
    name.addEventListener('input', check);
    cancel.addEventListener('click', () => (row.hidden = true));
    go.addEventListener('click', () => {
      const v = from.value;
      const to = v === 'selection' ? { name: name.value, curves: selected } : { name: name.value, part: Number(v.slice(5)) };
      go.disabled = true;
      this.hooks.splitLayer(l, to).catch(() => (go.disabled = false));
    });
    row.replaceChildren(el('td', { colSpan: span, className: 'tuft-layer-more' }, [el('span', { textContent: 'split off ', className: 'tuft-sub' }), from, el('span', { textContent: ' as ', className: 'tuft-sub' }), name, ' ', go, ' ', cancel, why]));
    row.hidden = false;
    check();
    name.focus();
  }

  refreshCounts(): void {
    this.#layerCounts.forEach((td, l) => {
      const c = this.hooks.counts(l);
      // Each count keeps its word on its line (a narrow panel wraps at the separators only).
      td.textContent = `${c.renderHairs.toLocaleString()}\u00a0render · ${c.simGuides.toLocaleString()}\u00a0sim · ${c.styleGuides.toLocaleString()}\u00a0style`;
    });
  }

  refreshToggles(): void {
    for (const b of this.#boxes) b.input.checked = b.get();
    for (const [s, b] of this.#isolateButtons) {
      const on = this.model.isolated === s;
      b.setAttribute('aria-pressed', String(on));
      // Pressed, it undoes itself: the label says what a click does.
      b.textContent = on ? 'Show all' : 'Isolate';
    }
  }

  refreshSelection(): void {
    const refs = this.model.selection();
    this.#selectionTitle.textContent = `Selection (${refs.length.toLocaleString('en-US')})`;
    const shown = refs.slice(0, 200);
    const names: Record<CurveKind, string> = { renderHairs: 'render hair', simGuides: 'sim guide', styleGuides: 'style guide' };
    this.#selectionList.replaceChildren(
      ...shown.map((r) => el('li', { textContent: `${this.model.layerInfo[r.layer].name} · ${names[r.kind]} ${r.index}` })),
      ...(refs.length > shown.length ? [el('li', { textContent: `… and ${(refs.length - shown.length).toLocaleString('en-US')} more` })] : []),
    );
  }
}
