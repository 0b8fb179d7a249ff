// The trainers' demonstrations, placed on the current route, and scenario files.
function along(route, fraction) {
  let total = 0;
  const seg = [];
  for (let i = 1; i < route.length; ++i) { const d = Math.hypot(route[i][0] - route[i - 1][0], route[i][1] - route[i - 1][1]); seg.push(d); total += d; }
  let s = fraction * total;
  for (let i = 0; i < seg.length; ++i) {
    if (s <= seg[i] || i === seg.length - 1) {
      const u = seg[i] > 0 ? Math.min(1, s / seg[i]) : 0, a = route[i], b = route[i + 1];
      const tx = (b[0] - a[0]) / (seg[i] || 1), ty = (b[1] - a[1]) / (seg[i] || 1);
      return { x: a[0] + (b[0] - a[0]) * u, y: a[1] + (b[1] - a[1]) * u, tx, ty, nx: -ty, ny: tx, arc: fraction * total };
    }
    s -= seg[i];
  }
  return null;
}

// widthAt(x, y) -> roadway width [m] or null. Returns {static: [], moving: []}.
export function demonstration(kind, route, widthAt) {
  if (!route || route.length < 2) return null;
  if (kind === 'ore') {  // fallen ore half across the roadway, 40 % along
    const p = along(route, 0.4);
    return { static: [{ circle: [p.x + p.nx * 0.5, p.y + p.ny * 0.5], radius: 0.9 }], moving: [] };
  }
  if (kind === 'miner') {  // a miner walking head-on, keeping to their right, starting 60 % along
    const p = along(route, 0.6);
    return { static: [], moving: [{ position: [p.x - p.nx * 0.6, p.y - p.ny * 0.6], radius: 0.35, velocity: [-p.tx * 0.6, -p.ty * 0.6] }] };
  }
  if (kind === 'vehicle') {  // a vehicle crossing where the route is widest (a junction), timed to meet the robot
    let best = along(route, 0.5), bestW = -1;
    for (let f = 0.3; f <= 0.8; f += 0.01) {
      const p = along(route, f), w = widthAt(p.x, p.y) ?? 0;
      if (w > bestW) { bestW = w; best = p; }
    }
    const off = 4, speed = 0.8, meet = best.arc / 0.8;  // the robot drives about 0.8 m/s
    const start = Math.max(0, meet - off / speed);
    return { static: [], moving: [{ position: [best.x + best.nx * off, best.y + best.ny * off], radius: 0.8,
      waypoints: [[best.x - best.nx * off, best.y - best.ny * off]], speed, loop: false, start_time: start }] };
  }
  if (kind === 'blocked') {  // a wall-to-wall fall across the roadway, halfway
    const p = along(route, 0.5), half = (widthAt(p.x, p.y) ?? 8) / 2 + 1.0, t = 0.6;
    const c = (a, b) => [p.x + p.nx * a + p.tx * b, p.y + p.ny * a + p.ty * b];
    return { static: [{ polygon: [c(-half, -t), c(half, -t), c(half, t), c(-half, t)] }], moving: [] };
  }
  return null;
}

export function validScenario(s) {
  const pt = (p, n = 2) => Array.isArray(p) && p.length >= n && p.slice(0, n).every(Number.isFinite);
  if (!s || s.version !== 1 || typeof s.map !== 'string') return 'not a Drift scenario file (version 1)';
  if (s.start && !pt(s.start, 3)) return 'start must be [x, y, theta]';
  if (s.goal && !pt(s.goal)) return 'goal must be [x, y]';
  const o = s.obstacles || {};
  if (!Array.isArray(o.static || []) || !Array.isArray(o.moving || [])) return 'obstacles must hold static and moving lists';
  return null;
}
