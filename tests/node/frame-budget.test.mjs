// The viewport's frame budget (web/src/viewport/FrameBudget.ts): the scale of
// the render hairs' level of detail while a stroke or an orbit is in progress.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { FrameBudget } from '../../build/lib/viewport/FrameBudget.js';

test('outside an interaction every frame is the full level of detail, whatever the GPU time', () => {
  const b = new FrameBudget();
  b.report(900, 1);
  assert.equal(b.scale, 1);
  assert.equal(b.fullGpuMs, 900);
  assert.equal(b.end(), false, 'an end without a begin changes nothing');
});

test('an interaction starts at the scale that fits the last full frame into the budget, and shrinks or grows with the measured frames', () => {
  const b = new FrameBudget();
  b.budgetMs = 30;
  b.report(100, 1);
  b.begin();
  const near = (x) => assert.ok(Math.abs(b.scale - x) < 1e-12, `scale ${b.scale}, expected ${x}`);
  near(0.3);
  b.report(60, 0.3); // still twice over: halve
  near(0.15);
  b.report(3000, 0.15); // far over: at most 4× smaller per frame
  near(0.0375);
  b.report(1, 0.0375); // well under: grow by 1.25
  near(0.046875);
  b.report(25, 0.046875); // within the budget and not far under it: keep
  near(0.046875);
  assert.equal(b.end(), true, 'the full level of detail must be drawn again');
  assert.equal(b.scale, 1);
});

test('the scale stays within [1/64, 1]; nested interactions end with the last; disabled means always 1', () => {
  const b = new FrameBudget();
  b.budgetMs = 10;
  b.report(1e6, 1);
  b.begin();
  assert.equal(b.scale, FrameBudget.MIN_SCALE);
  for (let i = 0; i < 10; i++) b.report(1e6, b.scale);
  assert.equal(b.scale, FrameBudget.MIN_SCALE);
  b.begin();
  assert.equal(b.end(), false, 'an inner end keeps the interaction');
  assert.equal(b.scale, FrameBudget.MIN_SCALE);
  for (let i = 0; i < 40; i++) b.report(0.1, b.scale);
  assert.equal(b.scale, 1, 'fast frames grow back to 1, never beyond');
  b.report(1e6, 1);
  b.enabled = false;
  assert.equal(b.scale, 1);
  b.enabled = true;
  b.report(Number.NaN, 0.5);
  b.report(-1, 0.5);
  assert.equal(b.lastScale, 1, 'non-finite or negative times are ignored');
  assert.equal(b.end(), true);
});
