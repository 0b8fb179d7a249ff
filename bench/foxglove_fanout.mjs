// Fan-out of one live simulation to many Foxglove clients, measured from outside over loopback:
// one simulation on Drift's socket (demo map, speed 2 = 20 frames/s, restarted when it ends)
// watched by 20 FoxgloveClient instances on /api/v1/foxglove, each subscribing to every channel
// of the session as soon as it is advertised (again for each restart's new channels).
//
// Lateness of a Foxglove message on a per-frame topic (robot, state, agents, dwa/chosen,
// dwa/candidates) = its arrival minus the arrival of the Drift socket's "frame" with the same
// run and t, both in this process; on time when <= one frame period (50 ms); negative when
// Foxglove came first. The Drift client runs on a worker thread so that the 20 clients' work
// (each gets ~1.2 MB of latched map and route at a run's start) does not delay the reference.
// Missing = a frame the Drift client saw for which a Foxglove client got no robot message:
// "leading" before that client's first robot message of the run (its subscribe racing the
// first frames), "gaps" after it (dropped by the server). Also: the Drift socket's lateness
// against its own schedule (t / speed from the run's best frame, as bench/load_client.cpp), the
// server's RSS (VmRSS) at 5 s and at the end, its CPU share and the 1-minute load average
// (the machine is shared: read the figures with it).
//
// Needs a release build (build/release/server/drift) and `npm ci`.
// Usage, from the repository root: node bench/foxglove_fanout.mjs [SECONDS=60] [CLIENTS=20]
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir, loadavg } from 'node:os';
import path from 'node:path';
import { performance } from 'node:perf_hooks';
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';
import WebSocket from 'ws';
import wsProtocol from '@foxglove/ws-protocol';
import { repo, drift } from '../tests/web/server.mjs';

const speed = 2, periodMs = 100 / speed;
const now = () => performance.timeOrigin + performance.now();  // one clock across threads
const tKey = (seconds) => Math.round(seconds * 1000);  // t in ms: Drift's t and Foxglove's ns agree on it

if (!isMainThread) {
  // The Drift socket client: frame arrivals by run; restarts each run until the deadline, then pauses.
  const ws = new WebSocket(`ws://127.0.0.1:${workerData.port}/api/v1/ws`);
  const frames = [], errors = [];
  let run = -1, deadline = Infinity;
  const simulate = () => { frames[++run] = []; ws.send(JSON.stringify({ type: 'simulate', map: 'demo', start: [4, 11.5], goal: [76, 31.5], speed })); };
  ws.on('message', (data) => {
    const at = now(), m = JSON.parse(data.toString());
    if (m.type === 'hello') parentPort.postMessage({ session: m.session });
    else if (m.type === 'frame') frames[run].push([tKey(m.t), at]);
    else if (m.type === 'error') errors.push(m);
    else if (m.type === 'done' && at < deadline) simulate();
  });
  parentPort.on('message', (m) => {
    if (m.start) { deadline = m.start; simulate(); }
    if (m.pause) ws.send(JSON.stringify({ type: 'pause' }));
    if (m.report) { parentPort.postMessage({ frames, errors }); ws.close(); }
  });
} else {
  const { FoxgloveClient } = wsProtocol;
  const seconds = Number(process.argv[2] ?? 60), clientCount = Number(process.argv[3] ?? 20);
  const perFrame = ['robot', 'state', 'agents', 'dwa/chosen', 'dwa/candidates'];
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  const until = async (what, ok, ms = 20000) => {
    for (const end = Date.now() + ms; !ok(); await sleep(5)) if (Date.now() > end) throw new Error('timed out: ' + what);
  };

  // Our own spawn (tests/web/server.mjs keeps the pid to itself): the RSS is read from /proc.
  const dataDir = mkdtempSync(path.join(tmpdir(), 'drift-fanout-'));
  const server = spawn(drift, ['serve', '--port', '0', '--data-dir', dataDir, '--maps-dir', path.join(repo, 'maps'), '--quiet'],
    { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  const port = await new Promise((resolve, reject) => {
    server.stderr.on('data', (d) => { log += d; const m = /listening on http:\/\/[^:]+:(\d+)\//.exec(log); if (m) resolve(Number(m[1])); });
    server.on('exit', (code) => reject(new Error(`drift serve exited (${code}): ${log}`)));
  });
  const proc = (file) => readFileSync(`/proc/${server.pid}/${file}`, 'utf8');
  const rssMB = () => Number(/VmRSS:\s+(\d+)/.exec(proc('status'))[1]) / 1024;
  const cpuS = () => proc('stat').split(') ')[1].split(' ').slice(11, 13).reduce((a, b) => a + Number(b), 0) / 100;

  const worker = new Worker(new URL(import.meta.url), { workerData: { port } });
  const fromWorker = () => new Promise((r) => worker.once('message', r));
  const { session } = await fromWorker();
  const prefix = `/session/${session}/`;

  // The Foxglove clients. A run is known by its advertise batch (the one holding .../robot):
  // the k-th such batch is the Drift client's k-th simulate.
  const clients = await Promise.all(Array.from({ length: clientCount }, async () => {
    const c = { info: null, runs: -1, subs: new Map(), got: [], statuses: [], bytes: 0 };
    c.client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}/api/v1/foxglove`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
    c.client.on('serverInfo', (i) => { c.info = i; });
    c.client.on('status', (s) => c.statuses.push(s));
    c.client.on('advertise', (list) => {
      const mine = list.filter((ch) => ch.topic.startsWith(prefix));
      if (mine.some((ch) => ch.topic === prefix + 'robot')) c.runs++;
      for (const ch of mine) c.subs.set(c.client.subscribe(ch.id), { run: c.runs, topic: ch.topic.slice(prefix.length) });
    });
    c.client.on('message', ({ subscriptionId, timestamp, data }) => {
      const at = now(), s = c.subs.get(subscriptionId);
      c.bytes += data.byteLength;
      if (s) c.got.push({ run: s.run, topic: s.topic, tMs: tKey(Number(timestamp) / 1e9), at });
    });
    await until('serverInfo', () => c.info);
    return c;
  }));

  const t0 = now(), cpu0 = cpuS(), load0 = loadavg()[0];
  const rss = [];
  const sampler = setInterval(() => rss.push({ s: Math.round((now() - t0) / 1000), mb: rssMB() }), 1000);
  worker.postMessage({ start: t0 + seconds * 1000 });
  await sleep(seconds * 1000);
  // Pause rather than end: no new frames, and a second's grace for the ones in flight.
  worker.postMessage({ pause: true });
  await sleep(1000);
  clearInterval(sampler);
  const rssEnd = rssMB(), cpu = cpuS() - cpu0, wall = (now() - t0) / 1000, load1 = loadavg()[0];
  const report = fromWorker();
  worker.postMessage({ report: true });
  const { frames, errors } = await report;
  // The run's last frame (its final status) repeats the t before it: the first arrival counts.
  const driftFrames = frames.map((list) => { const m = new Map(); for (const [k, at] of list) if (!m.has(k)) m.set(k, at); return m; });

  // Lateness of every per-frame message; missing robot messages against the Drift client's frames.
  const late = [], start = [], byTopic = {};
  let unmatched = 0, leading = 0, gaps = 0;
  for (const c of clients) {
    const firstRobot = [], robotSeen = new Set();
    for (const m of c.got) {
      if (!perFrame.includes(m.topic)) continue;
      const sent = driftFrames[m.run]?.get(m.tMs);
      if (sent === undefined) { unmatched++; continue; }
      late.push(m.at - sent);
      if (m.tMs < 1000) start.push(m.at - sent);
      (byTopic[m.topic] ??= []).push(m.at - sent);
      if (m.topic === 'robot') { robotSeen.add(`${m.run}:${m.tMs}`); firstRobot[m.run] = Math.min(firstRobot[m.run] ?? Infinity, m.tMs); }
    }
    driftFrames.forEach((fr, r) => {
      for (const k of fr.keys()) if (!robotSeen.has(`${r}:${k}`)) (k < (firstRobot[r] ?? Infinity) ? leading++ : gaps++);
    });
  }
  // The Drift socket against its own schedule, each run from its best frame (the server restarts
  // the schedule after a frame more than a period late, so one stall shifts the rest of the run).
  const driftLateFrames = [];  // [run, t, ms late], the first few
  const driftLate = driftFrames.flatMap((fr, r) => {
    const o = [...fr].map(([k, at]) => [k, at - k / speed]);
    const best = Math.min(...o.map(([, x]) => x));
    return o.map(([k, x]) => { if (x - best > periodMs && driftLateFrames.length < 8) driftLateFrames.push([r, k / 1000, +(x - best).toFixed(1)]); return x - best; });
  });
  const pct = (xs, p) => { const s = Float64Array.from(xs).sort(); return s.length ? +s[Math.min(s.length - 1, Math.floor(p * s.length))].toFixed(2) : null; };
  const stats = (xs) => ({ n: xs.length, on_time_pct: +(100 * xs.filter((x) => x <= periodMs).length / xs.length).toFixed(3),
    p50_ms: pct(xs, 0.5), p99_ms: pct(xs, 0.99), max_ms: pct(xs, 1) });
  const rss5 = rss.find((r) => r.s >= 5)?.mb;
  const summary = {
    bench: 'foxglove_fanout', seconds, clients: clientCount, speed, runs: driftFrames.length,
    drift_frames: driftFrames.reduce((a, f) => a + f.size, 0), drift_socket_lateness: stats(driftLate), drift_socket_late_frames: driftLateFrames,
    messages: late.length, ...stats(late), min_ms: pct(late, 0), first_second_of_runs: stats(start),
    by_topic: Object.fromEntries(Object.entries(byTopic).map(([t, xs]) => [t, stats(xs)])),
    unmatched, missing_robot: leading + gaps, missing_leading: leading, missing_gaps: gaps,
    statuses: clients.reduce((a, c) => a + c.statuses.length, 0), status_sample: clients.flatMap((c) => c.statuses).slice(0, 3).map((s) => s.message),
    errors: errors.length, received_MB_per_client_s: +(clients.reduce((a, c) => a + c.bytes, 0) / clientCount / wall / 1e6).toFixed(3),
    rss_MB: { at_5s: rss5 && +rss5.toFixed(1), end: +rssEnd.toFixed(1), growth: rss5 && +(rssEnd - rss5).toFixed(1), max: +Math.max(...rss.map((r) => r.mb)).toFixed(1) },
    server_cpu_pct: +(100 * cpu / wall).toFixed(1), loadavg_1m: { start: +load0.toFixed(2), end: +load1.toFixed(2) },
  };
  console.error('rss_MB every 5 s:', rss.filter((r) => r.s % 5 === 0).map((r) => `${r.s}s ${r.mb.toFixed(1)}`).join(', '));
  console.log(JSON.stringify(summary));

  for (const c of clients) c.client.close();
  await worker.terminate();
  server.kill('SIGTERM');
  await new Promise((r) => (server.exitCode !== null ? r() : server.on('exit', r)));
  rmSync(dataDir, { recursive: true, force: true });
}
