// The simulation panel: a run on the socket (frames drawn as they come, plots, the run's
// metrics at its end), pause / step / stop / speed, the follow-robot view, and the run
// recorded again on the server as MCAP.
import { postJson, request } from './api.js';
import { robotOptions } from './chassis.js';
import { PlanPanel } from './plan_panel.js';
import { $, fmt, download } from './page.js';

const speedOf = (text) => Math.min(50, Math.max(0.01, Number(text) || 1));

export class SimPanel {
  constructor(page) { this.page = page; }

  start() {
    const { app, view, ui, plots } = this.page;
    if (!ui.enabled('btn-sim', this.page.controlContext())) return;
    app.frames = []; plots.clear(); view.clearSearch();
    Object.assign(view.scene, { trail: [], chosen: null, candidates: null, robot: null, compare: null, agentStates: null,
      agentTrails: new Map(), safety: null });
    $('run-metrics').tBodies[0].innerHTML = '';
    const mode = $('sim-mode').value;
    // Kept for Export run (MCAP), which simulates the same inputs again on the server.
    app.lastRun = { map: app.map.id, start: app.start, goal: app.goal,
      obstacles: { static: app.statics, moving: app.moving, agents: app.agents },
      options: { mode, predict: mode === 'improved', robot: robotOptions() } };
    app.job = this.page.send({ type: 'simulate', ...app.lastRun, speed: speedOf($('sim-speed').value), candidates: view.layers.candidates });
    if (app.job) { app.run = { statics: app.statics.slice(), moving: app.moving.slice(), agents: app.agents.slice() }; ui.fire('run'); }
  }

  // The run's messages on the socket; true when it was one.
  onMessage(msg) {
    const { app, view, ui } = this.page;
    const obstacles = (o) => { if (app.run && o) { app.run.statics = o.static; app.run.moving = o.moving; app.run.agents = o.agents || []; } };
    switch (msg.type) {
      case 'simulation':
        view.scene.smoothed = msg.path; view.scene.raw = null;
        PlanPanel.showRunRoute(msg.path);
        if (app.run) app.run.robot = msg.robot;
        obstacles(msg.obstacles);
        this.page.scene();
        return true;
      case 'frame': this.onFrame(msg); return true;
      case 'path': view.scene.smoothed = msg.path; view.redraw(); return true;
      case 'obstacles': obstacles(msg.obstacles); this.page.scene(); return true;
      case 'ack':
        if (msg.command === 'pause' && ui.can('pause')) ui.fire('pause');
        if (msg.command === 'resume' && ui.can('resume')) ui.fire('resume');
        return true;
      case 'done':
        if (msg.job !== 'simulate') return false;
        this.end(msg);
        return true;
      default: return false;
    }
  }

  onFrame(f) {
    const { app, view, plots } = this.page;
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
    this.page.scene();
  }

  end(msg) {
    const { app, ui, plots, say } = this.page;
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
    ui.fire('run_ended');
    this.page.scene();
  }

  async exportMcap() {
    const { app, view, say } = this.page;
    if (!app.lastRun) return;
    say('Recording the run as MCAP on the server…', 'info');
    try {
      const out = await postJson('/api/v1/simulate', { ...app.lastRun, candidates: view.layers.candidates, record: 'mcap' });
      const file = await (await request(out.mcap)).blob();
      download(`drift-run-${out.run}.mcap`, file);
      say(`MCAP of the run: ${(file.size / 1e6).toFixed(1)} MB (${out.metrics.status})`, 'info');
    } catch (e) { say(`Cannot record the run: ${e.message}`); }
  }

  // The follow-robot view: the view re-centres on the robot as it drives (large maps).
  toggleFollow() {
    const { view } = this.page;
    view.layers.follow = !view.layers.follow;
    $('zoom-follow').setAttribute('aria-pressed', String(view.layers.follow));
    $('zoom-follow').classList.toggle('on', view.layers.follow);
    if (view.layers.follow && view.scene.robot) { view.follow(view.scene.robot.x, view.scene.robot.y); view.redraw(); }
  }

  bind() {
    const { app, ui, send } = this.page;
    $('btn-sim').onclick = () => this.start();
    $('btn-pause').onclick = () => send({ type: ui.is('paused') ? 'resume' : 'pause' });
    $('btn-step').onclick = () => send({ type: 'step' });
    $('btn-stop').onclick = () => send({ type: 'cancel' });
    $('sim-speed').onchange = () => { if (app.run) send({ type: 'set_speed', speed: speedOf($('sim-speed').value) }); };
    $('zoom-follow').onclick = () => this.toggleFollow();
    $('btn-export-mcap').onclick = () => this.exportMcap();
  }
}
