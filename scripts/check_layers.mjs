#!/usr/bin/env node
// The layering rule, checked on the tree: which folder may include or import what.
// Usage: node scripts/check_layers.mjs [ROOT]   (ROOT: the tree to check, default the repo)
// Prints each breach as "file:line: rule" and exits 1 when there is one, else 0.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

// The one table: what the files of each folder may include of the project (their own folder
// always), and the outside headers the engine must not include.
const E = (...l) => l.map((x) => `engine/${x}`);
const ALLOWED = {
  'engine/core': [],
  'engine/grid': E('core'),
  'engine/robot': E('core', 'grid'),
  'engine/metrics': E('core', 'grid'),
  'engine/cloud': E('core', 'grid'),
  'engine/global': E('core', 'grid', 'robot'),  // never smoothing or the route pipeline
  'engine/smooth': E('core', 'grid', 'robot'),
  'engine/local': E('core', 'grid', 'robot'),
  'engine/agents': E('core', 'grid', 'global'),
  'engine/nav': E('core', 'grid', 'robot', 'metrics', 'global', 'smooth', 'local', 'agents'),
  'experiments': ['engine'],  // the paper's experiments: engine calls, tables, pictures
  'server/codec': ['engine'],
  'server/app': ['engine', 'server/codec'],
  'server/foxglove': ['engine', 'server/codec'],
  'server/http': ['engine', 'server/codec', 'server/app', 'server/foxglove', 'server/ws'],  // never server/cli
  'server/ws': ['engine', 'server/codec', 'server/app', 'server/foxglove', 'server/http'],
  'server/cli': ['engine', 'server', 'experiments'],
};
const ENGINE_NEVER = /^<(boost\/beast|boost\/asio|nlohmann)/;  // the engine knows nothing of HTTP, sockets or JSON
// web/js: no module imports itself through others (no cycle).
const WEB = 'web/js/';

const root = path.resolve(process.argv[2] || path.join(path.dirname(fileURLToPath(import.meta.url)), '..'));
const files = (dir) => {
  const out = [];
  let names = [];
  try { names = readdirSync(path.join(root, dir)); } catch { return out; }
  for (const name of names) {
    const rel = path.posix.join(dir, name);
    if (statSync(path.join(root, rel)).isDirectory()) out.push(...files(rel));
    else out.push(rel);
  }
  return out;
};

const folderOf = (file) => (file.startsWith('experiments/') ? 'experiments' : file.split('/').slice(0, 2).join('/'));
const within = (target, allowed) => allowed.some((a) => target === a || target.startsWith(a + '/'));
const breaches = [];
for (const file of files('engine').concat(files('server'), files('experiments'))) {
  if (!/\.(cpp|hpp|h|cc)$/.test(file)) continue;
  const folder = folderOf(file), allowed = ALLOWED[folder];
  if (!allowed) { breaches.push(`${file}: ${folder} is not in the layering table`); continue; }
  readFileSync(path.join(root, file), 'utf8').split('\n').forEach((line, i) => {
    const m = /^\s*#\s*include\s+(["<])([^">]+)[">]/.exec(line);
    if (!m) return;
    if (m[1] === '<') {
      if (file.startsWith('engine/') && ENGINE_NEVER.test(`<${m[2]}`)) breaches.push(`${file}:${i + 1}: includes <${m[2]}>: the engine knows nothing of HTTP, sockets or JSON`);
      return;
    }
    if (!/^(engine|server|bench|experiments|tests)\//.test(m[2])) return;  // not a project path
    const target = m[2].slice(0, m[2].lastIndexOf('/'));
    if (target === folder || within(target, allowed)) return;
    breaches.push(`${file}:${i + 1}: includes "${m[2]}": ${folder} may include only ${allowed.length ? allowed.join(', ') : 'itself'}`);
  });
}

// The import graph of web/js, then a depth-first search for a cycle.
const graph = new Map();
for (const file of files(WEB.slice(0, -1))) {
  if (!file.endsWith('.js')) continue;
  const deps = [];
  readFileSync(path.join(root, file), 'utf8').split('\n').forEach((line, i) => {
    const m = /^\s*(?:import|export)\b[^'"]*from\s+['"](\.[^'"]+)['"]/.exec(line) || /^\s*import\s+['"](\.[^'"]+)['"]/.exec(line);
    if (m) deps.push({ to: path.posix.normalize(path.posix.join(path.posix.dirname(file), m[1])), line: i + 1 });
  });
  graph.set(file, deps);
}
const state = new Map();  // file -> 'open' | 'done'
const stack = [];
const visit = (file) => {
  state.set(file, 'open');
  stack.push(file);
  for (const { to, line } of graph.get(file) || []) {
    if (state.get(to) === 'open') {
      const cycle = stack.slice(stack.indexOf(to)).concat(to);
      breaches.push(`${file}:${line}: imports ${to}, which imports it back: ${cycle.join(' -> ')} (web/js modules import in no circle)`);
    } else if (!state.has(to) && graph.has(to)) visit(to);
  }
  stack.pop();
  state.set(file, 'done');
};
for (const file of [...graph.keys()].sort()) if (!state.has(file)) visit(file);

for (const b of breaches) console.log(b);
console.log(breaches.length ? `layering: ${breaches.length} breach(es)` : `layering: ok (${Object.keys(ALLOWED).length} folders within their rules, ${graph.size} web modules without a cycle)`);
process.exit(breaches.length ? 1 : 0);
