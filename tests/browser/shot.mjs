// Ad-hoc: node tests/browser/shot.mjs URL OUT.png — screenshot after the groom is ready.
import { chromium } from '@playwright/test';
const [url, out] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
page.on('console', (m) => console.log('console:', m.type(), m.text()));
page.on('pageerror', (e) => console.log('pageerror:', e.message));
await page.goto(url);
const t0 = Date.now();
await page.evaluate(() => window.tuft.ready);
console.log('ready after', Date.now() - t0, 'ms', JSON.stringify(await page.evaluate(() => window.tuft.state().stats)));
await page.evaluate(() => window.tuft.frame());
await page.screenshot({ path: out });
await browser.close();
