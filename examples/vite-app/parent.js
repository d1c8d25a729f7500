// A page on another origin drives the embedded Tuft through its postMessage API.
import { TuftFrame } from 'tuft/picker';

const q = new URLSearchParams(location.search);
const src = new URL(q.get('embed') ?? 'embed.html', location.href);
const frameEl = document.getElementById('tuft');
const status = document.getElementById('status');
frameEl.src = src.href;
const tuft = new TuftFrame(frameEl.contentWindow, src.origin, undefined, Number(q.get('timeout') ?? 30000));
tuft.on('tuft-ready', (d) => (status.textContent = `ready: ${d.source}`));
tuft.on('tuft-selection-change', (d) => (status.textContent = `${d.selection.length} curves selected`));
const visible = async (on) => {
  try {
    await tuft.call('setVisible', 'renderHairs', on);
    const s = await tuft.call('state');
    status.textContent = `render hairs ${s.visible.renderHairs ? 'shown' : 'hidden'}`;
  } catch (e) {
    status.textContent = `refused: ${e.message}`;
  }
};
document.getElementById('hide-hairs').addEventListener('click', () => visible(false));
document.getElementById('show-hairs').addEventListener('click', () => visible(true));
