// Plans through nginx with 1, 2 and 3 replicas on this machine, against one replica direct
// (so nginx's own cost per request shows): POST /api/v1/plan on demo (92 m, smoothing on)
// from 16 closed-loop clients for 10 s each; requests/s, p50 and p99 latency, errors. Then
// the time from an upload on one replica to its listing on another, 10 times.
// nginx runs docs/deploy.md's configuration (tests/deploy/cluster.mjs). Needs a release
// build, `npm ci` and nginx. Usage: node bench/replicas.mjs [SECONDS=10] [CLIENTS=16]
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { startCluster, sleep, repo } from '../tests/deploy/cluster.mjs';

const seconds = Number(process.argv[2] || 10), clients = Number(process.argv[3] || 16);
const body = JSON.stringify({ map: 'demo', start: [4, 11.5], goal: [76, 31.5] });
const quantile = (xs, q) => xs[Math.min(xs.length - 1, Math.floor(q * xs.length))];

async function load(url) {
  const latencies = [];
  let errors = 0;
  const end = Date.now() + seconds * 1000;
  await Promise.all(Array.from({ length: clients }, async () => {
    while (Date.now() < end) {
      const t0 = performance.now();
      try {
        const r = await fetch(url + '/api/v1/plan', { method: 'POST', body });
        await r.arrayBuffer();
        if (r.status === 200) latencies.push(performance.now() - t0); else ++errors;
      } catch { ++errors; }
    }
  }));
  latencies.sort((a, b) => a - b);
  return { rps: +(latencies.length / seconds).toFixed(1), p50_ms: +quantile(latencies, 0.5).toFixed(1),
    p99_ms: +quantile(latencies, 0.99).toFixed(1), errors };
}

const rows = [];
{
  const c = await startCluster({ count: 1, upstreams: 1 });
  await load(c.direct(0));  // warm the planning map
  rows.push({ path: 'direct, 1 replica', ...(await load(c.direct(0))) });
  await c.stop();
}
for (const n of [1, 2, 3]) {
  const c = await startCluster({ count: n, upstreams: n });
  for (let i = 0; i < n; ++i) await fetch(c.direct(i) + '/api/v1/plan', { method: 'POST', body });
  rows.push({ path: `nginx, ${n} replica${n > 1 ? 's' : ''}`, ...(await load(c.front)) });
  await c.stop();
}
console.table(rows);

// Upload on replica 0, listed on replica 1.
const c = await startCluster({ count: 2 });
const png = readFileSync(path.join(repo, 'maps/demo.png'));
const waits = [];
for (let k = 0; k < 10; ++k) {
  const id = `seen${k}`;
  const up = await fetch(c.direct(0) + `/api/v1/maps?name=${id}&format=png&resolution=0.1`, { method: 'POST', body: png });
  if (up.status !== 201) throw new Error('upload: ' + up.status);
  const t0 = performance.now();
  while (!(await fetch(c.direct(1) + '/api/v1/maps/' + id)).ok) await sleep(2);
  waits.push(performance.now() - t0);
}
await c.stop();
waits.sort((a, b) => a - b);
const listing = { median_ms: +quantile(waits, 0.5).toFixed(0), max_ms: +waits.at(-1).toFixed(0) };
console.log('upload on one replica -> listed on another:', listing);
console.log(JSON.stringify({ bench: 'replicas', seconds, clients, rows, listing }));
