#!/usr/bin/env node
// The `tuft` command line: reads, converts and edits grooms with the same
// wasm core as the browser app. Exit 0 on success; on bad input exit 1 with
// one line `tuft: error: <file>: <what is wrong>`; usage errors exit 2.
import { closeSync, openSync, readFileSync, rmSync, writeFileSync, writeSync } from 'node:fs';
import { basename, extname } from 'node:path';
import { parseArgs } from 'node:util';

const USAGE = {
  main: `usage: tuft <command> [options]

Commands:
  info FILE [--json] [--scalp MESH]          what a groom file holds
  convert IN -o OUT [--scalp MESH]           any groom to USD or Alembic
  style-guides IN --percent P [--seed N] -o OUT.usda
                                             pick style guides by k-means
  move IN --sculpt SCULPT.usda [--method mover|kernel] [--mode pre|post] -o OUT.usda
                                             carry a sculpt to the sim guides
  move IN --emote NAME=W [...] | --shot S -o OUT.usda
                                             blend emotes, or play a shot
  emote add|list|remove ...                  named sculpts (emotes)
  shot add|key|list ...                      shots: frames, keys of emote weights
  render-hairs IN --count N [--seed N] -o OUT.usda
                                             explicit render hairs for renderers

Reads .usda .usdc .usdz .abc .hair .data .tfx .bin .ply (and scalps .obj .ply .tfxmesh).
Writes .usda, .usdc, .usdz or .abc (chosen by the extension of OUT; .abc in
Unreal's Alembic for Grooms convention: Y up, centimetres).
Run 'tuft <command> --help' for a command's options.`,
  info: `usage: tuft info FILE [--json] [--scalp MESH]

Prints the format, the scalp's vertex and face counts, the layers (name,
scope, role, curves, points) and any warnings. --json prints one JSON object
with the keys format, scalp ({vertices, faces} or null), layers and warnings.`,
  convert: `usage: tuft convert IN -o OUT [--scalp MESH]

Writes IN as USD in the Tuft convention, or as Alembic for Unreal and
Houdini (OUT ends in .usda, .usdc, .usdz or .abc).
--scalp MESH   use this mesh (.obj, .ply, .tfxmesh or a USD groom) as the scalp`,
  'style-guides': `usage: tuft style-guides IN --percent P [--seed N] [--scalp MESH] -o OUT

Picks style guides at P % of each sim layer's guides by k-means on the roots
(at least one per connected scalp region) and writes the groom with a style
layer per sim layer. --seed N (default 1) makes the choice reproducible.`,
  move: `usage: tuft move IN (--sculpt SCULPT | --emote NAME=W ... | --shot S) [--method mover|kernel] [--mode pre|post] [--scalp MESH] -o OUT

Carries a sculpt back to the sim guides and writes the result.
--sculpt SCULPT  IN's style layers (same paths and curve counts) with new points
--emote NAME=W   the blend of IN's emotes at these weights (repeat the flag)
--shot S         shot S played: time-sampled sim and style guides on each
                 of its frames (its mode and style guides are the shot's)
--method mover   surface-aware Poisson interpolation (default)
--method kernel  the kernel-interpolation baseline
--mode pre|post  before (default) or after simulation (not with --shot)`,
  emote: `usage: tuft emote add IN --name NAME --sculpt SCULPT -o OUT
       tuft emote list IN [--json]
       tuft emote remove IN --name NAME -o OUT

An emote is a named sculpt of IN's style guides (SCULPT as 'move --sculpt'
takes it), blended by weight with 'move --emote' and keyed on shots.
list --json prints an array of {"name", "layers" (the sim layers it
sculpts), "styleGuides" (how many it holds)}. OUT is .usda, .usdc or .usdz.`,
  shot: `usage: tuft shot add IN --name S --frames A-B [--percent P --seed N] [--mode pre|post] -o OUT
       tuft shot key IN --shot S --frame F --emote NAME=W [...] [--ease linear|smooth] -o OUT
       tuft shot list IN [--json]

A shot plays frames A..B on the rig's style guides (or on-demand ones at
P % with seed N), pre- or post-simulation (post rides on IN's time samples
when it has them). A key sets emote weights at frame F (emotes it does not
name keep the weight the keys give there); between keys weights go
linearly or smoothly (--ease, from this key to the next). list --json prints
an array of {"name", "frames": [A, B], "mode", "motion", "styleGuides"
("rig" or {"percent", "seed"}), "keys": [{"frame", "weights", "ease"}]}.
'tuft move IN --shot S -o OUT' plays it. OUT is .usda, .usdc or .usdz.`,
  'render-hairs': `usage: tuft render-hairs IN --count N [--seed N] [--scalp MESH] -o OUT

Scatters about N render hairs by the layers' density, blends each from its
sim guides (as the viewport does) and writes them as render layers.`,
};

class Failure extends Error {
  constructor(file, message, code = 1) {
    super(message);
    this.file = file;
    this.code = code;
  }
}

const usageError = (message) => new Failure(null, `${message} (see tuft --help)`, 2);

function progressBar() {
  if (!process.stderr.isTTY) return undefined;
  let last = '';
  return (stage, fraction) => {
    const width = 28;
    const filled = Math.round(Math.max(0, Math.min(1, fraction)) * width);
    const line = `${stage.padEnd(24).slice(0, 24)} [${'#'.repeat(filled)}${'.'.repeat(width - filled)}] ${String(Math.round(fraction * 100)).padStart(3)}%`;
    if (line !== last) process.stderr.write(`\r${line}`);
    last = line;
  };
}

function endProgress(bar) {
  if (bar) process.stderr.write('\r\x1b[2K');
}

function readBytes(file) {
  try {
    return new Uint8Array(readFileSync(file));
  } catch (e) {
    throw new Failure(file, e.code === 'ENOENT' ? 'no such file' : e.code === 'EISDIR' ? 'is a folder, not a file' : `cannot read (${e.code ?? e.message})`);
  }
}

/** Runs `fn`, blaming its error on `file`. */
function blame(file, fn) {
  try {
    return fn();
  } catch (e) {
    if (e instanceof Failure) throw e;
    throw new Failure(file, e instanceof Error ? e.message : String(e));
  }
}

/** `NAME=W` pairs of --emote flags, in order. */
function emoteWeights(flags = []) {
  return flags.map((f) => {
    const i = f.lastIndexOf('=');
    const name = i > 0 ? f.slice(0, i) : '';
    const w = i > 0 ? f.slice(i + 1) : '';
    if (!name || w.trim() === '' || !Number.isFinite(Number(w))) {
      throw usageError(`--emote '${f}' must be NAME=W with W a number`);
    }
    return [name, Number(w)];
  });
}

/** `A-B` of --frames: two numbers, A before B. */
function frameRange(s) {
  const m = /^\s*(-?\d+(?:\.\d+)?)\s*-\s*(-?\d+(?:\.\d+)?)\s*$/.exec(s ?? '');
  if (!m) throw usageError(`--frames '${s}' must be A-B (two frame numbers)`);
  const [a, b] = [Number(m[1]), Number(m[2])];
  if (b < a) throw usageError(`--frames '${s}' is out of order: the first frame comes first`);
  return [a, b];
}

const SUBCOMMANDS = { emote: ['add', 'list', 'remove'], shot: ['add', 'key', 'list'] };

async function main(argv) {
  let [command, ...rest] = argv;
  if (!command || command === '--help' || command === '-h' || command === 'help') {
    process.stdout.write(USAGE.main + '\n');
    return 0;
  }
  if (command === '--version') {
    const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8'));
    process.stdout.write(`tuft ${pkg.version}\n`);
    return 0;
  }
  if (!(command in USAGE) || command === 'main') throw usageError(`unknown command '${command}'`);
  let usage = USAGE[command];
  if (command in SUBCOMMANDS) {
    const sub = rest[0];
    if (sub === undefined || sub === '--help' || sub === '-h') {
      process.stdout.write(usage + '\n');
      return 0;
    }
    if (!SUBCOMMANDS[command].includes(sub)) {
      throw usageError(`unknown '${command}' command '${sub}' (expected ${SUBCOMMANDS[command].join(', ')})`);
    }
    command = `${command} ${sub}`;
    rest = rest.slice(1);
  }
  const options = {
    help: { type: 'boolean', short: 'h' },
    json: { type: 'boolean' },
    output: { type: 'string', short: 'o' },
    scalp: { type: 'string' },
    percent: { type: 'string' },
    seed: { type: 'string' },
    sculpt: { type: 'string' },
    method: { type: 'string' },
    mode: { type: 'string' },
    count: { type: 'string' },
    name: { type: 'string' },
    emote: { type: 'string', multiple: true },
    shot: { type: 'string' },
    frames: { type: 'string' },
    frame: { type: 'string' },
    ease: { type: 'string' },
  };
  let parsed;
  try {
    parsed = parseArgs({ args: rest, options, allowPositionals: true, strict: true });
  } catch (e) {
    throw usageError(e.message.split('\n')[0]);
  }
  const { values: v, positionals } = parsed;
  if (v.help) {
    process.stdout.write(usage + '\n');
    return 0;
  }
  const allowed = {
    info: ['json', 'scalp'],
    convert: ['output', 'scalp'],
    'style-guides': ['output', 'scalp', 'percent', 'seed'],
    move: ['output', 'scalp', 'sculpt', 'method', 'mode', 'emote', 'shot'],
    'render-hairs': ['output', 'scalp', 'count', 'seed'],
    'emote add': ['output', 'scalp', 'name', 'sculpt'],
    'emote list': ['json'],
    'emote remove': ['output', 'name'],
    'shot add': ['output', 'name', 'frames', 'percent', 'seed', 'mode'],
    'shot key': ['output', 'shot', 'frame', 'emote', 'ease'],
    'shot list': ['json'],
  }[command];
  for (const k of Object.keys(v)) {
    if (!allowed.includes(k)) throw usageError(`'${command}' takes no --${k}`);
  }
  if (positionals.length !== 1) throw usageError(`'${command}' needs exactly one input file`);
  const input = positionals[0];
  const needsOutput = !['info', 'emote list', 'shot list'].includes(command);
  const usdOnly = command.startsWith('emote ') || command.startsWith('shot ');
  if (needsOutput && !v.output) {
    throw usageError(`'${command}' needs -o OUT (${usdOnly ? '.usda, .usdc or .usdz' : '.usda, .usdc, .usdz or .abc'})`);
  }
  const encoding = needsOutput ? extname(v.output).slice(1).toLowerCase() : null;
  if (needsOutput && !['usda', 'usdc', 'usdz', 'abc'].includes(encoding)) {
    throw usageError(`output '${v.output}' must end in .usda, .usdc, .usdz or .abc`);
  }
  if (usdOnly && encoding === 'abc') {
    throw usageError(`emotes and shots are kept in USD files: output '${v.output}' must end in .usda, .usdc or .usdz`);
  }
  const number = (name, { integer = false, min = -Infinity, max = Infinity } = {}) => {
    const s = v[name];
    const x = Number(s);
    if (s === undefined || s.trim() === '' || !Number.isFinite(x) || (integer && !Number.isInteger(x)) || x < min || x > max) {
      throw usageError(`--${name} '${s}' must be ${integer ? 'an integer' : 'a number'} from ${min} to ${max}`);
    }
    return x;
  };
  const required = (name, what) => {
    if (v[name] === undefined) throw usageError(`'${command}' needs --${name} ${what}`);
    return v[name];
  };
  const percent = command === 'style-guides' ? (required('percent', 'P'), number('percent', { min: 0, max: 100 })) : v.percent === undefined ? undefined : number('percent', { min: 0, max: 100 });
  const seed = v.seed === undefined ? 1 : number('seed', { integer: true, min: 0, max: Number.MAX_SAFE_INTEGER });
  if (command === 'shot add' && v.seed !== undefined && v.percent === undefined) throw usageError("'shot add' takes --seed only with --percent P");
  const count = command === 'render-hairs' ? (required('count', 'N'), number('count', { integer: true, min: 1, max: 100_000_000 })) : 0;
  const method = v.method ?? 'mover';
  if (!['mover', 'kernel'].includes(method)) throw usageError(`--method '${method}' must be mover or kernel`);
  const mode = v.mode ?? 'pre';
  if (!['pre', 'post'].includes(mode)) throw usageError(`--mode '${mode}' must be pre or post`);
  const weights = emoteWeights(v.emote);
  if (command === 'move') {
    const given = ['sculpt', 'emote', 'shot'].filter((k) => v[k] !== undefined);
    if (given.length === 0) throw usageError("'move' needs --sculpt SCULPT.usda, --emote NAME=W or --shot S");
    if (given.length > 1) throw usageError(`'move' takes one of --sculpt, --emote and --shot, not ${given.map((k) => `--${k}`).join(' and ')}`);
    if (v.shot !== undefined && v.mode !== undefined) throw usageError("'move --shot' plays the shot in its own mode (see tuft shot list); drop --mode");
  }
  if (command === 'emote add') required('sculpt', 'SCULPT.usda');
  if (command === 'emote add' || command === 'emote remove' || command === 'shot add') required('name', command.startsWith('shot') ? 'S' : 'NAME');
  const frames = command === 'shot add' ? frameRange(required('frames', 'A-B')) : null;
  if (command === 'shot key') {
    required('shot', 'S');
    required('frame', 'F');
    if (weights.length === 0) throw usageError("'shot key' needs --emote NAME=W (one or more)");
  }
  const frame = command === 'shot key' ? number('frame') : 0;
  const ease = v.ease ?? '';
  if (ease !== '' && !['linear', 'smooth'].includes(ease)) throw usageError(`--ease '${ease}' must be linear or smooth`);

  const { initTuftNode, GroomDocument } = await import('../build/lib/core/node.js');
  await initTuftNode();
  const bytes = readBytes(input);
  const doc = blame(input, () => GroomDocument.read(bytes, basename(input)));
  if (v.scalp) {
    const s = readBytes(v.scalp);
    blame(v.scalp, () => doc.setScalp(s, basename(v.scalp)));
  }
  if (command === 'info') {
    const info = doc.info();
    if (v.json) {
      process.stdout.write(JSON.stringify(info) + '\n');
    } else {
      const lines = [`${input}: ${info.format}`];
      lines.push(info.scalp ? `scalp: ${info.scalp.vertices} vertices, ${info.scalp.faces} faces` : 'scalp: none');
      lines.push(`layers: ${info.layers.length}`);
      const w = Math.max(4, ...info.layers.map((l) => l.name.length));
      for (const l of info.layers) {
        lines.push(`  ${l.name.padEnd(w)}  ${l.scope.padEnd(4)}  ${l.role.padEnd(6)}  ${String(l.curves).padStart(8)} curves  ${String(l.points).padStart(10)} points`);
      }
      const [emotes, shots] = [doc.emotes(), doc.shots()];
      if (emotes.length) lines.push(`emotes: ${emotes.map((e) => e.name).join(', ')}`);
      if (shots.length) lines.push(`shots: ${shots.map((x) => x.name).join(', ')}`);
      for (const x of info.warnings) lines.push(`warning: ${x}`);
      process.stdout.write(lines.join('\n') + '\n');
    }
    return 0;
  }
  if (command === 'emote list') {
    const list = doc.emotes();
    if (v.json) {
      process.stdout.write(JSON.stringify(list) + '\n');
    } else {
      const lines = list.length ? list.map((e) => `${e.name}: ${e.styleGuides} style guide(s) in ${e.layers.length ? e.layers.join(', ') : 'no layers'}`) : [`${input}: no emotes`];
      process.stdout.write(lines.join('\n') + '\n');
    }
    return 0;
  }
  if (command === 'shot list') {
    const list = doc.shots();
    if (v.json) {
      process.stdout.write(JSON.stringify(list) + '\n');
    } else {
      const lines = list.length ? [] : [`${input}: no shots`];
      for (const s of list) {
        const set = s.styleGuides === 'rig' ? "the rig's style guides" : `style guides at ${s.styleGuides.percent} % (seed ${s.styleGuides.seed})`;
        lines.push(`${s.name}: frames ${s.frames[0]}-${s.frames[1]}, ${s.mode}-simulation, motion ${s.motion}, ${set}, ${s.keys.length} key(s)`);
        for (const k of s.keys) {
          const w = Object.entries(k.weights).map(([n, x]) => `${n}=${x}`).join(' ');
          lines.push(`  frame ${k.frame}: ${w || 'no weights'} (${k.ease})`);
        }
      }
      process.stdout.write(lines.join('\n') + '\n');
    }
    return 0;
  }
  const bar = progressBar();
  let out;
  let summary = '';
  try {
    if (command === 'convert') {
      out = doc;
    } else if (command === 'style-guides') {
      out = blame(input, () => doc.withStyleGuides(percent, seed));
      const styles = out.info().layers.filter((l) => l.role === 'style');
      summary = `${styles.reduce((s, l) => s + l.curves, 0)} style guides in ${styles.length} layer(s)`;
    } else if (command === 'move') {
      let r;
      if (v.sculpt !== undefined) {
        const sb = readBytes(v.sculpt);
        const sculpt = blame(v.sculpt, () => GroomDocument.read(sb, basename(v.sculpt)));
        r = blame(input, () => doc.moved(sculpt, { method, mode, onProgress: bar }));
      } else if (v.shot !== undefined) {
        r = blame(input, () => doc.movedShot(v.shot, { method, onProgress: bar }));
      } else {
        r = blame(input, () => doc.movedWithEmotes(Object.fromEntries(weights), { method, mode, onProgress: bar }));
      }
      out = r.document;
      summary = `${r.sculpted} sculpted style guide(s) moved ${r.moved} sim guide(s)${r.frames ? ` on ${r.frames} frames` : ''}`;
    } else if (command === 'emote add') {
      const sb = readBytes(v.sculpt);
      const sculpt = blame(v.sculpt, () => GroomDocument.read(sb, basename(v.sculpt)));
      out = blame(input, () => doc.withEmote(sculpt, v.name));
      const e = out.emotes().find((x) => x.name === v.name);
      summary = `emote '${v.name}' on ${e.styleGuides} style guide(s) in ${e.layers.length} layer(s)`;
    } else if (command === 'emote remove') {
      out = blame(input, () => doc.withoutEmote(v.name));
      summary = `removed emote '${v.name}'`;
    } else if (command === 'shot add') {
      out = blame(input, () => doc.withShot(v.name, { start: frames[0], end: frames[1], percent, seed, mode }));
      summary = `shot '${v.name}', frames ${frames[0]}-${frames[1]}, ${mode}-simulation, ${percent === undefined ? "the rig's style guides" : `style guides at ${percent} % (seed ${seed})`}`;
    } else if (command === 'shot key') {
      out = blame(input, () => doc.withKey(v.shot, frame, Object.fromEntries(weights), ease === '' ? undefined : ease));
      const s = out.shots().find((x) => x.name === v.shot);
      summary = `shot '${v.shot}' keyed at frame ${frame} (${s.keys.length} key(s))`;
    } else if (command === 'render-hairs' && (encoding === 'usda' || encoding === 'usdc')) {
      // Streamed: each render layer is blended and written in turn, so the
      // output never exists twice in memory (see BENCHMARKS.md).
      let fd;
      try {
        fd = openSync(v.output, 'w');
      } catch (e) {
        throw new Failure(v.output, `cannot write (${e.code ?? e.message})`);
      }
      let r;
      let ok = false;
      try {
        r = blame(input, () =>
          doc.writeRenderHairs(count, seed, encoding, (offset, bytes) => {
            let done = 0;
            while (done < bytes.length) done += writeSync(fd, bytes, done, bytes.length - done, offset + done);
          }, bar),
        );
        ok = true;
      } finally {
        closeSync(fd);
        // A half-written file is no file: leave nothing behind on failure.
        if (!ok) rmSync(v.output, { force: true });
      }
      endProgress(bar);
      const report = [`wrote ${v.output}: ${r.hairs} render hairs in ${r.layers} layer(s)`];
      for (const x of r.warnings) report.push(`warning: ${x}`);
      process.stdout.write(report.join('\n') + '\n');
      return 0;
    } else if (command === 'render-hairs') {
      out = blame(input, () => doc.withRenderHairs(count, seed, bar));
      const renders = out.info().layers.filter((l) => l.role === 'render');
      summary = `${renders.reduce((s, l) => s + l.curves, 0)} render hairs in ${renders.length} layer(s)`;
    }
  } finally {
    endProgress(bar);
  }
  const data = blame(input, () => out.toFile(encoding));
  try {
    writeFileSync(v.output, data);
  } catch (e) {
    throw new Failure(v.output, `cannot write (${e.code ?? e.message})`);
  }
  // Warnings about the data go to stdout with the report: stderr stays
  // empty on success, as scripts expect.
  const report = [`wrote ${v.output}${summary ? `: ${summary}` : ''}`];
  for (const x of out.info().warnings) report.push(`warning: ${x}`);
  if (encoding === 'abc' && (out.emotes().length || out.shots().length)) {
    report.push('warning: Alembic holds no emotes or shots: they were left out (write .usda, .usdc or .usdz to keep them)');
  }
  process.stdout.write(report.join('\n') + '\n');
  return 0;
}

main(process.argv.slice(2)).then(
  (code) => process.exit(code),
  (e) => {
    let message = (e instanceof Error ? e.message : String(e)).split('\n')[0];
    // The core says what is missing; the fix on the command line is a flag.
    if (message.endsWith('no scalp mesh: the file has none')) message += ' (pass one with --scalp MESH)';
    const where = e instanceof Failure && e.file ? `${e.file}: ` : '';
    process.stderr.write(`tuft: error: ${where}${message}\n`);
    process.exit(e instanceof Failure ? e.code : 1);
  },
);
