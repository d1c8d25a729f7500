// Benchmark (wasm build in Node, one thread): undo and redo of a regenerate on
// the full demo (12,000 sim guides, 13 layers, 5 % style guides), a session's
// edit that changes every layer's set. The groom's memo of surface weights
// gives an undone or redone set its weights back; `--cold` clears the memo
// before each undo and redo, so that they solve as they did before it.
//   node bench/undo.mjs [--runs 3] [--cold] [--json]
// Keys: `regenerate_ms` (2 %, its k-means and set-up), `undo_ms`, `redo_ms`,
// `undo_post_ms` (an undo after a switch to post-simulation), `memo_bytes`.
import os from 'node:os';
import { Groom, SculptSession } from '../tests/node/helpers.mjs';
import { arg, flag, median, report, time } from './util.mjs';

const runs = arg('runs', 3);
const cold = flag('cold');
const groom = Groom.demo({ size: 1 });
groom.selectStyleGuides(5, 1);
const s = new SculptSession(groom, {});
const regenerate = [];
const undo = [];
const redo = [];
const undoPost = [];
const timed = (into, f) => {
  if (cold) groom.clearWeightsMemo();
  into.push(time(f)[0]);
};
for (let i = 0; i < runs; i++) {
  if (i > 0) s.setMethod('mover', 'pre');
  regenerate.push(time(() => s.regenerate(2, 7 + i))[0]);
  timed(undo, () => s.undo());
  timed(redo, () => s.redo());
  s.setMethod('mover', 'post');
  timed(undoPost, () => s.undo());
}
const memo = groom.weightsMemo();
const round = (x) => Math.round(x * 10) / 10;
const figures = { regenerate_ms: round(median(regenerate)), undo_ms: round(median(undo)), redo_ms: round(median(redo)), undo_post_ms: round(median(undoPost)), memo_bytes: memo.bytes, cold };
await report(figures, () => console.log(JSON.stringify({ machine: `${os.cpus()[0].model}, ${os.cpus().length} cores, Node ${process.version}`, ...figures, runs: { regenerate: regenerate.map(round), undo: undo.map(round), redo: redo.map(round), undoPost: undoPost.map(round) } }, null, 2)));
s.dispose();
groom.dispose();
