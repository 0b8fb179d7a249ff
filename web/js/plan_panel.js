// The planning panel: the options, a plan on the socket (its search animated, then the
// smoothing replayed), the path metrics, and the classic-versus-improved comparison over REST.
import { postJson } from './api.js';
import { robotOptions } from './chassis.js';
import { $, fmt } from './page.js';

export class PlanPanel {
  constructor(page) { this.page = page; }

  options() {
    const smooth = $('opt-smooth').value;
    const lambda = Number($('opt-lambda').value);
    return {
      heuristic: $('opt-heuristic').value, corner_rule: $('opt-corner').checked, width_term: $('opt-width').value,
      search: $('opt-search').value,
      lambda: Number.isFinite(lambda) ? lambda : 2,
      smoothing: smooth === 'manual' ? { k: Number($('opt-k').value), s: Number($('opt-s').value) } : smooth,
    };
  }

  setOptions(p) {
    $('opt-heuristic').value = p.heuristic; $('opt-corner').checked = p.corner_rule; $('opt-width').value = p.width_term;
    $('opt-lambda').value = p.lambda; $('opt-smooth').value = typeof p.smoothing === 'object' ? 'manual' : p.smoothing;
    $('opt-search').value = p.search || 'auto';
  }

  // What planning needs of the chassis: its footprint and margin.
  static footprint() { const r = robotOptions(); return { footprint: r.footprint, margin: r.margin }; }

  clear() {
    const { app, view, player } = this.page;
    app.plan = null; app.tried = [];
    Object.assign(view.scene, { raw: null, smoothed: null, tried: null, compare: null, robot: null, trail: null, chosen: null, candidates: null, subGoal: null,
      agentStates: null, agentTrails: null, safety: null });
    player.reset(); view.clearSearch();
    $('search-count').textContent = 'opened 0 · closed 0';
    $('metrics').tBodies[0].innerHTML = '';
  }

  plan() {
    const { app, ui } = this.page;
    if (!ui.enabled('btn-plan', this.page.controlContext())) return;
    this.clear();
    app.job = this.page.send({ type: 'plan', map: app.map.id, start: app.start, goal: app.goal, options: this.options(), robot: PlanPanel.footprint() });
    if (app.job) ui.fire('plan');
  }

  // The plan's messages on the socket; true when it was one.
  onMessage(msg) {
    const { app, view, player, ui } = this.page;
    if (msg.type === 'plan_started') { view.clearSearch(); player.reset(); return true; }
    if (msg.type === 'smoothing') { if (msg.phase === 'candidate') app.tried.push(msg.points); return true; }
    if (msg.type === 'plan_result') { app.plan = msg.result; return true; }
    if (msg.type === 'done' && msg.job === 'plan') {
      if (msg.status !== 'found') { player.reset(); ui.fire('not_found'); return true; }
      ui.fire('found');
      player.end(() => this.playSmoothing(() => { if (app.plan) this.showResult(app.plan); }));
      return true;
    }
    return false;
  }

  showResult(r) {
    const { view } = this.page;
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

  // A run started without a plan on screen: the path metrics show the run's own route, and
  // stay through the run and after it.
  static showRunRoute(path) {
    if (!path || $('metrics').tBodies[0].rows.length) return;
    let length = 0;
    for (let i = 1; i < path.length; ++i) length += Math.hypot(path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1]);
    $('metrics').tBodies[0].innerHTML = `<tr data-key="length_m"><td>length (the run's route)</td><td>${fmt(length)} m</td></tr>`;
  }

  // The smoothing replayed after the search: the raw path, each tried curve, the result.
  playSmoothing(done) {
    const { app, view, player } = this.page;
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

  async compare() {
    const { app, view, say } = this.page;
    if (!app.start || !app.goal) return;
    const body = { map: app.map.id, start: app.start.slice(0, 2), goal: app.goal, robot: PlanPanel.footprint() };
    try {
      const [c, i] = await Promise.all([
        postJson('/api/v1/plan', { ...body, options: { heuristic: 'octile', corner_rule: false, width_term: 'off', lambda: 0, smoothing: 'off' } }),
        postJson('/api/v1/plan', { ...body, options: this.options() }),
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

  bind() {
    const { app, player } = this.page;
    $('btn-plan').onclick = () => this.plan();
    $('btn-compare').onclick = () => this.compare();
    $('btn-clear').onclick = () => {
      app.start = app.goal = null; app.statics = []; app.moving = []; app.agents = [];
      this.clear(); $('comparison').tBodies[0].innerHTML = ''; this.page.tools.showRoute(); this.page.scene();
    };
    $('btn-anim-play').onclick = () => player.toggle();
    $('btn-anim-step').onclick = () => player.step();
    $('btn-anim-skip').onclick = () => player.skip();
    const speed = () => { player.cellsPerFrame = 2 ** Number($('anim-speed').value); $('anim-speed-text').textContent = player.cellsPerFrame; };
    $('anim-speed').oninput = speed; speed();
    $('opt-smooth').onchange = () => { $('manual-smooth').hidden = $('opt-smooth').value !== 'manual'; };
  }
}
