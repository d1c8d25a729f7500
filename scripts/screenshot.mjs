// node scripts/screenshot.mjs URL OUT.png [width height] — a screenshot of the app once the groom is shown.
import { chromium } from '@playwright/test';
import { chromiumArgs } from '../tests/browser/chromium.mjs';

const [url, out, w = '1280', h = '800', az, el] = process.argv.slice(2);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: chromiumArgs });
const page = await browser.newPage({ viewport: { width: Number(w), height: Number(h) } });
page.on('pageerror', (e) => console.error('pageerror:', e.message));
await page.goto(url);
const t0 = Date.now();
await page.evaluate(() => window.tuft.ready);
console.log(`ready after ${Date.now() - t0} ms`, JSON.stringify(await page.evaluate(() => window.tuft.state().stats)));
if (az !== undefined) await page.evaluate((v) => window.tuft.setView(v), { azimuth: Number(az), elevation: Number(el ?? 10) });
await page.evaluate(() => window.tuft.frame());
// The full demo (2 M render hairs) takes SwiftShader longer than the default 30 s to draw.
await page.screenshot({ path: out, timeout: 180_000 });
await browser.close();
