import { defineConfig } from '@playwright/test';
import { chromiumArgs } from './tests/browser/chromium.mjs';

const port = 4173;
export default defineConfig({
  testDir: 'tests/browser',
  testMatch: '**/*.spec.mjs',
  workers: 1,
  // Hang guards, not speed checks: a test waits as long as a loaded two-core machine needs (with a
  // compile beside them, three tests ran past the old 60 s), so it never fails for being slow.
  timeout: 180_000,
  retries: process.env.CI ? 1 : 0,
  reporter: [['list'], ['json', { outputFile: 'test-results/playwright.json' }]],
  // Screenshot baselines (toHaveScreenshot) live beside the specs, one file per name: this machine's
  // Chromium on SwiftShader is the reference renderer.
  snapshotPathTemplate: '{testDir}/screenshots/{arg}{ext}',
  expect: { timeout: 30_000, toHaveScreenshot: { maxDiffPixelRatio: 0.01, threshold: 0.15 } },
  use: {
    baseURL: `http://127.0.0.1:${port}/`,
    viewport: { width: 1280, height: 800 },
    launchOptions: { executablePath: '/usr/bin/chromium', args: chromiumArgs },
    trace: process.env.CI ? 'retain-on-failure' : 'off',
  },
  webServer: {
    command: `node node_modules/vite/bin/vite.js preview --host 127.0.0.1 --port ${port} --strictPort --bypass-lock`,
    url: `http://127.0.0.1:${port}/`,
    reuseExistingServer: false,
    timeout: 30_000,
  },
});
