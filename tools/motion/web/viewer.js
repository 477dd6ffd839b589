// The page of `motion serve` (docs/viewer.md): the clip list with filmstrips and
// search, and the player, which starts from the coarse preview and refines to the
// full clip; the side-by-side mode draws a second stream of the clip beside it with
// the per-frame error; content search lists the poses nearest the frame shown and the
// frames where a joint is inside a box. window.viewerState exposes what it plays (for the
// browser test).
import { Player, Track } from '/player.js';

const $ = (id) => document.getElementById(id);
const player = new Player($('view'));
const state = { clips: [], clip: null, playing: null, bytes: {}, firstFrameMs: null, player, sources: null,
                candidates: [], compare: null, layer: null, similar: null, found: null };
window.viewerState = state;
let request = 0;  // the latest clip chosen; answers for earlier ones are dropped
let compareRequest = 0;  // the same for the side-by-side stream

async function getJson(url) {
  const r = await fetch(url);
  const body = await r.json();
  if (!r.ok) throw new Error(body.error || r.statusText);
  return body;
}

// `layer`: the quality layers 0..layer of a layered stream (null: all).
async function getTrack(name, level, source = 'self', layer = null) {
  const q = layer === null ? '' : `&layer=${layer}`;
  const r = await fetch(`/api/positions?name=${encodeURIComponent(name)}&level=${level}&source=${source}${q}`);
  if (!r.ok) throw new Error((await r.json()).error || r.statusText);
  const h = (k) => Number(r.headers.get(k));
  const data = new Float32Array(await r.arrayBuffer());
  return new Track(data, h('X-Motion-Nodes'), h('X-Motion-First-Frame'), h('X-Motion-Frame-Step'), level,
                   h('X-Motion-Stream-Bytes'));
}

function fmtLength(x) { return x.toPrecision(3); }

function fmtBytes(n) { return n < 1024 ? `${n} B` : n < 1 << 20 ? `${(n / 1024).toFixed(1)} KiB` : `${(n / 1048576).toFixed(2)} MiB`; }

function showStatus() {
  const c = state.clip;
  if (!c) return;
  const b = state.bytes;
  const parts = [`${c.name}: playing ${state.playing}`];
  if (b.preview !== undefined) parts.push(`preview (level ${c.preview_level}) ${fmtBytes(b.preview)}`);
  const layers = state.layer === null ? '' : `, layers 0..${state.layer} of ${c.layers}`;
  if (b.full !== undefined) parts.push(`full (level 0${layers}) ${fmtBytes(b.full)}`);
  else parts.push('full clip loading');
  const m = state.compare;
  if (m && m.error) parts.push(`beside ${m.name} (${m.label}): max error ${fmtLength(m.error.max_position_error)} at frame ${m.error.max_frame} (${m.error.max_node}), mean ${fmtLength(m.error.mean_position_error)}`);
  else if (m && m.problem) parts.push(`beside ${m.name} (${m.label}): ${m.problem}`);
  $('status').textContent = parts.join(' · ');
}

// Filmstrips load through a queue: at most two at once, visible ones only, and none while
// a clip is opening, so that a click's requests never wait behind the list's images for
// one of the browser's six connections to the server.
const thumbnails = { queue: [], inFlight: 0, paused: false };
const thumbnailObserver = new IntersectionObserver((entries) => {
  for (const e of entries) {
    if (!e.isIntersecting) continue;
    thumbnailObserver.unobserve(e.target);
    thumbnails.queue.push(e.target);
  }
  pumpThumbnails();
});
function pumpThumbnails() {
  while (!thumbnails.paused && thumbnails.inFlight < 2 && thumbnails.queue.length) {
    const img = thumbnails.queue.shift();
    if (!img.isConnected) continue;
    ++thumbnails.inFlight;
    const done = () => { --thumbnails.inFlight; pumpThumbnails(); };
    img.addEventListener('load', done, { once: true });
    img.addEventListener('error', done, { once: true });
    img.src = img.dataset.src;
  }
}
function pauseThumbnails(paused) { thumbnails.paused = paused; pumpThumbnails(); }

function renderList() {
  const ul = $('clips');
  ul.replaceChildren();
  for (const c of state.clips) {
    const li = document.createElement('li');
    li.dataset.name = c.name;
    const title = document.createElement('div');
    title.textContent = c.name;
    const facts = document.createElement('div');
    facts.className = 'facts';
    const user = Object.entries(c.user).map(([k, v]) => `${k}: ${v}`).join(', ');
    facts.textContent = `${c.frames} frames · ${(c.frames * c.frame_time).toFixed(1)} s · ${c.codec} ${c.mode} · ${fmtBytes(c.bytes)}${user ? ' · ' + user : ''}`;
    const img = document.createElement('img');
    img.alt = `filmstrip of ${c.name}`;
    img.width = 320;
    img.height = 64;
    img.dataset.src = `/api/thumbnail?name=${encodeURIComponent(c.name)}&poses=6&width=320&height=64`;
    thumbnailObserver.observe(img);
    li.append(title, img, facts);
    li.addEventListener('click', () => openClip(c.name).catch(report));
    if (state.clip && state.clip.name === c.name) li.classList.add('selected');
    ul.append(li);
  }
  $('count').textContent = `${state.clips.length} clips`;
}

async function loadList() {
  const q = $('search').value;
  const body = await getJson(`/api/clips${q ? '?q=' + encodeURIComponent(q) : ''}`);
  if (q !== $('search').value) return;
  state.clips = body.clips;
  renderList();
}

// The streams the side-by-side mode can show: the --compare library's clips, or else
// this library's own; fetched once.
async function loadCandidates() {
  const first = await getJson('/api/clips?limit=1');
  state.sources = first.sources;
  const source = state.sources.compare ? 'compare' : 'self';
  state.candidates = (await getJson(`/api/clips?source=${source}`)).clips.map((c) => ({ ...c, source }));
}

// Opens a clip at full-rate frame `frame` (the first by default).
async function openClip(name, frame = 0) {
  const mine = ++request;
  const t0 = performance.now();
  state.playing = null;
  state.bytes = {};
  state.firstFrameMs = null;
  state.fullMs = null;
  state.marks = {};
  state.layer = null;
  for (const li of $('clips').children) li.classList.toggle('selected', li.dataset.name === name);
  pauseThumbnails(true);
  try {
    await showFirstFrame(name, mine, t0, frame);
  } finally {
    if (mine === request) pauseThumbnails(false);
  }
}

// The clip's coarse preview on screen, then (not awaited by the caller's pause of the
// filmstrips) the full clip.
// state.marks: the milliseconds from the click to each step (clip, preview, drawn, painted,
// full, refined), for the browser test's profile of the first frame.
async function showFirstFrame(name, mine, t0, frame) {
  const mark = (k) => { state.marks[k] = performance.now() - t0; };
  const clip = await getJson(`/api/clip?name=${encodeURIComponent(name)}`);
  mark('clip');
  if (mine !== request) return;
  state.clip = clip;
  const parents = clip.joints.map((j) => j.parent);
  const preview = await getTrack(name, clip.preview_level);
  mark('preview');
  if (mine !== request) return;
  state.bytes.preview = preview.bytes;
  state.playing = clip.preview_level > 0 ? 'preview' : 'full';
  player.load(parents, preview);
  setupControls(clip, Math.min(Math.max(frame, 0), clip.frames - 1));
  mark('drawn');
  showStatus();
  // On screen: rendered at the browser's next frame. Only then is the full clip asked for:
  // the server answers one request at a time, and the full clip's decoding, on the same
  // cores as the browser, would hold the preview back or delay that frame.
  await new Promise((resolve) => player.afterRender(resolve));
  if (mine !== request) return;
  mark('painted');
  state.firstFrameMs = state.marks.painted;
  refineLater(getTrack(name, 0), mine, t0).catch(report);
}

async function refineLater(full, mine, t0) {
  const track = await full;
  if (mine !== request) return;
  state.marks.full = performance.now() - t0;
  state.bytes.full = track.bytes;
  player.refine(track);
  state.fullMs = state.marks.refined = performance.now() - t0;
  state.playing = 'full';
  showStatus();
}

// Fills the compare list with the streams of the same length as `clip` (another clip of
// this library, or a clip of the --compare library) and shows the --compare library's
// clip of the same name at once when there is one.
async function setupCompare(clip) {
  await candidatesReady;
  if (clip !== state.clip || !state.sources) return;
  const sel = $('compare-with');
  sel.replaceChildren(new Option('nothing', ''));
  let pick = '';
  for (const c of state.candidates) {
    if (c.frames !== clip.frames || (c.source === 'self' && c.name === clip.name)) continue;
    const label = c.source === 'compare' ? `${c.name} (${state.sources.compare})` : c.name;
    sel.append(new Option(`${label} · ${c.codec} ${c.mode} · ${fmtBytes(c.bytes)}`, c.name));
    if (c.source === 'compare' && c.name === clip.name) pick = c.name;
  }
  sel.disabled = sel.options.length < 2;
  sel.value = pick;
  return openCompare(pick);
}

async function openCompare(withName) {
  const mine = ++compareRequest;
  const clip = state.clip;
  state.compare = null;
  player.setCompare(null);
  drawErrorGraph();
  if (!withName || !clip) { showStatus(); return; }
  const source = state.sources.compare ? 'compare' : 'self';
  const label = source === 'compare' ? state.sources.compare : state.sources.self;
  const q = `name=${encodeURIComponent(withName)}&source=${source}`;
  const [info, track, error] = await Promise.all([
    getJson(`/api/clip?${q}`),
    getTrack(withName, 0, source),
    getJson(`/api/error?name=${encodeURIComponent(clip.name)}&with=${encodeURIComponent(withName)}&source=${source}`)
      .catch((e) => ({ problem: e.message })),
  ]);
  if (mine !== compareRequest || clip !== state.clip) return;
  state.compare = { name: withName, source, label, bytes: track.bytes, offset: null,
                    error: error.problem ? null : error, problem: error.problem || null };
  player.setCompare(info.joints.map((j) => j.parent), track);
  state.compare.offset = player.offset.slice();
  showFrame(player.frame);
  showStatus();
}

// The per-frame error of the side-by-side mode: the largest node distance per frame
// (dark) and the mean (light), 0 at the bottom, the clip's largest at the top; a
// vertical line at the frame shown.
function drawErrorGraph() {
  const canvas = $('error-graph');
  const e = state.compare && state.compare.error;
  canvas.hidden = !e;
  if (!e) { $('frame-error').textContent = ''; return; }
  const w = canvas.width = canvas.clientWidth || 600, h = canvas.height;
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, w, h);
  const top = e.max_position_error || 1, n = e.frames;
  const line = (values, color) => {
    g.strokeStyle = color;
    g.beginPath();
    values.forEach((v, f) => {
      const x = n > 1 ? (f / (n - 1)) * (w - 1) : 0, y = h - 1 - (v / top) * (h - 2);
      if (f) g.lineTo(x, y); else g.moveTo(x, y);
    });
    g.stroke();
  };
  line(e.frame_mean_position_error, '#9bb7e0');
  line(e.frame_max_position_error, '#264d99');
  const x = n > 1 ? (player.frame / (n - 1)) * (w - 1) : 0;
  g.strokeStyle = '#cc3319';
  g.beginPath(); g.moveTo(x, 0); g.lineTo(x, h); g.stroke();
  const f = Math.min(player.frame, n - 1);
  $('frame-error').textContent = `error at this frame: max ${fmtLength(e.frame_max_position_error[f])}, mean ${fmtLength(e.frame_mean_position_error[f])} (graph top: ${fmtLength(top)})`;
}

function setupControls(clip, frame) {
  const tl = $('timeline');
  tl.max = clip.frames - 1;
  tl.disabled = false;
  $('play').disabled = false;
  $('similar').disabled = false;
  const sel = $('trail-joint');
  sel.replaceChildren();
  clip.joints.forEach((j, n) => {
    if (!j.end_site) return;
    const o = document.createElement('option');
    o.value = n;
    o.textContent = j.name;
    sel.append(o);
  });
  player.setTrail($('trail').checked ? Number(sel.value) : -1);
  $('box-joints').replaceChildren(...clip.joints.map((j) => new Option(j.name)));
  const layers = $('layer');
  layers.replaceChildren(new Option('all layers', ''));
  for (let q = 0; q + 1 < clip.layers; ++q) layers.append(new Option(`layers 0..${q}`, String(q)));
  $('layer-choice').hidden = !(clip.layers > 1);
  position = frame;
  showFrame(frame);
  setupCompare(clip).catch(report);
}

function showFrame(f) {
  player.show(f);
  $('timeline').value = f;
  $('frame').textContent = `frame ${f} / ${state.clip.frames - 1}`;
  drawErrorGraph();
}

let playing = false, last = 0, position = 0;
function tick(now) {
  if (!playing || !state.clip) return;
  position += ((now - last) / 1000) * Number($('speed').value) / state.clip.frame_time;
  last = now;
  position %= state.clip.frames;
  showFrame(Math.floor(position));
  requestAnimationFrame(tick);
}

$('play').addEventListener('click', () => {
  playing = !playing;
  $('play').textContent = playing ? 'pause' : 'play';
  if (playing) { last = performance.now(); position = player.frame; requestAnimationFrame(tick); }
});
$('timeline').addEventListener('input', (e) => { position = Number(e.target.value); showFrame(position); });
$('trail').addEventListener('change', (e) => player.setTrail(e.target.checked ? Number($('trail-joint').value) : -1));
$('trail-joint').addEventListener('change', (e) => { if ($('trail').checked) player.setTrail(Number(e.target.value)); });
$('search').addEventListener('input', () => loadList().catch(report));
$('compare-with').addEventListener('change', (e) => openCompare(e.target.value).catch(report));
$('layer').addEventListener('change', (e) => setLayer(e.target.value === '' ? null : Number(e.target.value)).catch(report));
$('similar').addEventListener('click', () => findSimilar().catch(report));
$('box').addEventListener('submit', (e) => { e.preventDefault(); findInBox().catch(report); });

// The full-rate track at quality layers 0..layer (null: all) in place of the current one.
async function setLayer(layer) {
  const mine = request, clip = state.clip;
  if (!clip) return;
  const track = await getTrack(clip.name, 0, 'self', layer);
  if (mine !== request) return;
  state.layer = layer;
  state.bytes.full = track.bytes;
  state.playing = 'full';
  player.refine(track);
  showStatus();
}

// A clickable entry of the results: opens `name` at `frame`.
function resultLink(tag, text, name, frame) {
  const e = document.createElement(tag);
  e.textContent = text;
  Object.assign(e.dataset, { name, frame });
  e.addEventListener('click', () => openClip(name, frame).catch(report));
  return e;
}

function clearResults(title) {
  $('results-title').textContent = title;
  $('similar-list').replaceChildren();
  $('found').replaceChildren();
}

// The poses of the library nearest the frame shown (/api/nearest: motion_nearest), nearest
// first; without "other clips only", the frames within half a second of it are left out.
async function findSimilar() {
  const clip = state.clip, frame = player.frame;
  const near = Math.max(1, Math.round(0.5 / clip.frame_time));
  const exclude = $('similar-other').checked ? 'clip' : String(near);
  const body = await getJson(`/api/nearest?name=${encodeURIComponent(clip.name)}&frame=${frame}&k=10&exclude=${exclude}`);
  state.similar = { name: clip.name, frame, exclude, rows: body.rows };
  clearResults(`poses nearest ${clip.name} frame ${frame} (distance in skeleton heights):`);
  if (!body.rows.length) $('results-title').textContent += ' none';
  for (const r of body.rows)
    $('similar-list').append(resultLink('li', `${r.name} · frame ${r.frame} · ${r.distance.toFixed(4)}`, r.name, r.frame));
}

// The frames where a joint is inside the box (/api/search: motion_search), by clip, as
// runs of consecutive frames; a run opens its clip at its first frame.
async function findInBox() {
  const q = new URLSearchParams({ joint: $('box-joint').value.trim() });
  for (const k of ['x0', 'x1', 'y0', 'y1', 'z0', 'z1']) {
    const v = $('box-' + k).value.trim();
    if (v !== '') q.set(k, v);
  }
  const body = await getJson(`/api/search?${q}&limit=5000`);
  const clips = new Map();
  for (const r of body.rows) {
    const runs = clips.get(r.name) || [];
    const last = runs[runs.length - 1];
    if (last && last[1] + 1 === r.frame) last[1] = r.frame; else runs.push([r.frame, r.frame]);
    clips.set(r.name, runs);
  }
  state.found = { joint: body.joint, rows: body.rows, truncated: body.truncated, clips: Object.fromEntries(clips) };
  clearResults(`${body.rows.length}${body.truncated ? '+ (the first ' + body.limit + ')' : ''} frames in ${clips.size} clips where ${body.joint} is in the box:`);
  for (const [name, runs] of clips) {
    const li = document.createElement('li');
    li.append(`${name}: `);
    for (const [a, b] of runs) li.append(resultLink('a', a === b ? `${a}` : `${a}-${b}`, name, a));
    $('found').append(li);
  }
}

// Shows the frame the test asks for and returns what is drawn.
state.showFrame = (f) => { showFrame(f); return player.drawnJoints(); };
// The same for the side-by-side stream: its joints as drawn (without the offset) and the
// error the page shows at that frame.
state.showCompareFrame = (f) => {
  showFrame(f);
  return { drawn: player.drawnCompareJoints(), text: $('frame-error').textContent,
           max: state.compare && state.compare.error ? state.compare.error.frame_max_position_error[f] : null };
};

function report(e) { $('status').textContent = `error: ${e.message}`; }
loadList().catch(report);
const candidatesReady = loadCandidates().catch(report);
