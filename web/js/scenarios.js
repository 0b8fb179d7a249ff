// Scenario files (the demonstrations are placed by the server: POST /api/v1/demonstration).
export function validScenario(s) {
  const pt = (p, n = 2) => Array.isArray(p) && p.length >= n && p.slice(0, n).every(Number.isFinite);
  if (!s || s.version !== 1 || typeof s.map !== 'string') return 'not a Drift scenario file (version 1)';
  if (s.start && !pt(s.start, 3)) return 'start must be [x, y, theta]';
  if (s.goal && !pt(s.goal)) return 'goal must be [x, y]';
  const o = s.obstacles || {};
  if (!Array.isArray(o.static || []) || !Array.isArray(o.moving || []) || !Array.isArray(o.agents || [])) {
    return 'obstacles must hold static, moving and agents lists';
  }
  for (const a of o.agents || []) {
    if (!a || (a.kind !== 'miner' && a.kind !== 'vehicle')) return 'an agent must be a miner or a vehicle';
    if (!Array.isArray(a.route) || a.route.length < 2 || !a.route.every((p) => pt(p))) return 'an agent needs a route of two or more [x, y] points';
  }
  return null;
}
