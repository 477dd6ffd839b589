// Drives the page of `motion serve` in Debian's headless Chromium (puppeteer-core) and
// prints what it saw as one JSON object; tests/cli/viewer_browser_tests.py judges it.
// usage: node viewer_page.mjs URL CLIP FRAMES(comma-separated) SCREENSHOT.png [compare] [search=JOINT:Y0]
//        node viewer_page.mjs URL --timing CLIP,CLIP,...
// With `compare` (a server started with --compare), it also waits for the side-by-side
// stream and records, at the same frames, its drawn joints and the error the page shows.
// Then it asks for the poses similar to the frame shown (other clips only) and clicks the
// first, and (with search=) finds the frames where JOINT is at height Y0 or more and clicks
// the first run, recording what each opened. --timing clicks each clip in turn (each once
// the previous one is fully refined) and records the times from the click.
import puppeteer from 'puppeteer-core';

const [url, clip, framesArg, screenshot, ...modes] = process.argv.slice(2);
const timing = clip === '--timing';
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
  if (timing) out.timing = await clickEach(page, framesArg.split(','));
  else await playAndSearch(page);
} finally {
  await browser.close();
}
console.log(JSON.stringify(out));

async function playAndSearch(page) {
  const frames = framesArg.split(',').map(Number);
  out.listed = await page.$$eval('#clips li', (lis) => lis.map((li) => li.dataset.name));
  // The filmstrips on screen have loaded (the others load lazily, when scrolled to).
  await page.waitForFunction(() => [...document.querySelectorAll('#clips img')].slice(0, 4)
    .every((i) => i.complete && i.naturalWidth > 0),
                             { timeout: 60000 });
  Object.assign(out, await clickClip(page, clip));
  out.state = await page.evaluate(() => {
    const s = window.viewerState;
    return { firstFrameMs: s.firstFrameMs, fullMs: s.fullMs, marks: s.marks, bytes: s.bytes, playing: s.playing, status: document.getElementById('status').textContent };
  });
  out.drawn = {};
  for (const f of frames) out.drawn[f] = await page.evaluate((g) => window.viewerState.showFrame(g), f);
  if (modes.includes('compare')) {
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
  out.similar = await similarPoses(page);
  const search = modes.find((m) => m.startsWith('search='));
  if (search) out.found = await findInBox(page, ...search.slice(7).split(':'));
  await page.screenshot({ path: screenshot });
}

// Whether the page shows `name` at full quality, drawn at `frame` (run in the page).
function opened(name, frame) {
  const s = window.viewerState;
  return s.clip && s.clip.name === name && s.playing === 'full' && s.player.frame === frame;
}

// Clicks a clip of the list; the times from the click to its first frame and to the full clip.
async function clickClip(page, name) {
  const t0 = Date.now();
  // A click on the element itself: the list reflows while filmstrips load, so a click at
  // coordinates could land on a neighbour.
  await page.$eval(`#clips li[data-name="${name}"]`, (li) => li.click());
  await page.waitForFunction((n) => window.viewerState.firstFrameMs !== null && window.viewerState.clip.name === n,
                             { timeout: 60000 }, name);
  const clickToFirstFrameMs = Date.now() - t0;
  await page.waitForFunction(() => window.viewerState.playing === 'full', { timeout: 120000 });
  return { clickToFirstFrameMs, clickToFullMs: Date.now() - t0 };
}

async function clickEach(page, names) {
  const times = [];
  for (const name of names) {
    const t = await clickClip(page, name);
    const s = await page.evaluate(() => ({ firstFrameMs: window.viewerState.firstFrameMs, fullMs: window.viewerState.fullMs,
                                          marks: window.viewerState.marks, bytes: window.viewerState.bytes,
                                          frames: window.viewerState.clip.frames }));
    times.push({ name, ...t, ...s });
  }
  return times;
}

// Clicks an entry of the results (an element with data-name and data-frame) and waits
// until the page plays that clip at full quality at that frame; what it then draws.
async function openResult(page, selector) {
  const target = await page.$eval(selector, (e) => ({ name: e.dataset.name, frame: Number(e.dataset.frame) }));
  await page.$eval(selector, (e) => e.click());
  await page.waitForFunction(opened, { timeout: 120000 }, target.name, target.frame);
  return { ...target, ...(await page.evaluate(() => ({
    drawn: window.viewerState.player.drawnJoints(), timeline: Number(document.getElementById('timeline').value) }))) };
}

// "similar poses" of the frame shown, other clips only; the list, then its first entry opened.
async function similarPoses(page) {
  await page.$eval('#similar-other', (e) => { e.checked = true; });
  await page.click('#similar');
  await page.waitForSelector('#similar-list li', { timeout: 60000 });
  const asked = await page.evaluate(() => window.viewerState.similar);
  const shown = await page.$$eval('#similar-list li', (lis) => lis.map((li) => [li.dataset.name, Number(li.dataset.frame)]));
  return { asked, shown, opened: await openResult(page, '#similar-list li') };
}

// The box form: `joint` at height y0 or more; the frames found, then the first run opened.
async function findInBox(page, joint, y0) {
  await page.$eval('#box-joint', (e, j) => { e.value = j; }, joint);
  await page.$eval('#box-y0', (e, y) => { e.value = y; }, y0);
  await page.click('#box-find');
  await page.waitForSelector('#found li a', { timeout: 60000 });
  const found = await page.evaluate(() => window.viewerState.found);
  return { joint, y0: Number(y0), rows: found.rows.map((r) => [r.name, r.frame]), truncated: found.truncated,
           links: await page.$$eval('#found a', (as) => as.length), opened: await openResult(page, '#found li a') };
}
