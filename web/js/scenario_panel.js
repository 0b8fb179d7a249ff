// Scenarios: save and load the whole set-up as a file, the trainers' demonstrations placed
// on the route by the server, and the exports (the run's frames, the view as PNG).
import { postJson } from './api.js';
import { robotOptions, setRobotOptions } from './chassis.js';
import { PlanPanel } from './plan_panel.js';
import { validScenario } from './scenarios.js';
import { $, download } from './page.js';

export class ScenarioPanel {
  constructor(page) { this.page = page; }

  toJson() {
    const { app } = this.page;
    return { version: 1, map: app.map.id, start: app.start, goal: app.goal, obstacles: { static: app.statics, moving: app.moving, agents: app.agents },
      options: { plan: this.page.plan.options(), dwa: $('sim-mode').value, speed: Number($('sim-speed').value), robot: robotOptions() } };
  }

  async load(s) {
    const { app, say } = this.page;
    const bad = validScenario(s);
    if (bad) { say(`Cannot load the scenario: ${bad}`); return; }
    if (!app.maps.find((m) => m.id === s.map)) { say(`Cannot load the scenario: no map '${s.map}' on this server`); return; }
    $('map-select').value = s.map;
    await this.page.maps.open(s.map);
    app.start = s.start || null; app.goal = s.goal || null;
    const numbered = (list) => (list || []).map((o) => ({ id: app.nextId++, ...o }));
    app.statics = numbered(s.obstacles?.static);
    app.moving = numbered(s.obstacles?.moving);
    app.agents = numbered(s.obstacles?.agents);
    if (s.options?.plan) this.page.plan.setOptions(s.options.plan);
    if (s.options?.dwa) $('sim-mode').value = s.options.dwa;
    if (s.options?.speed) $('sim-speed').value = s.options.speed;
    setRobotOptions(s.options?.robot);
    this.page.tools.showRoute(); this.page.scene();
  }

  async demonstration(kind) {
    const { app, view, say } = this.page;
    if (!app.start || !app.goal) {
      if (app.map.id !== 'demo') { say('Set a start and a goal first: the demonstration is placed on that route'); return; }
      app.start = [4, 11.5, 0]; app.goal = [76, 31.5]; this.page.tools.showRoute();
    }
    try {
      // The server places it on the route (the engine's scenario generator: agents on the roadways).
      const placed = await postJson('/api/v1/demonstration', { map: app.map.id, start: app.start, goal: app.goal, kind, robot: PlanPanel.footprint() });
      const o = placed.obstacles;
      app.statics = o.static.map((x) => ({ ...x, id: app.nextId++ }));
      app.moving = o.moving.map((x) => ({ ...x, id: app.nextId++ }));
      app.agents = o.agents.map((x) => ({ ...x, id: app.nextId++ }));
      this.page.plan.clear(); view.scene.smoothed = placed.route; this.page.scene();
      say('Demonstration loaded: press Run', 'info');
    } catch (e) { say(`Cannot place the demonstration: ${e.message}`); }
  }

  bind() {
    const { app, say } = this.page;
    document.querySelectorAll('#demo-buttons button').forEach((b) => { b.onclick = () => this.demonstration(b.dataset.demo); });
    $('btn-save').onclick = () => download(`drift-scenario-${app.map.id}.json`, new Blob([JSON.stringify(this.toJson(), null, 1)], { type: 'application/json' }));
    $('load-input').onchange = async (e) => {
      const f = e.target.files[0]; e.target.value = '';
      if (!f) return;
      let s;
      try { s = JSON.parse(await f.text()); } catch { say('Cannot load the scenario: the file is not JSON'); return; }
      this.load(s);
    };
    $('btn-export').onclick = () => download('drift-run.json', new Blob([JSON.stringify({ scenario: this.toJson(), frames: app.frames })], { type: 'application/json' }));
    $('btn-png').onclick = () => $('view').toBlob((b) => download('drift-view.png', b));
  }
}
