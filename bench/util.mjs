// Helpers shared by the Node benchmark runners.
import { spawn } from 'node:child_process';

/** `--name value` from the command line as a number, else `d`. */
export const arg = (k, d) => {
  const i = process.argv.indexOf(`--${k}`);
  return i > 0 ? Number(process.argv[i + 1]) : d;
};

export const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/** Runs `f` once: `[milliseconds, result]`. */
export const time = (f) => {
  const t = performance.now();
  const r = f();
  return [performance.now() - t, r];
};

/** `--name` present on the command line. */
export const flag = (k) => process.argv.includes(`--${k}`);

/**
 * Serves the built app (dist/) with vite preview on `port`; resolves once it
 * answers. `stop()` ends the server.
 */
export async function previewServer(port) {
  const server = spawn(process.execPath, ['node_modules/vite/bin/vite.js', 'preview', '--host', '127.0.0.1', '--port', String(port), '--strictPort', '--bypass-lock'], { stdio: 'ignore' });
  const base = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 100; i++) {
    try {
      if ((await fetch(base)).ok) break;
    } catch {
      // Not listening yet.
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  return { base, stop: () => server.kill() };
}

/**
 * Ends a benchmark: with `--json`, one JSON line of `figures` (milliseconds unless a key says
 * otherwise; `workers` 1 and the wasm core's memory in this thread unless given); otherwise
 * `human()` prints the readable form.
 */
export async function report(figures, human) {
  if (flag('json')) {
    let memory = null;
    try {
      const { wasmMemoryBytes } = await import('../build/lib/core/node.js');
      memory = wasmMemoryBytes();
    } catch {
      // No wasm core loaded in this process (a browser benchmark): unknown here.
    }
    process.stdout.write(JSON.stringify({ workers: 1, wasm_memory_bytes: memory, ...figures }) + '\n');
  } else {
    human();
  }
}
