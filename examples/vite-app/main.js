// Registers <tuft-picker> and listens to its events; the page's buttons use the method API.
import { defineTuftPicker } from 'tuft/picker';

defineTuftPicker();
const log = document.getElementById('log');
const say = (line) => (log.textContent += `${line}\n`);
const hero = document.getElementById('hero');
for (const el of document.querySelectorAll('tuft-picker')) {
  el.addEventListener('tuft-ready', (e) => say(`${el.id}: ready, ${e.detail.layers.length} layers from ${e.detail.source}`));
  el.addEventListener('tuft-selection-change', (e) => say(`${el.id}: ${e.detail.selection.length} curves selected`));
  el.addEventListener('tuft-sculpt-change', (e) => say(`${el.id}: ${e.detail.label} (revision ${e.detail.revision})`));
  el.addEventListener('tuft-error', (e) => say(`${el.id}: error: ${e.detail.message}`));
}
document.getElementById('hide-hairs').addEventListener('click', () => hero.setVisible('renderHairs', false));
document.getElementById('undo').addEventListener('click', () => hero.undo());
