// The map canvas: the map drawn once to an offscreen canvas (or, on a large map, from the
// server's tiles: map_tiles.js), the roadway-width and search layers as offscreen images of
// the grid (the search one coarser on a large map), and the overlays (paths, robot,
// obstacles) drawn in world coordinates each frame. Pan by dragging, zoom by wheel, pinch
// or buttons.
import { viridis, safetyColour } from './colours.js';
import { outline } from './chassis.js';

export class MapView {
  constructor(canvas, { onPointer, onCursor }) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.onPointer = onPointer;  // (phase 'down'|'move'|'up'|'dbl', world, event) -> claimed?
    this.onCursor = onCursor;
    this.map = null;
    this.layers = { grid: false, width: false, graph: false, search: true, raw: true, smoothed: true, subgoals: true, trail: true,
                    candidates: true, obstacles: true, follow: false };
    this.scene = {};
    this.cx = 0; this.cy = 0; this.scale = 10;  // view centre [m], pixels per metre
    this.dirty = true;
    this.pointers = new Map();
    this.frameHooks = [];
    this.bindInput();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    const loop = (t) => {
      for (const h of this.frameHooks) h(t);
      if (this.dirty) { this.dirty = false; this.draw(); }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.canvas.width = Math.max(1, Math.round(r.width * dpr));
    this.canvas.height = Math.max(1, Math.round(r.height * dpr));
    this.dpr = dpr;
    this.redraw();
  }
  redraw() { this.dirty = true; }

  // info: {width, height, resolution, origin: [x, y]}; image: the map PNG (row 0 at the top).
  setMap(info, image) {
    const c = new OffscreenCanvas(info.width, info.height);
    c.getContext('2d').drawImage(image, 0, 0);
    this.open(info, c, null);
  }
  // A map drawn from its tiles (a TileLayer).
  setTiledMap(info, tiles) { this.open(info, null, tiles); }
  open(info, canvas, tiles) {
    this.map = { ...info, ox: info.origin[0], oy: info.origin[1] };
    this.mapCanvas = canvas;
    this.tiles = tiles;
    this.widthCanvas = null;
    this.clearSearch();
    this.fit();
  }

  // bytes: the DWID cells (bottom row first), 5 cm steps, 255 = not free.
  setWidthLayer(cells) {
    const { width: w, height: h } = this.map;
    const c = new OffscreenCanvas(w, h);
    const ctx = c.getContext('2d');
    const img = ctx.createImageData(w, h);
    for (let y = 0; y < h; ++y) {
      const row = (h - 1 - y) * w;
      for (let x = 0; x < w; ++x) {
        const v = cells[y * w + x];
        if (v === 255) continue;
        const [r, g, b] = viridis(Math.min(1, (v * 0.05) / 8));
        const o = (row + x) * 4;
        img.data[o] = r; img.data[o + 1] = g; img.data[o + 2] = b; img.data[o + 3] = 200;
      }
    }
    ctx.putImageData(img, 0, 0);
    this.widthCanvas = c;
    this.redraw();
  }

  // The search layer has a pixel per cell up to 4 M cells, and a pixel per 2^k x 2^k cells
  // beyond, so its image stays small on a whole-mine map.
  clearSearch() {
    if (!this.map) return;
    let k = 0;
    while ((this.map.width / 2 ** k) * (this.map.height / 2 ** k) > 4e6) ++k;
    this.searchShift = k;
    const w = Math.ceil(this.map.width / 2 ** k), h = Math.ceil(this.map.height / 2 ** k);
    this.searchCanvas = new OffscreenCanvas(w, h);
    this.searchCtx = this.searchCanvas.getContext('2d');
    this.searchImg = this.searchCtx.createImageData(w, h);
    this.searchDirty = null;
    this.redraw();
  }
  // Marks cells (indices y * width + x) opened (kind 0) or closed (kind 1).
  addSearchCells(indices, kind) {
    if (!this.searchImg || indices.length === 0) return;
    const { width: cw, height: ch } = this.map, k = this.searchShift;
    const w = this.searchCanvas.width, h = this.searchCanvas.height;
    const d = this.searchImg.data;
    const [r, g, b, a] = kind === 0 ? [120, 200, 255, 150] : [255, 170, 60, 130];
    let x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (let i = 0; i < indices.length; ++i) {
      const idx = indices[i];
      const x = (idx % cw) >> k, y = (ch - 1 - ((idx / cw) | 0)) >> k;
      const o = (y * w + x) * 4;
      d[o] = r; d[o + 1] = g; d[o + 2] = b; d[o + 3] = a;
      if (x < x0) x0 = x; if (x > x1) x1 = x; if (y < y0) y0 = y; if (y > y1) y1 = y;
    }
    const s = this.searchDirty;
    this.searchDirty = s ? [Math.min(s[0], x0), Math.min(s[1], y0), Math.max(s[2], x1), Math.max(s[3], y1)] : [x0, y0, x1, y1];
    this.redraw();
  }
  flushSearch() {
    const s = this.searchDirty;
    if (!s) return;
    this.searchCtx.putImageData(this.searchImg, 0, 0, s[0], s[1], s[2] - s[0] + 1, s[3] - s[1] + 1);
    this.searchDirty = null;
  }

  fit() {
    if (!this.map) return;
    const { width, height, resolution, ox, oy } = this.map;
    const wm = width * resolution, hm = height * resolution;
    this.cx = ox + wm / 2; this.cy = oy + hm / 2;
    this.scale = Math.min(this.canvas.width / wm, this.canvas.height / hm) * 0.95;
    this.redraw();
  }
  zoom(factor, sx = this.canvas.width / 2, sy = this.canvas.height / 2) {
    const before = this.toWorld(sx, sy);
    this.scale = Math.min(400, Math.max(0.2, this.scale * factor));
    const after = this.toWorld(sx, sy);
    this.cx += before[0] - after[0]; this.cy += before[1] - after[1];
    this.redraw();
  }
  // Canvas pixels <-> world metres.
  toScreen(x, y) { return [this.canvas.width / 2 + (x - this.cx) * this.scale, this.canvas.height / 2 - (y - this.cy) * this.scale]; }
  toWorld(sx, sy) { return [this.cx + (sx - this.canvas.width / 2) / this.scale, this.cy - (sy - this.canvas.height / 2) / this.scale]; }
  // CSS pixels relative to the page, for tests and tooltips.
  clientOf(x, y) {
    const r = this.canvas.getBoundingClientRect();
    const [sx, sy] = this.toScreen(x, y);
    return [r.left + sx / this.dpr, r.top + sy / this.dpr];
  }
  eventWorld(e) {
    const r = this.canvas.getBoundingClientRect();
    return this.toWorld((e.clientX - r.left) * this.dpr, (e.clientY - r.top) * this.dpr);
  }

  bindInput() {
    const c = this.canvas;
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const r = c.getBoundingClientRect();
      this.zoom(Math.exp(-e.deltaY * 0.0015), (e.clientX - r.left) * this.dpr, (e.clientY - r.top) * this.dpr);
    }, { passive: false });
    c.addEventListener('pointerdown', (e) => {
      c.setPointerCapture(e.pointerId);
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.pointers.size === 2) { this.pinch = this.pinchDistance(); this.claimed = false; this.panning = false; return; }
      this.claimed = e.button === 0 && this.onPointer('down', this.eventWorld(e), e);
      this.panning = !this.claimed;
      this.last = { x: e.clientX, y: e.clientY };
    });
    c.addEventListener('pointermove', (e) => {
      const w = this.eventWorld(e);
      this.onCursor(w);
      if (!this.pointers.has(e.pointerId)) return;
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.pointers.size === 2 && this.pinch) {
        const d = this.pinchDistance();
        this.zoom(d / this.pinch);
        this.pinch = d;
      } else if (this.claimed) this.onPointer('move', w, e);
      else if (this.panning) {
        this.cx -= ((e.clientX - this.last.x) * this.dpr) / this.scale;
        this.cy += ((e.clientY - this.last.y) * this.dpr) / this.scale;
        this.last = { x: e.clientX, y: e.clientY };
        this.redraw();
      }
    });
    const end = (e) => {
      if (!this.pointers.has(e.pointerId)) return;
      this.pointers.delete(e.pointerId);
      if (this.pointers.size < 2) this.pinch = null;
      if (this.claimed) this.onPointer('up', this.eventWorld(e), e);
      this.claimed = false; this.panning = false;
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('dblclick', (e) => this.onPointer('dbl', this.eventWorld(e), e));
  }
  pinchDistance() {
    const [a, b] = [...this.pointers.values()];
    return Math.hypot(a.x - b.x, a.y - b.y) || 1;
  }

  draw() {
    const { ctx, canvas } = this;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#2a2e33';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (!this.map) return;
    const { width, height, resolution, ox, oy } = this.map;
    const [left, top] = this.toScreen(ox, oy + height * resolution);
    const px = resolution * this.scale;
    ctx.imageSmoothingEnabled = false;
    if (this.tiles) this.tiles.draw(ctx, this);
    else ctx.drawImage(this.mapCanvas, left, top, width * px, height * px);
    if (this.layers.width && this.widthCanvas) ctx.drawImage(this.widthCanvas, left, top, width * px, height * px);
    if (this.layers.search && this.searchCanvas) {
      this.flushSearch();
      const s = 2 ** this.searchShift;
      ctx.drawImage(this.searchCanvas, left, top, this.searchCanvas.width * s * px, this.searchCanvas.height * s * px);
    }
    if (this.layers.grid) this.drawGrid();
    this.drawScene();
    this.drawScaleBar();
  }

  drawGrid() {
    const { ctx } = this;
    const { width, height, resolution, ox, oy } = this.map;
    const step = this.scale * resolution > 8 ? resolution : (this.scale > 8 ? 1 : 10);
    ctx.strokeStyle = 'rgba(255,255,255,0.12)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    const wm = width * resolution, hm = height * resolution;
    for (let x = 0; x <= wm + 1e-9; x += step) {
      const [sx, sy0] = this.toScreen(ox + x, oy), [, sy1] = this.toScreen(ox + x, oy + hm);
      ctx.moveTo(sx, sy0); ctx.lineTo(sx, sy1);
    }
    for (let y = 0; y <= hm + 1e-9; y += step) {
      const [sx0, sy] = this.toScreen(ox, oy + y), [sx1] = this.toScreen(ox + wm, oy + y);
      ctx.moveTo(sx0, sy); ctx.lineTo(sx1, sy);
    }
    ctx.stroke();
  }

  polyline(points, colour, width, dash) {
    if (!points || points.length < 2) return;
    const { ctx } = this;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width * this.dpr;
    ctx.setLineDash(dash ? dash.map((d) => d * this.dpr) : []);
    ctx.beginPath();
    let [sx, sy] = this.toScreen(points[0][0], points[0][1]);
    ctx.moveTo(sx, sy);
    for (let i = 1; i < points.length; ++i) {
      [sx, sy] = this.toScreen(points[i][0], points[i][1]);
      ctx.lineTo(sx, sy);
    }
    ctx.stroke();
    ctx.setLineDash([]);
  }
  circle(x, y, r, fill, stroke, minPx = 2) {
    const { ctx } = this;
    const [sx, sy] = this.toScreen(x, y);
    ctx.beginPath();
    ctx.arc(sx, sy, Math.max(minPx * this.dpr, r * this.scale), 0, 2 * Math.PI);
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 2 * this.dpr; ctx.stroke(); }
  }
  arrow(x, y, dx, dy, colour) {
    const { ctx } = this;
    const [x0, y0] = this.toScreen(x, y), [x1, y1] = this.toScreen(x + dx, y + dy);
    ctx.strokeStyle = colour; ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1);
    const a = Math.atan2(y1 - y0, x1 - x0), h = 8 * this.dpr;
    ctx.lineTo(x1 - h * Math.cos(a - 0.4), y1 - h * Math.sin(a - 0.4));
    ctx.moveTo(x1, y1); ctx.lineTo(x1 - h * Math.cos(a + 0.4), y1 - h * Math.sin(a + 0.4));
    ctx.stroke();
  }

  drawScene() {
    const s = this.scene, L = this.layers;
    if (L.graph && s.graph) this.drawGraph(s.graph);
    if (L.raw) this.polyline(s.raw, '#ff5a4e', 1.5);
    for (const c of s.tried || []) this.polyline(c, 'rgba(255,220,90,0.7)', 1.5, [4, 4]);
    if (s.compare) {
      this.polyline(s.compare.classic, '#ff5a4e', 2.5);
      this.polyline(s.compare.improved, '#4fb3ff', 2.5);
    }
    if (L.smoothed) this.polyline(s.smoothed, '#4fb3ff', 2.5);
    if (L.candidates && s.candidates) for (const c of s.candidates) this.polyline(c, 'rgba(200,200,200,0.35)', 1);
    if (L.candidates && s.chosen) this.polyline(s.chosen, '#5fd17a', 2.5);
    if (L.trail) this.polyline(s.trail, '#c77dff', 2);
    if (L.subgoals && s.subGoal) this.circle(s.subGoal[0], s.subGoal[1], 0.3, '#ffd23f');
    if (L.obstacles) {
      for (const o of s.statics || []) {
        if (o.circle) this.circle(o.circle[0], o.circle[1], o.radius, 'rgba(160,90,40,0.9)', '#e0a060');
        if (o.polygon) this.polyline([...o.polygon, o.polygon[0]], '#e0a060', 3);
      }
      this.drawAgents(s);
      for (const m of s.moving || []) {
        this.circle(m.position[0], m.position[1], m.radius, 'rgba(200,60,200,0.8)', '#ff9bff', 5);
        if (m.velocity) this.arrow(m.position[0], m.position[1], m.velocity[0] * 2, m.velocity[1] * 2, '#ff9bff');
        if (m.waypoints) this.polyline([m.position, ...m.waypoints], 'rgba(255,155,255,0.7)', 1.5, [6, 4]);
      }
      if (s.draft) s.draft(this);
    }
    if (s.robot && s.safety) this.safetyZone(s.robot, s.footprint, s.safety, s.speed ?? 0);
    if (s.robot) this.chassis(s.robot, s.footprint, 'rgba(95,209,122,0.35)', '#5fd17a');
    if (s.start) {
      const th = s.start[2] || 0;
      this.chassis({ x: s.start[0], y: s.start[1], theta: th }, s.footprint, 'rgba(95,209,122,0.6)', '#ffffff');
    }
    if (s.goal) this.circle(s.goal[0], s.goal[1], 0.6, '#ff5a4e', '#ffffff');
  }

  // The roadway graph (GET /api/v1/maps/{id}/graph): segments as lines, junctions as filled
  // discs, dead ends as rings.
  drawGraph(g) {
    for (const f of g.features) {
      if (f.geometry.type === 'LineString') this.polyline(f.geometry.coordinates, 'rgba(120,220,255,0.55)', 2, [6, 3]);
    }
    for (const f of g.features) {
      if (f.geometry.type !== 'Point') continue;
      const [x, y] = f.geometry.coordinates;
      if (f.properties.kind === 'junction') this.circle(x, y, 0.8, 'rgba(120,220,255,0.9)', '#ffffff', 4);
      else this.circle(x, y, 0.6, null, 'rgba(120,220,255,0.9)', 4);
    }
  }

  // Agents: their planned routes (before a run), their trails, and where they are now; miners
  // as circles, vehicles as their rectangles.
  drawAgents(s) {
    const colour = (kind) => (kind === 'vehicle' ? '#f2e94e' : '#ff8c1a');
    if (!s.agentStates) {
      for (const a of s.agents || []) {
        this.polyline(a.route, colour(a.kind), 1.5, [6, 4]);
        const [x, y] = a.route[0];
        if (a.kind === 'vehicle') this.circle(x, y, 1.0, 'rgba(242,233,78,0.5)', colour(a.kind), 5);
        else this.circle(x, y, a.radius ?? 0.35, 'rgba(255,140,26,0.6)', colour(a.kind), 5);
      }
      return;
    }
    for (const [, t] of s.agentTrails || []) this.polyline(t.points, colour(t.kind), 2);
    for (const a of s.agentStates) {
      if (a.kind === 'vehicle') {
        const c = Math.cos(a.theta), n = Math.sin(a.theta), l = (a.length ?? 4) / 2, w = (a.width ?? 2) / 2;
        const corner = (u, v) => [a.x + u * c - v * n, a.y + u * n + v * c];
        this.polygon([corner(-l, -w), corner(l, -w), corner(l, w), corner(-l, w)], 'rgba(242,233,78,0.6)', colour(a.kind));
        this.arrow(a.x, a.y, c * l * 1.4, n * l * 1.4, '#ffffff');
      } else {
        this.circle(a.x, a.y, a.radius ?? 0.35, 'rgba(255,140,26,0.85)', '#ffffff', 5);
      }
    }
  }

  // The safety layer's zone round the chassis: as far as the robot needs to stop at its
  // emergency deceleration (a_brake, 1 m/s^2 by default), plus half a metre, coloured by what
  // the layer did.
  safetyZone(pose, footprint, safety, speed) {
    const o = outline(footprint, pose);
    const size = o.circle ?? Math.hypot(footprint.length || 1, footprint.width || 0.6) / 2;
    const reach = size + 0.5 + speed * speed / (2 * 1.0);
    const { ctx } = this, [sx, sy] = this.toScreen(pose.x, pose.y);
    ctx.beginPath();
    ctx.arc(sx, sy, Math.max(reach * this.scale, 9 * this.dpr), 0, 2 * Math.PI);
    ctx.strokeStyle = safetyColour[safety.action] || safetyColour.none;
    ctx.lineWidth = (safety.action === 'none' ? 1.5 : 3) * this.dpr;
    ctx.setLineDash(safety.action === 'none' ? [5 * this.dpr, 5 * this.dpr] : []);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // Keeps a point in view (the follow-robot view): re-centres once it leaves the middle half.
  follow(x, y) {
    const [sx, sy] = this.toScreen(x, y), w = this.canvas.width, h = this.canvas.height;
    if (sx < w / 4 || sx > 3 * w / 4 || sy < h / 4 || sy > 3 * h / 4) { this.cx = x; this.cy = y; }
  }

  // The chassis at a pose: its outline, its tracks and an arrow for the heading (outline()).
  chassis(pose, footprint, fill, stroke) {
    const { x, y, theta } = pose, o = outline(footprint, pose);
    const size = o.circle ?? Math.hypot(footprint.length || 1, footprint.width || 0.6) / 2;
    if (o.circle !== undefined || size * this.scale < 7 * this.dpr) {
      // A circle, or a body too small to read at this zoom: a disc that stays visible.
      this.circle(x, y, o.circle ?? size, fill, stroke, 7);  // visible at any zoom, on a projector too
    } else {
      this.polygon(o.body, fill, stroke);
      for (const t of o.tracks) this.polygon(t, 'rgba(20,24,28,0.75)', null);
    }
    this.arrow(x, y, Math.cos(theta) * size * 1.6, Math.sin(theta) * size * 1.6, '#ffffff');
  }

  polygon(points, fill, stroke) {
    const { ctx } = this;
    ctx.beginPath();
    points.forEach(([px, py], i) => { const [sx, sy] = this.toScreen(px, py); if (i) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy); });
    ctx.closePath();
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 2 * this.dpr; ctx.stroke(); }
  }

  drawScaleBar() {
    const { ctx, canvas } = this;
    const target = 120 * this.dpr / this.scale;
    const pow = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [1, 2, 5, 10].map((k) => k * pow).filter((v) => v <= target).pop() || pow;
    const px = len * this.scale, x = canvas.width - px - 20 * this.dpr, y = canvas.height - 20 * this.dpr;
    ctx.fillStyle = 'rgba(20,24,28,0.8)';
    ctx.fillRect(x - 8 * this.dpr, y - 22 * this.dpr, px + 16 * this.dpr, 30 * this.dpr);
    ctx.strokeStyle = '#fff'; ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + px, y); ctx.moveTo(x, y - 5 * this.dpr); ctx.lineTo(x, y);
    ctx.moveTo(x + px, y - 5 * this.dpr); ctx.lineTo(x + px, y); ctx.stroke();
    ctx.fillStyle = '#fff'; ctx.font = `${12 * this.dpr}px system-ui`; ctx.textAlign = 'center';
    ctx.fillText(`${len >= 1 ? len : len.toFixed(1)} m`, x + px / 2, y - 8 * this.dpr);
  }
}
