// The pointer tools on the map: start and goal (drag for the start's heading), a static
// obstacle (click: a disc, drag: a box), a moving one (drag: its velocity), a waypoint walker
// (clicks, double-click to end). During a run new obstacles go to the server.
import { robotOptions, checkFits } from './chassis.js';
import { $, fmt } from './page.js';

export class Tools {
  constructor(page) {
    this.page = page;
    this.press = null;
  }

  // The view's pointer events; true when the tool took the event (the view does not pan).
  pointer(phase, w, e) {
    const tool = document.querySelector('input[name=tool]:checked').value;
    return this[tool]?.(phase, w, e) ?? false;
  }

  may(group) { return !!this.page.app.map && this.page.ui.enabled(group); }

  route(phase, w) {
    const { app } = this.page;
    if (!this.may('route-tool')) return false;
    if (phase === 'down') {
      if (!app.start || app.goal) { app.start = [w[0], w[1], 0]; app.goal = null; this.press = 'start'; this.page.plan.clear(); }
      else { app.goal = [w[0], w[1]]; this.press = 'goal'; }
      this.showRoute(); this.page.scene(); return true;
    }
    if (phase === 'move' && this.press === 'start') {
      const dx = w[0] - app.start[0], dy = w[1] - app.start[1];
      if (Math.hypot(dx, dy) > 0.3) app.start[2] = Math.atan2(dy, dx);
      this.showRoute(); this.page.scene();
    }
    if (phase === 'up') {
      // The server's clearance rule decides whether the robot may stand there.
      if (this.press === 'start') this.refuseUnfit('start', app.start.slice());
      if (this.press === 'goal') this.refuseUnfit('goal', app.goal.slice(0, 2));
      this.press = null;
    }
    return true;
  }

  static(phase, w) {
    if (!this.may('obstacle-tools')) return false;
    const box = (a, b) => [a, [b[0], a[1]], b, [a[0], b[1]]];
    const press = this.drag(phase, w, (v, p) => v.polyline([...box(p.p0, p.p1), p.p0], '#e0a060', 2, [4, 3]));
    if (press) {
      const [a, b] = [press.p0, press.p1];
      const big = Math.abs(a[0] - b[0]) > 0.3 && Math.abs(a[1] - b[1]) > 0.3;
      this.add('static', big ? { polygon: box(a, b) } : { circle: a, radius: 0.5 });
    }
    this.page.view.redraw();
    return true;
  }

  moving(phase, w) {
    if (!this.may('obstacle-tools')) return false;
    const press = this.drag(phase, w, (v, p) => {
      v.circle(p.p0[0], p.p0[1], 0.35, null, '#ff9bff');
      v.arrow(p.p0[0], p.p0[1], p.p1[0] - p.p0[0], p.p1[1] - p.p0[1], '#ff9bff');
    });
    if (press) {
      let vx = (press.p1[0] - press.p0[0]) / 2, vy = (press.p1[1] - press.p0[1]) / 2;  // the arrow is 2 s of motion
      const sp = Math.hypot(vx, vy);
      if (sp > 3) { vx *= 3 / sp; vy *= 3 / sp; }
      this.add('moving', { position: press.p0, radius: 0.35, velocity: [vx, vy] });
    }
    this.page.view.redraw();
    return true;
  }

  // A drag from where the pointer went down to where it is, drawn by `draw` while it lasts;
  // on release it ends, and its press ({p0, p1}) is returned (null before then).
  drag(phase, w, draw) {
    const { view } = this.page;
    if (phase === 'down') this.press = { p0: w, p1: w };
    if (phase === 'move' && this.press) this.press.p1 = w;
    const press = this.press;
    view.scene.draft = press && ((v) => draw(v, press));
    if (phase !== 'up' || !press) return null;
    this.press = null;
    view.scene.draft = null;
    return press;
  }

  waypoints(phase, w) {
    const { view } = this.page;
    if (!this.may('obstacle-tools')) return false;
    if (phase === 'down') { this.press = this.press?.pts ? this.press : { pts: [] }; this.press.pts.push(w); }
    if (phase === 'dbl' && this.press?.pts?.length >= 2) {
      const all = this.press.pts;
      const pts = all.slice(0, -1).length >= 2 ? all.slice(0, -1) : all;  // a dbl-click adds one point twice
      this.add('moving', { position: pts[0], radius: 0.35, waypoints: pts.slice(1), speed: 0.8, loop: true });
      this.press = null;
    }
    const press = this.press;
    view.scene.draft = press?.pts && ((v) => v.polyline(press.pts, '#ff9bff', 2, [4, 3]));
    view.redraw();
    return true;
  }

  add(kind, o) {
    const { app } = this.page;
    if (app.run) {  // during a run: the server adds it and answers with the new list
      this.page.send({ type: 'add_obstacle', [kind]: o });
    } else {
      (kind === 'static' ? app.statics : app.moving).push({ id: app.nextId++, ...o });
      this.page.scene();
    }
  }

  // A start (at its heading) or goal (at any heading) where the footprint does not fit is
  // taken back, with the reason.
  async refuseUnfit(which, pose) {
    const { app, say } = this.page;
    const robot = robotOptions();
    try {
      const r = await checkFits(app.map.id, pose, robot);
      if (r.fits) return;
      const now = which === 'start' ? app.start : app.goal;
      if (!now || now[0] !== pose[0] || now[1] !== pose[1]) return;  // moved meanwhile
      if (which === 'start') { app.start = null; app.goal = null; } else app.goal = null;
      say(`The robot does not fit at that ${which}${which === 'start' ? ' facing that way' : ''}: it needs ${fmt(robot.margin)} m clear of the walls (it has ${fmt(r.gap_m)} m)`);
      this.showRoute(); this.page.scene();
    } catch (e) { say(`Could not check the ${which}: ${e.message}`); }
  }

  // The start and goal as text.
  showRoute() {
    const { app } = this.page;
    $('start-text').textContent = app.start ? `start: ${fmt(app.start[0])}, ${fmt(app.start[1])} m, heading ${fmt(app.start[2] * 180 / Math.PI, 0)}°` : 'start: —';
    $('goal-text').textContent = app.goal ? `goal: ${fmt(app.goal[0])}, ${fmt(app.goal[1])} m` : 'goal: —';
    this.page.refresh();
  }
}
