// The viridis colour map (perceptually uniform, legible for colour-blind viewers), sampled.
const stops = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142], [31, 158, 137],
               [53, 183, 121], [110, 206, 88], [181, 222, 43], [253, 231, 37]];
export function viridis(t) {
  const f = Math.max(0, Math.min(1, t)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(f)), u = f - i;
  return stops[i].map((c, k) => Math.round(c + (stops[i + 1][k] - c) * u));
}
export const legend = [
  ['#ff5a4e', 'raw A* path / classic'], ['#4fb3ff', 'smoothed path / improved'], ['rgba(255,220,90,0.9)', 'tried curves'],
  ['#78c8ff', 'search: opened'], ['#ffaa3c', 'search: closed'], ['#5fd17a', 'robot, chosen trajectory'],
  ['#c77dff', 'robot trail'], ['#ffd23f', 'sub-goal'], ['#e0a060', 'static obstacle'], ['#ff9bff', 'moving obstacle'],
  ['#ff8c1a', 'miner and trail'], ['#f2e94e', 'vehicle and trail'],
  ['rgba(95,209,122,0.9)', 'safety zone: clear'], ['#ffd23f', 'safety zone: approach'], ['#ff9f1c', 'safety zone: slow'],
  ['#ff3b30', 'safety zone: stop'], ['rgba(120,220,255,0.9)', 'roadway graph: junction (disc), dead end (ring)'],
];
// The safety layer's action, as the zone round the chassis is drawn.
export const safetyColour = { none: 'rgba(95,209,122,0.9)', approach: '#ffd23f', slow: '#ff9f1c', stop: '#ff3b30' };
