// The postMessage bridge of an embedded Tuft, with fake windows: only the
// allow-listed origins are answered, events go to the parent under each
// allowed origin, and nothing else gets through.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { BRIDGE_METHODS, installBridge, parseOrigins } from '../../build/lib/embed/bridge.js';

test('parseOrigins accepts exact origins and names what is wrong otherwise', () => {
  assert.deepEqual(parseOrigins(' https://tracker.example.com, http://127.0.0.1:4192 '), ['https://tracker.example.com', 'http://127.0.0.1:4192']);
  assert.deepEqual(parseOrigins('https://a.example/'), ['https://a.example']);
  assert.throws(() => parseOrigins('*'), /'\*' is not allowed/);
  assert.throws(() => parseOrigins('https://a.example/path'), /'https:\/\/a.example\/path' is not an origin/);
  assert.throws(() => parseOrigins('tracker.example.com'), /'tracker.example.com' is not an origin/);
});

function harness(origins = ['https://tracker.example']) {
  const calls = [];
  const toParent = [];
  const parent = { postMessage: (m, origin) => toParent.push({ m, origin }) };
  const win = new EventTarget();
  win.parent = parent;
  const events = new EventTarget();
  const api = {
    state: () => ({ loaded: true }),
    setVisible: async (kind, on) => void calls.push(['setVisible', kind, on]),
    undo: async () => {
      throw new Error('nothing to undo');
    },
  };
  const bridge = installBridge({ api: () => api, origins, id: () => 'hero', events, window: win });
  const send = (data, origin) =>
    new Promise((resolve) => {
      const source = { postMessage: (m, o) => resolve({ m, o }) };
      win.dispatchEvent(Object.assign(new Event('message'), { data, origin, source }));
      setTimeout(() => resolve(null), 20);
    });
  return { bridge, calls, toParent, events, send };
}

test('an allowed origin is answered; another origin is ignored and counted', async () => {
  const h = harness();
  const ok = await h.send({ tuft: 1, id: 7, method: 'setVisible', args: ['renderHairs', false] }, 'https://tracker.example');
  assert.deepEqual(ok, { m: { tuft: 1, id: 7, result: undefined }, o: 'https://tracker.example' });
  assert.deepEqual(h.calls, [['setVisible', 'renderHairs', false]]);
  const state = await h.send({ tuft: 1, id: 8, method: 'state' }, 'https://tracker.example');
  assert.deepEqual(state.m.result, { loaded: true });
  const evil = await h.send({ tuft: 1, id: 9, method: 'setVisible', args: ['renderHairs', true] }, 'https://evil.example');
  assert.equal(evil, null);
  assert.equal(h.calls.length, 1);
  assert.equal(h.bridge.rejected, 1);
  h.bridge.close();
  assert.equal(await h.send({ tuft: 1, id: 10, method: 'state' }, 'https://tracker.example'), null);
});

test('errors and unknown methods come back as named errors; other targets and foreign messages are ignored', async () => {
  const h = harness();
  const o = 'https://tracker.example';
  assert.deepEqual((await h.send({ tuft: 1, id: 1, method: 'undo' }, o)).m, { tuft: 1, id: 1, error: 'nothing to undo' });
  const unknown = (await h.send({ tuft: 1, id: 2, method: 'constructor' }, o)).m;
  assert.match(unknown.error, /'constructor' is not a Tuft method/);
  assert.equal(await h.send({ tuft: 1, id: 3, method: 'state', target: 'other' }, o), null);
  assert.equal(await h.send({ hello: 'world' }, o), null);
  assert.equal(h.bridge.rejected, 0);
  assert.ok(BRIDGE_METHODS.includes('exportSession') && !BRIDGE_METHODS.includes('open'));
});

test('events are forwarded to the parent, addressed to each allowed origin only', () => {
  const h = harness(['https://a.example', 'https://b.example']);
  h.events.dispatchEvent(Object.assign(new Event('tuft-selection-change'), { detail: { selection: [] } }));
  h.events.dispatchEvent(new Event('unrelated'));
  assert.deepEqual(
    h.toParent.map((p) => p.origin),
    ['https://a.example', 'https://b.example'],
  );
  assert.deepEqual(h.toParent[0].m, { tuft: 1, event: 'tuft-selection-change', detail: { selection: [] }, source: 'hero' });
});
