// skuba-view's page: keeps the latest message of every stream key, draws them, drives the
// log player (docs/viewer.md). The state of the last drawn frame is in <pre id="state">.
import { View, drawField, drawRobot, drawRaw, drawBall, drawAi, drawDesignated, COLOURS } from './field.js';
import { renderReferee, renderEvents, renderFeedback, renderAi, renderStats } from './panels.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const canvas = $('field');
const ctx = canvas.getContext('2d');
const view = new View(canvas);
// The field comes from the server's hello (common/field_geometry.hpp), before anything is drawn.

let store = new Map(); // key -> {ch, type, utime, d}
let player = { mode: 'connecting', t: 0, duration: 0, playing: false, speed: 1, utime: 0 };
let stats = {};
let frames = 0;
let dragging = null;
let sliderBusy = false;
let ws = null;

// ---- connection ----------------------------------------------------------------------------
function connect() {
  const url = params.get('ws') || `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/stream`;
  ws = new WebSocket(url);
  ws.onmessage = (ev) => {
    let m;
    try { m = JSON.parse(ev.data); } catch { return; }
    if (m.type === 'hello') onHello(m);
    else if (m.type === 'frame') onFrame(m);
  };
  ws.onclose = () => { $('source').textContent = 'disconnected – reconnecting'; setTimeout(connect, 1000); };
}

export function send(cmd) { if (ws && ws.readyState === WebSocket.OPEN) ws.send(cmd); }

function onHello(m) {
  if (m.geometry) view.geometry = m.geometry;
  if (view.fitted) view.fit();
  player.mode = m.mode;
  player.duration = m.duration ?? 0;
  player.firstUtime = m.first_utime ?? 0;
  player.tracks = m.tracks ?? 'ground_truth'; // a log whose ground truth is thinned: vision
  $('source').textContent = `${m.mode}: ${String(m.source).split('/').pop()}`;
  $('source').title = m.source;
  $('log-controls').hidden = m.mode !== 'log';
  $('slider').max = String(player.duration);
  if (m.mode === 'log') {
    if (params.has('speed')) send(`speed ${Number(params.get('speed'))}`);
    if (params.has('t')) send(`seek ${Number(params.get('t'))}`);
    if (params.get('autoplay') === '1') send('play');
  }
}

function onFrame(m) {
  if (m.reset) store = new Map();
  for (const msg of m.msgs || []) store.set(msg.key, msg);
  player = { ...player, mode: m.mode, t: m.t, playing: m.playing, speed: m.speed, utime: m.utime,
             duration: m.duration ?? player.duration };
  stats = m.stats || {};
  draw();
}

// ---- what to draw from the store -------------------------------------------------------------
function byType(type) { return [...store.values()].filter((m) => m.type === type); }

function tracks() {
  // Ground truth when the log or bus has it, else vision merged over the cameras (mean of
  // the latest detection of each camera).
  const truth = store.get('SKUBA_GROUND_TRUTH');
  const hasVision = byType('vision_detection_t').length > 0;
  if (truth && truth.type === 'ground_truth_t' && (player.tracks !== 'vision' || !hasVision)) {
    const d = truth.d;
    return { source: 'ground_truth', robots: d.robots.map((r) => ({ ...r, team: r.team === 0 ? 'blue' : 'yellow' })),
             ball: d.ball };
  }
  const acc = new Map(), balls = [];
  for (const v of byType('vision_detection_t')) {
    for (const team of ['blue', 'yellow']) {
      for (const r of v.d[team] || []) {
        const k = `${team}${r.id}`, a = acc.get(k) || { team, id: r.id, x: 0, y: 0, c: 0, s: 0, n: 0 };
        a.x += r.x; a.y += r.y; a.c += Math.cos(r.theta); a.s += Math.sin(r.theta); a.n += 1; acc.set(k, a);
      }
    }
    for (const b of v.d.balls || []) balls.push(b);
  }
  const robots = [...acc.values()].map((a) => ({ team: a.team, id: a.id, x: a.x / a.n, y: a.y / a.n, theta: Math.atan2(a.s, a.c) }));
  let ball = null;
  if (balls.length) {
    const best = balls.reduce((p, q) => (q.confidence > p.confidence ? q : p));
    ball = { x: best.x, y: best.y, z: best.z };
  }
  if (!ball) { // the AI's estimate, if that is all there is
    const dbg = byType('ai_debug_t')[0];
    if (dbg) ball = { x: dbg.d.ball.x, y: dbg.d.ball.y, z: 0, vx: dbg.d.ball.vx, vy: dbg.d.ball.vy };
  }
  return { source: robots.length || ball ? 'vision' : 'none', robots, ball };
}

function resize() {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  if (view.fitted) view.fit();
}

function draw() {
  resize();
  const g = view.geometry;
  ctx.fillStyle = '#101418'; ctx.fillRect(0, 0, canvas.clientWidth, canvas.clientHeight);
  if (!g) return; // not connected yet
  drawField(ctx, view, g);
  const ref = store.get('SKUBA_REFEREE')?.d;
  if (ref && ref.has_designated_position) drawDesignated(ctx, view, ref.designated_x_mm / 1000, ref.designated_y_mm / 1000);
  if ($('show-raw').checked) for (const v of byType('vision_detection_t')) drawRaw(ctx, view, v.d, g);
  const tr = tracks();
  const positions = { blue: new Map(), yellow: new Map() };
  for (const r of tr.robots) positions[r.team].set(r.id, r);
  const dbgs = byType('ai_debug_t').map((m) => m.d);
  const roles = { blue: new Map(), yellow: new Map() };
  for (const d of dbgs) {
    const team = d.team === 0 ? 'blue' : 'yellow';
    if (!$(`show-ai-${team}`).checked) continue;
    drawAi(ctx, view, d, positions[team], team === 'blue' ? '#8fb3ff' : '#ffe680');
    for (const r of d.robots || []) roles[team].set(r.id, r.role);
  }
  const state = { frame: ++frames, t: player.t, utime: player.utime, mode: player.mode, playing: player.playing,
                  speed: player.speed, source: tr.source, robots: [], ball: null,
                  view: { scale: view.scale, cx: view.cx, cy: view.cy, width: canvas.clientWidth, height: canvas.clientHeight,
                          left: canvas.getBoundingClientRect().left, top: canvas.getBoundingClientRect().top } };
  const showTracks = $('show-tracks').checked;
  for (const r of tr.robots) {
    const [px, py] = showTracks ? drawRobot(ctx, view, r, r.team, g, { role: roles[r.team].get(r.id) }) : view.toPx(r.x, r.y);
    state.robots.push({ team: r.team, id: r.id, x: r.x, y: r.y, theta: r.theta, px, py });
  }
  if (tr.ball) {
    const [px, py] = drawBall(ctx, view, tr.ball, g);
    state.ball = { x: tr.ball.x, y: tr.ball.y, z: tr.ball.z ?? 0, vx: tr.ball.vx, vy: tr.ball.vy, px, py };
  }
  state.stats = stats;
  if (ref) {
    state.referee = { stage: ref.stage, command: ref.command, blue: ref.blue?.score, yellow: ref.yellow?.score };
  }
  // panels
  renderReferee($('referee').querySelector('.body'), ref);
  // Game events: every one on their channel up to now, and those the referee message lists
  // (since the game last ran), each once, newest first.
  const events = new Map();
  const eventKey = (e) => JSON.stringify([e.utime, e.type, e.by_team, e.by_bot]);
  for (const m of store.values()) if (m.ch === 'SKUBA_GAME_EVENT' && m.d) events.set(eventKey(m.d), m.d);
  for (const e of ref?.game_events || []) events.set(eventKey(e), e);
  const eventList = [...events.values()].sort((a, b) => (b.utime ?? 0) - (a.utime ?? 0));
  state.events = eventList.length;
  renderEvents($('events').querySelector('.body'), eventList, player.firstUtime || 0);
  // Decoded feedback; for robots without it (compact logs), the feedback frames' content.
  const feedback = new Map();
  for (const m of byType('radio_frame_t')) {
    if (m.d.feedback) feedback.set(`${m.d.team}/${m.d.id}`, { team: m.d.team, id: m.d.id, ...m.d.feedback });
  }
  for (const m of byType('robot_feedback_t')) feedback.set(`${m.d.team}/${m.d.id}`, m.d);
  renderFeedback($('feedback').querySelector('.body'), [...feedback.values()]);
  renderAi($('ai').querySelector('.body'), dbgs);
  renderStats($('stats').querySelector('.body'), stats, tr.source);
  // controls
  $('clock').textContent = `${player.t.toFixed(3)} s${player.duration ? ` / ${player.duration.toFixed(1)} s` : ''}`;
  $('play').innerHTML = player.playing ? '&#x2016;' : '&#x25B6;';
  if (!sliderBusy) $('slider').value = String(player.t);
  const sp = $('speed'); if (Number(sp.value) !== player.speed) sp.value = String(player.speed);
  $('state').textContent = JSON.stringify(state);
}

// ---- controls ----------------------------------------------------------------------------------
$('play').onclick = () => send(player.playing ? 'pause' : 'play');
$('step-back').onclick = () => send('step -1');
$('step-fwd').onclick = () => send('step 1');
$('speed').onchange = (e) => send(`speed ${e.target.value}`);
const slider = $('slider');
slider.addEventListener('input', () => { sliderBusy = true; send(`seek ${slider.value}`); });
slider.addEventListener('change', () => { sliderBusy = false; send(`seek ${slider.value}`); });
$('fit').onclick = () => { view.fit(); draw(); };
// A clicked button gives the focus back, so that space does not press it again.
for (const b of document.querySelectorAll('button')) b.addEventListener('click', () => b.blur());
for (const id of ['show-tracks', 'show-raw', 'show-ai-blue', 'show-ai-yellow']) $(id).onchange = () => draw();
window.addEventListener('keydown', (e) => {
  // the slider and the speed menu keep their own keys
  if ((e.target.tagName === 'INPUT' && e.target.type !== 'checkbox') || e.target.tagName === 'SELECT') return;
  if (e.key === ' ') { send(player.playing ? 'pause' : 'play'); e.preventDefault(); }
  else if (e.key === '.' || e.key === 'ArrowRight') send('step 1');
  else if (e.key === ',' || e.key === 'ArrowLeft') send('step -1');
  else if (e.key === 'f') { view.fit(); draw(); }
});
canvas.addEventListener('wheel', (e) => {
  const r = canvas.getBoundingClientRect();
  view.zoomAt(e.clientX - r.left, e.clientY - r.top, Math.exp(-e.deltaY * 0.0015));
  draw(); e.preventDefault();
}, { passive: false });
canvas.addEventListener('mousedown', (e) => { dragging = [e.clientX, e.clientY]; canvas.style.cursor = 'grabbing'; });
window.addEventListener('mouseup', () => { dragging = null; canvas.style.cursor = 'grab'; });
window.addEventListener('mousemove', (e) => {
  if (!dragging) return;
  view.panBy(e.clientX - dragging[0], e.clientY - dragging[1]); dragging = [e.clientX, e.clientY]; draw();
});
canvas.addEventListener('dblclick', () => { view.fit(); draw(); });
window.addEventListener('resize', () => draw());

// For tests and the console: window.skubaView.send('seek 2.5'), .state()
window.skubaView = { send, state: () => JSON.parse($('state').textContent), colours: COLOURS };
draw();
connect();
