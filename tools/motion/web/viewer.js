// The page of `motion serve` (docs/viewer.md): the clip list with filmstrips and
// search, and the player, which starts from the coarse preview and refines to the
// full clip. window.viewerState exposes what it plays (for the browser test).
import { Player, Track } from '/player.js';

const $ = (id) => document.getElementById(id);
const player = new Player($('view'));
const state = { clips: [], clip: null, playing: null, bytes: {}, firstFrameMs: null, player };
window.viewerState = state;
let request = 0;  // the latest clip chosen; answers for earlier ones are dropped

async function getJson(url) {
  const r = await fetch(url);
  const body = await r.json();
  if (!r.ok) throw new Error(body.error || r.statusText);
  return body;
}

async function getTrack(name, level) {
  const r = await fetch(`/api/positions?name=${encodeURIComponent(name)}&level=${level}`);
  if (!r.ok) throw new Error((await r.json()).error || r.statusText);
  const h = (k) => Number(r.headers.get(k));
  const data = new Float32Array(await r.arrayBuffer());
  return new Track(data, h('X-Motion-Nodes'), h('X-Motion-First-Frame'), h('X-Motion-Frame-Step'), level,
                   h('X-Motion-Stream-Bytes'));
}

function fmtBytes(n) { return n < 1024 ? `${n} B` : n < 1 << 20 ? `${(n / 1024).toFixed(1)} KiB` : `${(n / 1048576).toFixed(2)} MiB`; }

function showStatus() {
  const c = state.clip;
  if (!c) return;
  const b = state.bytes;
  const parts = [`${c.name}: playing ${state.playing}`];
  if (b.preview !== undefined) parts.push(`preview (level ${c.preview_level}) ${fmtBytes(b.preview)}`);
  if (b.full !== undefined) parts.push(`full (level 0) ${fmtBytes(b.full)}`);
  else parts.push('full clip loading');
  $('status').textContent = parts.join(' · ');
}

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
    img.loading = 'lazy';
    img.alt = `filmstrip of ${c.name}`;
    img.src = `/api/thumbnail?name=${encodeURIComponent(c.name)}&poses=6&width=320&height=64`;
    li.append(title, img, facts);
    li.addEventListener('click', () => openClip(c.name));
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

async function openClip(name) {
  const mine = ++request;
  const t0 = performance.now();
  state.playing = null;
  state.bytes = {};
  state.firstFrameMs = null;
  for (const li of $('clips').children) li.classList.toggle('selected', li.dataset.name === name);
  const clip = await getJson(`/api/clip?name=${encodeURIComponent(name)}`);
  if (mine !== request) return;
  state.clip = clip;
  const parents = clip.joints.map((j) => j.parent);
  const full = getTrack(name, 0);  // asked for at once, arrives later
  const preview = await getTrack(name, clip.preview_level);
  if (mine !== request) return;
  state.bytes.preview = preview.bytes;
  state.playing = clip.preview_level > 0 ? 'preview' : 'full';
  player.load(parents, preview);
  setupControls(clip);
  player.show(0);
  state.firstFrameMs = performance.now() - t0;
  showStatus();
  const track = await full;
  if (mine !== request) return;
  state.bytes.full = track.bytes;
  state.playing = 'full';
  state.fullMs = performance.now() - t0;
  player.refine(track);
  showStatus();
}

function setupControls(clip) {
  const tl = $('timeline');
  tl.max = clip.frames - 1;
  tl.value = 0;
  tl.disabled = false;
  $('play').disabled = false;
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
  showFrame(0);
}

function showFrame(f) {
  player.show(f);
  $('timeline').value = f;
  $('frame').textContent = `frame ${f} / ${state.clip.frames - 1}`;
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

// Shows the frame the test asks for and returns what is drawn.
state.showFrame = (f) => { showFrame(f); return player.drawnJoints(); };

function report(e) { $('status').textContent = `error: ${e.message}`; }
loadList().catch(report);
