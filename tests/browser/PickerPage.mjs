// Page object for the hair picker panel: the scope silhouette, the scope grid,
// the layer list and the selection list, all found by role and accessible name.
const KIND = { renderHairs: 'Render hairs', simGuides: 'Sim guides', styleGuides: 'Style guides' };
const WHAT = { visible: 'Show', pickable: 'Pick' };
const SCOPE = { head: 'Head', eye: 'Eye', face: 'Face', body: 'Body' };

export class PickerPage {
  constructor(page) {
    this.page = page;
    this.panel = page.getByRole('region', { name: 'Hair picker' });
    this.scopes = this.panel.getByRole('table', { name: 'Scopes' });
    this.layers = this.panel.getByRole('table', { name: 'Layers' });
    this.silhouette = this.panel.getByRole('img', { name: /Scope silhouette/ });
    this.selectionList = this.panel.getByRole('list', { name: 'Selected curves' });
    this.clearSelection = this.panel.getByRole('button', { name: 'Clear selection' });
  }

  /** The checkbox of a scope's kind: e.g. ("head", "renderHairs", "visible") is "Head Render hairs Show". */
  scopeToggle(scope, kind, what) {
    return this.scopes.getByRole('checkbox', { name: `${SCOPE[scope]} ${KIND[kind]} ${WHAT[what]}`, exact: true });
  }

  layerToggle(layerName, kind, what) {
    return this.layers.getByRole('checkbox', { name: `${layerName} ${KIND[kind]} ${WHAT[what]}`, exact: true });
  }

  /** A scope's Isolate button (it reads "Show all" while its scope is isolated). */
  isolate(scope) {
    return this.scopes.getByRole('button', { name: new RegExp(`^(Isolate|Show all) ${SCOPE[scope]}$`) });
  }

  layerButton(label, layerName) {
    return this.layers.getByRole('button', { name: `${label} ${layerName}`, exact: true });
  }

  /** Page coordinates of the middle of a scope's region in the silhouette. */
  async silhouettePoint(scope) {
    const box = await this.silhouette.boundingBox();
    const c = await this.page.evaluate((s) => window.tuft.silhouettePoint(s), scope);
    if (!c) throw new Error(`no ${scope} region in the silhouette`);
    return { x: box.x + c.x, y: box.y + c.y };
  }
}
