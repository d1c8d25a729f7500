// Serves the built app (dist/) on 127.0.0.1 and prints its URL once it
// answers. The default port is 5173 (PORT overrides it); when that port is
// busy the next free one is taken. If the server cannot start, it says why
// and exits non-zero, and no URL is printed.
import { spawn } from 'node:child_process';
import { createServer } from 'node:net';

const host = '127.0.0.1';
const first = Number(process.env.PORT ?? 5173);
const tries = 20;

/** Whether nothing listens on `port` (a listen there succeeds). */
function free(port) {
  return new Promise((resolve) => {
    const s = createServer();
    s.once('error', () => resolve(false));
    s.listen(port, host, () => s.close(() => resolve(true)));
  });
}

let port = null;
for (let p = first; p < first + tries; p++) {
  if (await free(p)) {
    port = p;
    break;
  }
}
if (port === null) {
  console.error(`\nTuft cannot serve: ports ${first}–${first + tries - 1} on ${host} are all in use. Set PORT to a free port (PORT=8080 npm start).`);
  process.exit(1);
}
if (port !== first) console.log(`Port ${first} is in use; serving on ${port}.`);

const url = `http://${host}:${port}/`;
// --bypass-lock: our own port choice replaces vite's one-preview-per-project lock, so a second Tuft
// (another port, the same checkout) serves instead of being refused.
const child = spawn(
  process.execPath,
  ['node_modules/vite/bin/vite.js', 'preview', '--host', host, '--port', String(port), '--strictPort', '--bypass-lock', '--logLevel', 'warn'],
  { stdio: 'inherit' },
);
let exited = false;
child.on('exit', (code, signal) => {
  exited = true;
  if (!serving) {
    console.error(`\nTuft cannot serve: the preview server stopped before answering (${signal ?? `exit code ${code}`}); see its message above.`);
    process.exit(code || 1);
  }
  process.exit(code ?? 0);
});
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => child.kill(sig));

let serving = false;
const deadline = Date.now() + 60_000;
while (!exited && Date.now() < deadline) {
  try {
    if ((await fetch(url)).ok) {
      serving = true;
      break;
    }
  } catch {
    // Not listening yet.
  }
  await new Promise((r) => setTimeout(r, 200));
}
if (serving) {
  console.log(`\nTuft is running at ${url}  (demo creature; add ?size=0.1 for a lighter one)\nPress Ctrl+C to stop.\n`);
} else if (!exited) {
  console.error(`\nTuft cannot serve: ${url} did not answer within 60 s.`);
  child.kill('SIGTERM');
  process.exit(1);
}
