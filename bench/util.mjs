// Helpers shared by the Node benchmark runners.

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
