// The operator's page, wired: the map view, the socket, the panels (one controller each) and
// the one UI state (ui_state.js) they all ask before they act. No logic of its own.
import { setTokenPrompt } from './api.js';
import { showShapeFields, robotOptions } from './chassis.js';
import { legend } from './colours.js';
import { FoxglovePanel } from './foxglove_panel.js';
import { bindKeys } from './keys.js';
import { MapPanel } from './map_panel.js';
import { MapView } from './map_view.js';
import { $, messageLine, newModel } from './page.js';
import { PlanPanel } from './plan_panel.js';
import { Plots } from './plots.js';
import { parseSearchBatch } from './protocol.js';
import { ScenarioPanel } from './scenario_panel.js';
import { SearchPlayer } from './search_player.js';
import { SimPanel } from './sim_panel.js';
import { DriftSocket } from './socket.js';
import { Tools } from './tools.js';
import { UiState } from './ui_state.js';
import { UploadPanel } from './upload_panel.js';

// What the panels share (each gets this object): the model, the view, the state, the socket.
const page = { app: newModel(), say: messageLine($('message')) };
page.controlContext = () => ({ route: !!(page.app.start && page.app.goal), socket: page.socket?.up, run: page.app.frames.length > 0 });
page.refresh = () => {
  const { ui } = page, ctx = page.controlContext();
  for (const id of UiState.controls()) { const el = $(id); if (el) el.disabled = !ui.enabled(id, ctx); }
  document.querySelectorAll('#demo-buttons button').forEach((b) => { b.disabled = !ui.enabled('demonstrations', ctx); });
  $('btn-pause').textContent = ui.is('paused') ? 'Resume' : 'Pause';
  $('state-label').textContent = ui.state.replace('_', ' ');
  document.body.dataset.state = ui.state;
};
page.ui = new UiState(page.refresh);
page.view = new MapView($('view'), {
  onPointer: (phase, w, e) => page.tools.pointer(phase, w, e),
  onCursor: (w) => { $('cursor').textContent = `x ${w[0].toFixed(2)} m  y ${w[1].toFixed(2)} m`; },
});
page.player = new SearchPlayer(page.view, (o, c) => { $('search-count').textContent = `opened ${o} · closed ${c}`; });
page.plots = new Plots($('plots'));
// The scene: what is edited, or during a run what the server says is there.
page.scene = () => {
  const { app, view } = page, s = view.scene, from = app.run ?? app;
  Object.assign(s, { start: app.start, goal: app.goal, statics: from.statics, moving: from.moving, agents: from.agents });
  s.footprint = app.run?.robot?.footprint ?? robotOptions().footprint;
  view.redraw();
};
page.send = (msg) => {
  msg.ref = String(++page.app.ref);
  if (!page.socket.send(msg)) { page.say('Not connected to the server; reconnecting…'); return null; }
  return msg.ref;
};
Object.assign(page, {
  maps: new MapPanel(page), tools: new Tools(page), plan: new PlanPanel(page), sim: new SimPanel(page),
  uploads: new UploadPanel(page), scenarios: new ScenarioPanel(page), foxglove: new FoxglovePanel(page),
});

// The socket: each message to the panel it belongs to.
const onMessage = (msg) => {
  if (msg.type === 'hello') page.foxglove.show(msg);
  else if (msg.type === 'error') page.say(`${msg.error.code}: ${msg.error.message}`);
  else page.plan.onMessage(msg) || page.sim.onMessage(msg);
};
const onBinary = (buf) => { const b = parseSearchBatch(buf); if (b) page.player.push(b); };
const onStatus = (s) => {
  const el = $('conn-status');
  el.className = 'conn ' + (s === 'up' ? 'up' : s === 'connecting' ? '' : 'down');
  el.textContent = { up: 'connected', connecting: 'connecting…', lost: 'connection lost — reconnecting', down: 'server unreachable — retrying' }[s];
  if (s === 'lost') {
    page.say('The connection to the server dropped; reconnecting…');
    if (page.ui.is('simulating', 'paused')) page.app.run = null;
    if (page.ui.can('socket_lost')) page.ui.fire('socket_lost');
  }
  if (s === 'up' && page.everUp) page.say('Reconnected to the server', 'info');
  if (s === 'up') page.everUp = true;
  page.refresh();
};
page.socket = new DriftSocket({ onMessage, onBinary, onStatus });

// The controls.
$('legend').innerHTML = legend.map(([c, t]) => `<div><span style="background:${c}"></span>${t}</div>`).join('');
for (const panel of [page.maps, page.plan, page.sim, page.uploads, page.scenarios, page.foxglove]) panel.bind();
$('robot-shape').onchange = () => { showShapeFields(); page.scene(); };
document.querySelectorAll('#chassis input').forEach((el) => { el.onchange = () => page.scene(); });
$('zoom-in').onclick = () => page.view.zoom(1.25);
$('zoom-out').onclick = () => page.view.zoom(0.8);
$('zoom-fit').onclick = () => page.view.fit();
bindKeys(page);
setTokenPrompt(() => new Promise((resolve) => {
  const d = $('token-dialog');
  d.onclose = () => resolve($('token-input').value);
  d.showModal();
}));
page.refresh();
page.maps.load().catch((e) => page.say(`Cannot load the maps: ${e.message}`));

// For the browser tests and the console: the view (world <-> page coordinates) and state.
window.drift = { app: page.app, view: page.view, ui: page.ui, player: page.player, socket: page.socket };
