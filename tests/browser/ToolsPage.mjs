// Page object for the toolbar (tools, undo/redo), the brush settings and the
// style-guide actions of the side panel.
export class ToolsPage {
  constructor(page) {
    this.page = page;
    this.toolbar = page.getByRole('toolbar', { name: 'Tools' });
    this.undo = this.toolbar.getByRole('button', { name: 'Undo', exact: true });
    this.redo = this.toolbar.getByRole('button', { name: 'Redo', exact: true });
    this.canvas = page.getByLabel('Groom viewport');
  }

  tool(label) {
    return this.toolbar.getByRole('button', { name: label, exact: true });
  }

  action(label) {
    return this.page.getByRole('button', { name: label, exact: true });
  }

  setting(label) {
    return this.page.getByLabel(label, { exact: true });
  }

  /** Viewport-local CSS pixels → page coordinates. */
  async toPage(p) {
    const b = await this.canvas.boundingBox();
    return { x: b.x + p.x, y: b.y + p.y };
  }

  /** Drags the mouse along viewport points (a stroke with the active tool). */
  async drag(points, modifiers = []) {
    const m = this.page.mouse;
    for (const k of modifiers) await this.page.keyboard.down(k);
    const first = await this.toPage(points[0]);
    await m.move(first.x, first.y);
    await m.down();
    for (const p of points.slice(1)) {
      const q = await this.toPage(p);
      await m.move(q.x, q.y);
    }
    await m.up();
    for (const k of modifiers) await this.page.keyboard.up(k);
  }
}
