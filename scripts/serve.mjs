// Serves the built app (dist/) on 127.0.0.1 and prints its URL.
import { spawn } from 'node:child_process';

const port = Number(process.env.PORT ?? 5173);
const url = `http://127.0.0.1:${port}/`;
const child = spawn(
  process.execPath,
  ['node_modules/vite/bin/vite.js', 'preview', '--host', '127.0.0.1', '--port', String(port), '--strictPort', '--logLevel', 'warn'],
  { stdio: 'inherit' },
);
console.log(`\nTuft is running at ${url}  (demo creature; add ?size=0.1 for a lighter one)\nPress Ctrl+C to stop.\n`);
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => child.kill(sig));
child.on('exit', (code) => process.exit(code ?? 0));
