// The operator's page: wires the map view, the socket, the REST calls and the panels
// together through one UI state (ui_state.js).
import { showImportReport } from './import_report.js';
import { getJson, postJson, getBytes, request, upload, setTokenPrompt, currentToken } from './api.js';
import { DriftSocket } from './socket.js';
import { MapView } from './map_view.js';
import { SearchPlayer } from './search_player.js';
import { parseSearchBatch, parseGridLayer } from './protocol.js';
import { TileLayer, TILED_FROM_CELLS } from './map_tiles.js';
import { Plots } from './plots.js';
import { UiState, States } from './ui_state.js';
import { validScenario } from './scenarios.js';
import { legend } from './colours.js';
import { robotOptions, showShapeFields, checkFits, setRobotOptions } from './chassis.js';

const $ = (id) => document.getElementById(id);
const fmt = (v, d = 2) => (Number.isFinite(v) ? v.toFixed(d) : '—');

let socket = null;  // the DriftSocket, made once the handlers exist
const app = {
  maps: [], map: null, start: null, goal: null, statics: [], moving: [], agents: [], nextId: 1,
  plan: null, tried: [], frames: [], run: null, lastRun: null, widthCells: null, ref: 0, job: null,
};

// ---------- messages ----------
let messageTimer = null;
function say(text, kind = 'error') {
  const m = $('message');
  m.textContent = text;
  m.className = kind;
  m.hidden = false;
  clearTimeout(messageTimer);
  messageTimer = setTimeout(() => { m.hidden = true; }, kind === 'error' ? 8000 : 3000);
}

// ---------- state ----------
const ui = new UiState(() => refreshControls());
function refreshControls() {
  const ctx = { route: !!(app.start && app.goal), socket: socket?.up, run: app.frames.length > 0 };
  for (const id of UiState.controls()) { const el = $(id); if (el) el.disabled = !ui.enabled(id, ctx); }
  document.querySelectorAll('#demo-buttons button').forEach((b) => { b.disabled = !ui.is(States.Editing, States.Planned); });
  $('btn-pause').textContent = ui.is(States.Paused) ? 'Resume' : 'Pause';
  $('state-label').textContent = ui.state.replace('_', ' ');
  document.body.dataset.state = ui.state;
}

// ---------- view ----------
const view = new MapView($('view'), {
  onPointer: (phase, w, e) => tools[currentTool()]?.(phase, w, e) ?? false,
  onCursor: (w) => { $('cursor').textContent = `x ${w[0].toFixed(2)} m  y ${w[1].toFixed(2)} m`; },
});
const player = new SearchPlayer(view, (o, c) => { $('search-count').textContent = `opened ${o} · closed ${c}`; });
const plots = new Plots($('plots'));
$('legend').innerHTML = legend.map(([c, t]) => `<div><span style="background:${c}"></span>${t}</div>`).join('');

function scene() {
  const s = view.scene;
  s.start = app.start; s.goal = app.goal;
  s.footprint = app.run?.robot?.footprint ?? robotOptions().footprint;
  s.statics = app.run ? app.run.statics : app.statics;
  s.moving = app.run ? app.run.moving : app.moving;
  s.agents = app.run ? app.run.agents : app.agents;
  view.redraw();
}

// ---------- tools ----------
const currentTool = () => document.querySelector('input[name=tool]:checked').value;
let press = null;
const tools = {
  route(phase, w) {
    if (!app.map || !ui.is(States.Editing, States.Planned)) return false;
    if (phase === 'down') {
      if (!app.start || app.goal) { app.start = [w[0], w[1], 0]; app.goal = null; press = 'start'; clearPlan(); }
      else { app.goal = [w[0], w[1]]; press = 'goal'; }
      updateRouteText(); scene(); return true;
    }
    if (phase === 'move' && press === 'start') {
      const dx = w[0] - app.start[0], dy = w[1] - app.start[1];
      if (Math.hypot(dx, dy) > 0.3) app.start[2] = Math.atan2(dy, dx);
      updateRouteText(); scene();
    }
    if (phase === 'up') {
      // The server's clearance rule decides whether the robot may stand there.
      if (press === 'start') refuseUnfit('start', app.start.slice());
      if (press === 'goal') refuseUnfit('goal', app.goal.slice(0, 2));
      press = null;
    }
    return true;
  },
  static(phase, w) {
    if (!app.map || !ui.is(States.Editing, States.Planned, States.Simulating, States.Paused)) return false;
    if (phase === 'down') { press = { p0: w, p1: w }; }
    if (phase === 'move' && press) press.p1 = w;
    view.scene.draft = press && ((v) => {
      const [a, b] = [press.p0, press.p1];
      v.polyline([a, [b[0], a[1]], b, [a[0], b[1]], a], '#e0a060', 2, [4, 3]);
    });
    if (phase === 'up' && press) {
      const [a, b] = [press.p0, press.p1];
      press = null; view.scene.draft = null;
      const big = Math.abs(a[0] - b[0]) > 0.3 && Math.abs(a[1] - b[1]) > 0.3;
      addObstacle('static', big ? { polygon: [a, [b[0], a[1]], b, [a[0], b[1]]] } : { circle: a, radius: 0.5 });
    }
    view.redraw();
    return true;
  },
  moving(phase, w) {
    if (!app.map || !ui.is(States.Editing, States.Planned, States.Simulating, States.Paused)) return false;
    if (phase === 'down') press = { p0: w, p1: w };
    if (phase === 'move' && press) press.p1 = w;
    view.scene.draft = press && ((v) => { v.circle(press.p0[0], press.p0[1], 0.35, null, '#ff9bff'); v.arrow(press.p0[0], press.p0[1], press.p1[0] - press.p0[0], press.p1[1] - press.p0[1], '#ff9bff'); });
    if (phase === 'up' && press) {
      let vx = (press.p1[0] - press.p0[0]) / 2, vy = (press.p1[1] - press.p0[1]) / 2;  // the arrow is 2 s of motion
      const sp = Math.hypot(vx, vy);
      if (sp > 3) { vx *= 3 / sp; vy *= 3 / sp; }
      addObstacle('moving', { position: press.p0, radius: 0.35, velocity: [vx, vy] });
      press = null; view.scene.draft = null;
    }
    view.redraw();
    return true;
  },
  waypoints(phase, w) {
    if (!app.map || !ui.is(States.Editing, States.Planned, States.Simulating, States.Paused)) return false;
    if (phase === 'down') { press = press?.pts ? press : { pts: [] }; press.pts.push(w); }
    if (phase === 'dbl' && press?.pts?.length >= 2) {
      const pts = press.pts.slice(0, -1).length >= 2 ? press.pts.slice(0, -1) : press.pts;  // a dbl-click adds one point twice
      addObstacle('moving', { position: pts[0], radius: 0.35, waypoints: pts.slice(1), speed: 0.8, loop: true });
      press = null;
    }
    view.scene.draft = press?.pts && ((v) => v.polyline(press.pts, '#ff9bff', 2, [4, 3]));
    view.redraw();
    return true;
  },
};

function addObstacle(kind, o) {
  if (app.run) {  // during a run: the server adds it and answers with the new list
    send({ type: 'add_obstacle', [kind]: o });
  } else {
    (kind === 'static' ? app.statics : app.moving).push({ id: app.nextId++, ...o });
    scene();
  }
}

// A start (at its heading) or goal (at any heading) where the footprint does not fit is
// taken back, with the reason.
async function refuseUnfit(which, pose) {
  const robot = robotOptions();
  try {
    const r = await checkFits(app.map.id, pose, robot);
    if (r.fits) return;
    const still = which === 'start' ? app.start && app.start[0] === pose[0] && app.start[1] === pose[1]
      : app.goal && app.goal[0] === pose[0] && app.goal[1] === pose[1];
    if (!still) return;
    if (which === 'start') { app.start = null; app.goal = null; } else app.goal = null;
    say(`The robot does not fit at that ${which}${which === 'start' ? ' facing that way' : ''}: it needs ${fmt(robot.margin)} m clear of the walls (it has ${fmt(r.gap_m)} m)`);
    updateRouteText(); scene();
  } catch (e) { say(`Could not check the ${which}: ${e.message}`); }
}

function updateRouteText() {
  $('start-text').textContent = app.start ? `start: ${fmt(app.start[0])}, ${fmt(app.start[1])} m, heading ${fmt(app.start[2] * 180 / Math.PI, 0)}°` : 'start: —';
  $('goal-text').textContent = app.goal ? `goal: ${fmt(app.goal[0])}, ${fmt(app.goal[1])} m` : 'goal: —';
  refreshControls();
}

// ---------- maps ----------
async function loadMaps(select) {
  const { maps } = await getJson('/api/v1/maps');
  app.maps = maps;
  $('map-select').innerHTML = maps.map((m) =>
    `<option value="${m.id}">${m.id} — ${fmt(m.size_m[0], 0)}×${fmt(m.size_m[1], 0)} m, ${m.resolution} m/cell${m.read_only ? '' : ' (uploaded)'}</option>`).join('');
  const want = select || new URLSearchParams(location.search).get('map') || (maps.find((m) => m.id === 'demo') ? 'demo' : maps[0]?.id);
  if (want) { $('map-select').value = want; await openMap(want); }
}

async function openMap(id) {
  const info = app.maps.find((m) => m.id === id);
  if (!info) return;
  const path = `/api/v1/maps/${encodeURIComponent(id)}`;
  const tiled = info.width * info.height > TILED_FROM_CELLS;
  const image = tiled ? null : await createImageBitmap(await (await request(`${path}/image`)).blob());
  app.map = info; app.widthCells = null;
  app.start = app.goal = null; app.statics = []; app.moving = []; app.agents = []; app.frames = []; clearPlan();
  $('comparison').tBodies[0].innerHTML = ''; $('run-metrics').tBodies[0].innerHTML = ''; plots.clear();
  if (tiled) {
    const load = async (z, x, y) => createImageBitmap(await (await request(`${path}/tiles/${z}/${x}/${y}.png`)).blob());
    view.setTiledMap(info, new TileLayer(info, load, () => view.redraw()));
  } else view.setMap(info, image);
  $('map-info').textContent = `${info.width}×${info.height} cells${tiled ? ' (drawn from tiles)' : ''}`;
  updateRouteText();
  if (view.layers.width) await showWidth();
  view.scene.graph = null;
  if (view.layers.graph) await showGraph().catch((e) => say(e.message));
  if (!ui.is(States.Editing)) ui.go(States.Editing);
  scene();
}

async function widthCells() {
  if (!app.widthCells) {
    const b = await getBytes(`/api/v1/maps/${encodeURIComponent(app.map.id)}/grid?format=width`);
    app.widthCells = parseGridLayer(b.buffer, 'DWID').cells;
  }
  return app.widthCells;
}
async function showWidth() {
  // A byte a cell: too much to fetch for a map drawn from tiles.
  if (view.tiles) { say(`The roadway width layer is drawn on maps up to ${TILED_FROM_CELLS / 1e6} M cells; this one has ${fmt(app.map.width * app.map.height / 1e6, 0)} M`); return; }
  view.setWidthLayer(await widthCells());
}
// The roadway graph of the open map, fetched once per map.
async function showGraph() {
  const id = app.map.id;
  const graph = await getJson(`/api/v1/maps/${encodeURIComponent(id)}/graph`);
  if (app.map?.id !== id) return;
  view.scene.graph = graph;
  say(`Roadway graph: ${graph.junctions} junctions, ${graph.dead_ends} dead ends, ${graph.edges} segments`, 'info');
  view.redraw();
}

// ---------- planning ----------
function planOptions() {
  const smooth = $('opt-smooth').value;
  const lambda = Number($('opt-lambda').value);
  return {
    heuristic: $('opt-heuristic').value, corner_rule: $('opt-corner').checked, width_term: $('opt-width').value,
    search: $('opt-search').value,
    lambda: Number.isFinite(lambda) ? lambda : 2,
    smoothing: smooth === 'manual' ? { k: Number($('opt-k').value), s: Number($('opt-s').value) } : smooth,
  };
}
// What planning needs of the chassis: its footprint and margin.
function robotFootprint() { const r = robotOptions(); return { footprint: r.footprint, margin: r.margin }; }
function clearPlan() {
  app.plan = null; app.tried = [];
  Object.assign(view.scene, { raw: null, smoothed: null, tried: null, compare: null, robot: null, trail: null, chosen: null, candidates: null, subGoal: null,
    agentStates: null, agentTrails: null, safety: null });
  player.reset(); view.clearSearch();
  $('search-count').textContent = 'opened 0 · closed 0';
  $('metrics').tBodies[0].innerHTML = '';
}
function send(msg) {
  msg.ref = String(++app.ref);
  if (!socket.send(msg)) { say('Not connected to the server; reconnecting…'); return null; }
  return msg.ref;
}
function plan() {
  if (!ui.enabled('btn-plan', { route: app.start && app.goal, socket: socket.up })) return;
  clearPlan();
  app.job = send({ type: 'plan', map: app.map.id, start: app.start, goal: app.goal, options: planOptions(), robot: robotFootprint() });
  if (app.job) ui.go(States.Planning);
}

function showPlanResult(r) {
  view.scene.raw = r.path;
  view.scene.smoothed = r.smoothed_path || null;
  view.scene.tried = null;
  const m = r.metrics, smoothed = !!r.smoothed_path;
  const rows = [
    ['length', 'length_m', `${fmt(smoothed ? r.smoothed_shape.length_m : r.length_m)} m`],
    ['raw A* length', 'raw_length_m', `${fmt(r.length_m)} m`],
    ['inflection points (cells)', 'inflection_points', m.inflection_points],
    ['sharp turns raw → smoothed', 'sharp_turns', `${r.shape.sharp_turns} → ${smoothed ? r.smoothed_shape.sharp_turns : '—'}`],
    ['min / mean clearance', 'clearance', `${fmt(m.min_clearance_m)} / ${fmt(m.mean_clearance_m)} m`],
    ['mean centre offset', 'mean_centre_offset_m', `${fmt(m.mean_centre_offset_m, 3)} m`],
    ['corner crossings', 'corner_crossings', m.corner_crossings],
    ['search nodes', 'opened', r.counters.opened],
    ['extended nodes', 'closed', r.counters.closed],
    ['search time', 'time_ms', `${fmt(r.counters.time_ms, 1)} ms`],
  ];
  if (r.smoothing) rows.push(['smoothing', 'smoothing', `${r.smoothing.branch}, k ${r.smoothing.degree}, s ${fmt(r.smoothing.s)}`]);
  if (r.start_manoeuvre) rows.push(['start manoeuvre', 'start_manoeuvre', `${r.start_manoeuvre.kind.replace(/_/g, ' ')} (${fmt(r.start_manoeuvre.turn_rad * 180 / Math.PI, 0)}°)`]);
  $('metrics').tBodies[0].innerHTML = rows.map(([l, k, v]) => `<tr data-key="${k}"><td>${l}</td><td>${v}</td></tr>`).join('');
  view.redraw();
}

// A run started without a plan on screen: the path metrics show the run's own route, and stay
// through the run and after it.
function showRunRoute(path) {
  if (!path || $('metrics').tBodies[0].rows.length) return;
  let length = 0;
  for (let i = 1; i < path.length; ++i) length += Math.hypot(path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1]);
  $('metrics').tBodies[0].innerHTML = `<tr data-key="length_m"><td>length (the run's route)</td><td>${fmt(length)} m</td></tr>`;
}

// The smoothing replayed after the search: the raw path, each tried curve, the result.
function playSmoothing(done) {
  const steps = app.tried.slice();
  view.scene.raw = app.plan?.path;
  const next = () => {
    if (!steps.length || player.skipAll) { done(); return; }
    view.scene.tried = [steps.shift()];
    view.redraw();
    setTimeout(next, 250);
  };
  next();
}

async function compare() {
  if (!app.start || !app.goal) return;
  const body = { map: app.map.id, start: app.start.slice(0, 2), goal: app.goal, robot: robotFootprint() };
  try {
    const [c, i] = await Promise.all([
      postJson('/api/v1/plan', { ...body, options: { heuristic: 'octile', corner_rule: false, width_term: 'off', lambda: 0, smoothing: 'off' } }),
      postJson('/api/v1/plan', { ...body, options: planOptions() }),
    ]);
    view.scene.compare = { classic: c.path, improved: i.smoothed_path || i.path };
    const len = (r) => (r.smoothed_path ? r.smoothed_shape.length_m : r.length_m);
    const turns = (r) => (r.smoothed_path ? r.smoothed_shape.sharp_turns : r.shape.sharp_turns);
    const rows = [
      ['length [m]', fmt(len(c)), fmt(len(i))],
      ['inflection points', c.metrics.inflection_points, i.metrics.inflection_points],
      ['sharp turns', turns(c), turns(i)],
      ['min clearance [m]', fmt(c.metrics.min_clearance_m), fmt(i.metrics.min_clearance_m)],
      ['mean centre offset [m]', fmt(c.metrics.mean_centre_offset_m, 3), fmt(i.metrics.mean_centre_offset_m, 3)],
      ['corner crossings', c.metrics.corner_crossings, i.metrics.corner_crossings],
      ['search nodes', c.counters.opened, i.counters.opened],
      ['extended nodes', c.counters.closed, i.counters.closed],
      ['time [ms]', fmt(c.counters.time_ms, 1), fmt(i.counters.time_ms, 1)],
    ];
    $('comparison').tBodies[0].innerHTML = rows.map((r) => `<tr>${r.map((v) => `<td>${v}</td>`).join('')}</tr>`).join('');
    view.redraw();
  } catch (e) { say(`Comparison failed: ${e.message}`); }
}

// ---------- simulation ----------
function simulate() {
  if (!ui.enabled('btn-sim', { route: app.start && app.goal, socket: socket.up })) return;
  const speed = Math.min(50, Math.max(0.01, Number($('sim-speed').value) || 1));
  app.frames = []; plots.clear(); view.clearSearch();
  Object.assign(view.scene, { trail: [], chosen: null, candidates: null, robot: null, compare: null, agentStates: null,
    agentTrails: new Map(), safety: null });
  $('run-metrics').tBodies[0].innerHTML = '';
  const mode = $('sim-mode').value;
  // Kept for Export run (MCAP), which simulates the same inputs again on the server.
  app.lastRun = { map: app.map.id, start: app.start, goal: app.goal,
    obstacles: { static: app.statics, moving: app.moving, agents: app.agents },
    options: { mode, predict: mode === 'improved', robot: robotOptions() } };
  app.job = send({ type: 'simulate', ...app.lastRun, speed, candidates: view.layers.candidates });
  if (app.job) { app.run = { statics: app.statics.slice(), moving: app.moving.slice(), agents: app.agents.slice() }; ui.go(States.Simulating); }
}
function onFrame(f) {
  app.frames.push(f);
  const s = view.scene;
  s.robot = f.pose;
  s.trail.push([f.pose.x, f.pose.y]);
  s.chosen = f.chosen?.points;
  s.candidates = f.candidates ? f.candidates.filter((_, i) => i % Math.ceil(f.candidates.length / 60) === 0).map((c) => c.points) : null;
  s.subGoal = f.sub_goal;
  s.safety = f.safety; s.speed = Math.abs(f.v);
  s.agentStates = f.agents || [];
  for (const a of s.agentStates) {
    if (!s.agentTrails.has(a.id)) s.agentTrails.set(a.id, { kind: a.kind, points: [] });
    s.agentTrails.get(a.id).points.push([a.x, a.y]);
  }
  if (view.layers.follow) view.follow(f.pose.x, f.pose.y);
  if (app.run && f.moving) app.run.moving = f.moving;
  plots.add(f);
  if (app.frames.length % 3 === 0) plots.draw();
  scene();
}
function endRun(msg) {
  const m = msg.metrics || {};
  plots.draw();
  $('run-metrics').tBodies[0].innerHTML = [
    ['status', msg.status], ['time to goal', m.time_to_goal_s ? `${fmt(m.time_to_goal_s, 1)} s` : '—'],
    ['distance driven', `${fmt(m.distance_m, 1)} m`], ['least gap to obstacles', `${fmt(m.min_obstacle_distance_m)} m`],
    ['mean / max deviation', `${fmt(m.mean_deviation_m, 3)} / ${fmt(m.max_deviation_m)} m`],
    ['w std / variation', `${fmt(m.w_std, 3)} / ${fmt(m.w_variation)}`], ['replans', m.replans ?? '—'],
    ['contacts at fault / not', m.collisions ? `${m.collisions.at_fault} / ${m.collisions.not_at_fault}` : '—'],
    ['waited for movers', `${fmt(m.waited_s, 1)} s`],
  ].map(([k, v]) => `<tr data-key="${k}"><td>${k}</td><td>${v}</td></tr>`).join('');
  app.run = null;
  say(`Simulation ${msg.status}`, msg.status === 'reached' ? 'info' : 'error');
  ui.go(States.Planned);
  scene();
}

// ---------- socket ----------
function onMessage(msg) {
  switch (msg.type) {
    case 'hello': showFoxglove(msg); break;
    case 'plan_started': view.clearSearch(); player.reset(); break;
    case 'smoothing':
      if (msg.phase === 'candidate') app.tried.push(msg.points);
      break;
    case 'plan_result': app.plan = msg.result; break;
    case 'simulation':
      view.scene.smoothed = msg.path; view.scene.raw = null;
      showRunRoute(msg.path);
      if (app.run) app.run.robot = msg.robot;
      if (msg.obstacles && app.run) {
        app.run.statics = msg.obstacles.static; app.run.moving = msg.obstacles.moving; app.run.agents = msg.obstacles.agents || [];
      }
      scene();
      break;
    case 'frame': onFrame(msg); break;
    case 'path': view.scene.smoothed = msg.path; view.redraw(); break;
    case 'obstacles':
      if (app.run) { app.run.statics = msg.obstacles.static; app.run.moving = msg.obstacles.moving; app.run.agents = msg.obstacles.agents || []; }
      scene();
      break;
    case 'ack':
      if (msg.command === 'pause' && ui.is(States.Simulating)) ui.go(States.Paused);
      if (msg.command === 'resume' && ui.is(States.Paused)) ui.go(States.Simulating);
      break;
    case 'error':
      say(`${msg.error.code}: ${msg.error.message}`);
      break;
    case 'done':
      if (msg.job === 'plan') {
        if (msg.status !== 'found') { player.reset(); ui.go(States.Editing); break; }
        ui.go(States.Planned);
        player.end(() => playSmoothing(() => { if (app.plan) showPlanResult(app.plan); }));
      } else if (msg.job === 'simulate') endRun(msg);
      break;
    default: break;
  }
}
function onBinary(buf) { const b = parseSearchBatch(buf); if (b) player.push(b); }
function onStatus(s) {
  const el = $('conn-status');
  el.className = 'conn ' + (s === 'up' ? 'up' : s === 'connecting' ? '' : 'down');
  el.textContent = { up: 'connected', connecting: 'connecting…', lost: 'connection lost — reconnecting', down: 'server unreachable — retrying' }[s];
  if (s === 'lost') {
    say('The connection to the server dropped; reconnecting…');
    if (ui.is(States.Planning)) ui.go(States.Editing);
    if (ui.is(States.Simulating, States.Paused)) { app.run = null; ui.go(States.Planned); }
  }
  if (s === 'up' && socket?.everUp) say('Reconnected to the server', 'info');
  if (s === 'up' && socket) socket.everUp = true;
  refreshControls();
}
socket = new DriftSocket({ onMessage, onBinary, onStatus });

// ---------- uploads ----------
async function uploadFiles(files) {
  const list = [...files];
  const ext = (f) => f.name.split('.').pop().toLowerCase();
  const cloud = list.find((f) => ['pcd', 'ply'].includes(ext(f)));
  const yaml = list.find((f) => ['yaml', 'yml'].includes(ext(f)));
  const image = list.find((f) => ['png', 'pgm'].includes(ext(f)));
  const file = cloud || image;
  if (!file) { say('Choose a point cloud (.pcd, .ply) or a ROS map (.yaml with its .png/.pgm)'); return; }
  const name = file.name.replace(/\.[^.]*$/, '').replace(/[^A-Za-z0-9_-]/g, '_').slice(0, 64) || 'upload';
  let path = `/api/v1/maps?name=${encodeURIComponent(name)}&format=${cloud ? ext(cloud) : ext(image)}`;
  if (!cloud) {
    if (!yaml) { say('A ROS map needs its .yaml: choose both files together'); return; }
    path += `&yaml=${encodeURIComponent(await yaml.text())}`;
  }
  const back = ui.state;
  ui.go(States.Uploading);
  $('upload-status').hidden = false;
  const progress = (f, text) => { $('upload-progress').value = f; $('upload-text').textContent = text; };
  try {
    progress(0, 'sending 0 %');
    const res = await upload(path, file, (f) => progress(f, `sending ${Math.round(f * 100)} %`));
    showImportReport(null);
    if (res.job) {
      for (;;) {
        const j = await getJson(`/api/v1/jobs/${res.job.id}`);
        progress(j.progress, `import: ${j.stage} ${Math.round(j.progress * 100)} %`);
        if (j.state === 'done') { showImportReport(j.result?.report); break; }
        if (j.state === 'failed' || j.state === 'cancelled') throw new Error(j.error?.message || `import ${j.state}`);
        await new Promise((r) => setTimeout(r, 250));
      }
    }
    progress(1, 'done 100 %');
    setTimeout(() => { if (!ui.is(States.Uploading)) $('upload-status').hidden = true; }, 4000);
    ui.go(States.Editing);
    await loadMaps(name);
    say(`Map '${name}' uploaded`, 'info');
  } catch (e) {
    progress(0, 'rejected');
    setTimeout(() => { if (!ui.is(States.Uploading)) $('upload-status').hidden = true; }, 8000);
    say(`Upload rejected: ${e.message}`);
    ui.go(back === States.NoMap ? States.NoMap : States.Editing);
  }
}

// ---------- Foxglove ----------
// The Foxglove WebSocket of this server, and the topics of this page's session on it.
function showFoxglove(hello) {
  if (!hello.foxglove) return;
  const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
  const t = currentToken();
  $('foxglove-url').value = `${proto}//${location.host}${hello.foxglove.path}${t ? '?token=' + encodeURIComponent(t) : ''}`;
  $('foxglove-topics').textContent = hello.foxglove.topics;
}
async function copyFoxgloveUrl() {
  const url = $('foxglove-url').value;
  try {
    await navigator.clipboard.writeText(url);
    say('Foxglove URL copied', 'info');
  } catch {
    $('foxglove-url').select();  // no clipboard (plain http beyond localhost): select it for Ctrl+C
    say('Select and copy the URL (the browser gives this page no clipboard)', 'info');
  }
}
async function exportMcap() {
  if (!app.lastRun) return;
  say('Recording the run as MCAP on the server…', 'info');
  try {
    const out = await postJson('/api/v1/simulate', { ...app.lastRun, candidates: view.layers.candidates, record: 'mcap' });
    const file = await (await request(out.mcap)).blob();
    download(`drift-run-${out.run}.mcap`, file);
    say(`MCAP of the run: ${(file.size / 1e6).toFixed(1)} MB (${out.metrics.status})`, 'info');
  } catch (e) { say(`Cannot record the run: ${e.message}`); }
}

// ---------- scenario files and exports ----------
function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob); a.download = name; a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
function scenarioJson() {
  return { version: 1, map: app.map.id, start: app.start, goal: app.goal, obstacles: { static: app.statics, moving: app.moving, agents: app.agents },
    options: { plan: planOptions(), dwa: $('sim-mode').value, speed: Number($('sim-speed').value), robot: robotOptions() } };
}
async function loadScenario(s) {
  const bad = validScenario(s);
  if (bad) { say(`Cannot load the scenario: ${bad}`); return; }
  if (!app.maps.find((m) => m.id === s.map)) { say(`Cannot load the scenario: no map '${s.map}' on this server`); return; }
  $('map-select').value = s.map;
  await openMap(s.map);
  app.start = s.start || null; app.goal = s.goal || null;
  app.statics = (s.obstacles?.static || []).map((o) => ({ id: app.nextId++, ...o }));
  app.moving = (s.obstacles?.moving || []).map((o) => ({ id: app.nextId++, ...o }));
  app.agents = (s.obstacles?.agents || []).map((o) => ({ id: app.nextId++, ...o }));
  const p = s.options?.plan;
  if (p) {
    $('opt-heuristic').value = p.heuristic; $('opt-corner').checked = p.corner_rule; $('opt-width').value = p.width_term;
    $('opt-lambda').value = p.lambda; $('opt-smooth').value = typeof p.smoothing === 'object' ? 'manual' : p.smoothing;
    $('opt-search').value = p.search || 'auto';
  }
  if (s.options?.dwa) $('sim-mode').value = s.options.dwa;
  if (s.options?.speed) $('sim-speed').value = s.options.speed;
  setRobotOptions(s.options?.robot);
  updateRouteText(); scene();
}

async function runDemo(kind) {
  if (!app.start || !app.goal) {
    if (app.map.id !== 'demo') { say('Set a start and a goal first: the demonstration is placed on that route'); return; }
    app.start = [4, 11.5, 0]; app.goal = [76, 31.5]; updateRouteText();
  }
  try {
    // The server places it on the route (the engine's scenario generator: agents on the roadways).
    const placed = await postJson('/api/v1/demonstration', { map: app.map.id, start: app.start, goal: app.goal, kind, robot: robotFootprint() });
    const o = placed.obstacles;
    app.statics = o.static.map((x) => ({ ...x, id: app.nextId++ }));
    app.moving = o.moving.map((x) => ({ ...x, id: app.nextId++ }));
    app.agents = o.agents.map((x) => ({ ...x, id: app.nextId++ }));
    clearPlan(); view.scene.smoothed = placed.route; scene();
    say(`Demonstration loaded: press Run`, 'info');
  } catch (e) { say(`Cannot place the demonstration: ${e.message}`); }
}

// The follow-robot view: the view re-centres on the robot as it drives (large maps).
function toggleFollow() {
  view.layers.follow = !view.layers.follow;
  $('zoom-follow').setAttribute('aria-pressed', String(view.layers.follow));
  $('zoom-follow').classList.toggle('on', view.layers.follow);
  if (view.layers.follow && view.scene.robot) { view.follow(view.scene.robot.x, view.scene.robot.y); view.redraw(); }
}

// ---------- controls ----------
function bind() {
  $('map-select').onchange = (e) => openMap(e.target.value).catch((err) => say(err.message));
  $('upload-input').onchange = (e) => { uploadFiles(e.target.files); e.target.value = ''; };
  $('btn-plan').onclick = plan;
  $('btn-compare').onclick = compare;
  $('btn-clear').onclick = () => { app.start = app.goal = null; app.statics = []; app.moving = []; app.agents = []; clearPlan(); $('comparison').tBodies[0].innerHTML = ''; updateRouteText(); scene(); };
  $('btn-anim-play').onclick = () => player.toggle();
  $('btn-anim-step').onclick = () => player.step();
  $('btn-anim-skip').onclick = () => player.skip();
  const speed = () => { player.cellsPerFrame = 2 ** Number($('anim-speed').value); $('anim-speed-text').textContent = player.cellsPerFrame; };
  $('anim-speed').oninput = speed; speed();
  $('opt-smooth').onchange = () => { $('manual-smooth').hidden = $('opt-smooth').value !== 'manual'; };
  $('robot-shape').onchange = () => { showShapeFields(); scene(); };
  document.querySelectorAll('#chassis input').forEach((el) => { el.onchange = () => scene(); });
  $('btn-sim').onclick = simulate;
  $('btn-pause').onclick = () => send({ type: ui.is(States.Paused) ? 'resume' : 'pause' });
  $('btn-step').onclick = () => send({ type: 'step' });
  $('btn-stop').onclick = () => send({ type: 'cancel' });
  $('sim-speed').onchange = () => { if (app.run) send({ type: 'set_speed', speed: Math.min(50, Math.max(0.01, Number($('sim-speed').value) || 1)) }); };
  $('zoom-in').onclick = () => view.zoom(1.25);
  $('zoom-out').onclick = () => view.zoom(0.8);
  $('zoom-fit').onclick = () => view.fit();
  $('zoom-follow').onclick = toggleFollow;
  document.querySelectorAll('#layers input').forEach((el) => {
    el.checked = view.layers[el.dataset.layer];
    el.onchange = async () => {
      view.layers[el.dataset.layer] = el.checked;
      if (el.dataset.layer === 'width' && el.checked && app.map) await showWidth().catch((e) => say(e.message));
      if (el.dataset.layer === 'graph' && el.checked && app.map && !view.scene.graph) await showGraph().catch((e) => say(e.message));
      view.redraw();
    };
  });
  document.querySelectorAll('#demo-buttons button').forEach((b) => { b.onclick = () => runDemo(b.dataset.demo); });
  $('btn-save').onclick = () => download(`drift-scenario-${app.map.id}.json`, new Blob([JSON.stringify(scenarioJson(), null, 1)], { type: 'application/json' }));
  $('load-input').onchange = async (e) => {
    const f = e.target.files[0]; e.target.value = '';
    if (!f) return;
    let s;
    try { s = JSON.parse(await f.text()); } catch { say('Cannot load the scenario: the file is not JSON'); return; }
    loadScenario(s);
  };
  $('btn-export').onclick = () => download('drift-run.json', new Blob([JSON.stringify({ scenario: scenarioJson(), frames: app.frames })], { type: 'application/json' }));
  $('btn-export-mcap').onclick = exportMcap;
  $('btn-foxglove-copy').onclick = copyFoxgloveUrl;
  $('btn-png').onclick = () => $('view').toBlob((b) => download('drift-view.png', b));
  document.addEventListener('keydown', (e) => {
    if (e.target.matches('input[type=number], input[type=password], select')) return;
    const k = e.key;
    const click = (id) => { if (!$(id).disabled) $(id).click(); };
    if (k === 'p' || k === 'P') click('btn-plan');
    else if (k === 'c' || k === 'C') click('btn-compare');
    else if (k === 'r' || k === 'R') click('btn-sim');
    else if (k === ' ') { e.preventDefault(); click('btn-pause'); }
    else if (k === 'n' || k === 'N') click('btn-step');
    else if (k === 'Escape') click('btn-stop');
    else if (k === 'e' || k === 'E') click('btn-anim-skip');
    else if (k === 'a' || k === 'A') click('btn-anim-play');
    else if (k === 'f' || k === 'F') view.fit();
    else if (k === 'l' || k === 'L') toggleFollow();
    else if (k === '+' || k === '=') view.zoom(1.25);
    else if (k === '-') view.zoom(0.8);
  });
}

setTokenPrompt(() => new Promise((resolve) => {
  const d = $('token-dialog');
  d.onclose = () => resolve($('token-input').value);
  d.showModal();
}));
bind();
refreshControls();
loadMaps().catch((e) => say(`Cannot load the maps: ${e.message}`));

// For the browser tests and the console: the view (world <-> page coordinates) and state.
window.drift = { app, view, ui, player, socket };
