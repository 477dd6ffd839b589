// Drives the page of `motion serve` in Debian's headless Chromium (puppeteer-core) and
// prints what it saw as one JSON object; tests/cli/viewer_browser_tests.py judges it.
// usage: node viewer_page.mjs URL CLIP FRAMES(comma-separated) SCREENSHOT.png [compare]
// With `compare` (a server started with --compare), it also waits for the side-by-side
// stream and records, at the same frames, its drawn joints and the error the page shows.
import puppeteer from 'puppeteer-core';

const [url, clip, framesArg, screenshot, mode] = process.argv.slice(2);
const frames = framesArg.split(',').map(Number);
const out = { consoleErrors: [], requests: {} };
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1200,800'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 800 });
  page.on('console', (m) => { if (m.type() === 'error') out.consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => out.consoleErrors.push(String(e)));
  page.on('requestfailed', (r) => out.consoleErrors.push(`request failed: ${r.url()}`));
  page.on('response', async (r) => {
    const u = new URL(r.url());
    if (u.pathname === '/api/positions' && u.searchParams.get('source') !== 'compare')
      out.requests[u.searchParams.get('level')] = Number(r.headers()['content-length']);
  });
  await page.goto(url, { waitUntil: 'networkidle0', timeout: 60000 });
  out.listed = await page.$$eval('#clips li', (lis) => lis.map((li) => li.dataset.name));
  // The filmstrips on screen have loaded (the others load lazily, when scrolled to).
  await page.waitForFunction(() => [...document.querySelectorAll('#clips img')].slice(0, 4)
    .every((i) => i.complete && i.naturalWidth > 0),
                             { timeout: 60000 });
  const t0 = Date.now();
  // A click on the element itself: the list reflows while filmstrips load, so a click at
  // coordinates could land on a neighbour.
  await page.$eval(`#clips li[data-name="${clip}"]`, (li) => li.click());
  await page.waitForFunction(() => window.viewerState.firstFrameMs !== null, { timeout: 60000 });
  out.clickToFirstFrameMs = Date.now() - t0;
  await page.waitForFunction(() => window.viewerState.playing === 'full', { timeout: 120000 });
  out.clickToFullMs = Date.now() - t0;
  out.state = await page.evaluate(() => {
    const s = window.viewerState;
    return { firstFrameMs: s.firstFrameMs, fullMs: s.fullMs, bytes: s.bytes, playing: s.playing, status: document.getElementById('status').textContent };
  });
  out.drawn = {};
  for (const f of frames) out.drawn[f] = await page.evaluate((g) => window.viewerState.showFrame(g), f);
  if (mode === 'compare') {
    await page.waitForFunction(() => { const c = window.viewerState.compare; return c && (c.error || c.problem); },
                               { timeout: 120000 });
    out.compare = await page.evaluate(() => {
      const c = window.viewerState.compare;
      return { name: c.name, source: c.source, offset: c.offset, problem: c.problem,
               selected: document.getElementById('compare-with').value, graphShown: !document.getElementById('error-graph').hidden };
    });
    out.compare.frames = {};
    for (const f of frames) out.compare.frames[f] = await page.evaluate((g) => window.viewerState.showCompareFrame(g), f);
  }
  await page.evaluate(() => window.viewerState.showFrame(Math.floor(window.viewerState.clip.frames / 2)));
  await page.screenshot({ path: screenshot });
} finally {
  await browser.close();
}
console.log(JSON.stringify(out));
