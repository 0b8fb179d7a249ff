// Three `drift serve` replicas on one data folder behind real nginx, configured by the
// block in docs/deploy.md: an upload through nginx plans on every replica; an import started
// on one is followed on another; plans through nginx all succeed while a replica is killed
// (SIGKILL) and restarted, and while one drains (SIGTERM); two replicas racing to write one
// id give one 201 and one 409. Needs nginx (`apt-get install nginx`; installed here if
// missing and running as root). Run: npm run test:deploy
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import path from 'node:path';
import WebSocket from 'ws';
import { drift, repo } from '../web/server.mjs';

function nginxBinary() {
  for (const p of ['/usr/sbin/nginx', '/usr/bin/nginx']) {
    try { execFileSync(p, ['-v'], { stdio: 'ignore' }); return p; } catch { /* next */ }
  }
  if (process.getuid?.() === 0) {
    execFileSync('apt-get', ['install', '-y', '-q', '--no-install-recommends', 'nginx'], { stdio: 'ignore', env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' } });
    return '/usr/sbin/nginx';
  }
  throw new Error('nginx is missing: apt-get install nginx');
}

const freePort = () => new Promise((resolve) => {
  const s = net.createServer().listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
});
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const dir = mkdtempSync(path.join(tmpdir(), 'drift-deploy-'));
const dataDir = path.join(dir, 'data');
const replicas = [];  // { port, proc }
let nginx, front;

function startReplica(i) {
  const port = replicas[i].port;
  const proc = spawn(drift, ['serve', '--port', String(port), '--data-dir', dataDir, '--maps-dir', path.join(repo, 'maps'),
    '--web-dir', path.join(repo, 'web'), '--quiet'], { stdio: ['ignore', 'ignore', 'pipe'] });
  replicas[i].proc = proc;
  let log = '';
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('replica did not start: ' + log)), 20000);
    proc.stderr.on('data', (d) => { log += d; if (/listening on/.test(log)) { clearTimeout(timer); resolve(); } });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`replica exited (${code}): ${log}`)); });
  }).catch((e) => { throw e; });
}
const exited = (proc) => new Promise((r) => (proc.exitCode !== null || proc.signalCode !== null ? r() : proc.once('exit', r)));

// The nginx block of docs/deploy.md with this test's ports, in a minimal main configuration.
function nginxConf(listen) {
  const doc = readFileSync(path.join(repo, 'docs/deploy.md'), 'utf8');
  let block = /```nginx\n([\s\S]*?)```/.exec(doc)[1];
  [8081, 8082, 8083].forEach((p, i) => { block = block.replaceAll(`127.0.0.1:${p}`, `127.0.0.1:${replicas[i].port}`); });
  block = block.replace('listen 8080;', `listen 127.0.0.1:${listen};`);
  const t = path.join(dir, 'nginx');
  mkdirSync(t, { recursive: true });
  return `daemon off;\nworker_processes 1;\nerror_log ${t}/error.log warn;\npid ${t}/nginx.pid;\n` +
    `${process.getuid?.() === 0 ? 'user root;\n' : ''}events { worker_connections 512; }\nhttp {\n  access_log off;\n` +
    `  client_body_temp_path ${t}/body;\n  proxy_temp_path ${t}/proxy;\n  fastcgi_temp_path ${t}/fastcgi;\n` +
    `  uwsgi_temp_path ${t}/uwsgi;\n  scgi_temp_path ${t}/scgi;\n${block}\n}\n`;
}

before(async () => {
  const bin = nginxBinary();
  for (let i = 0; i < 3; ++i) replicas.push({ port: await freePort() });
  await Promise.all(replicas.map((_, i) => startReplica(i)));
  const port = await freePort();
  const conf = path.join(dir, 'nginx.conf');
  writeFileSync(conf, nginxConf(port));
  nginx = spawn(bin, ['-p', path.join(dir, 'nginx'), '-c', conf], { stdio: ['ignore', 'ignore', 'pipe'] });
  front = `http://127.0.0.1:${port}`;
  for (let i = 0; ; ++i) {
    try { if ((await fetch(front + '/api/v1/health')).ok) break; } catch { /* not yet */ }
    if (i > 200) throw new Error('nginx did not come up');
    await sleep(25);
  }
});
after(async () => {
  nginx?.kill('SIGTERM');
  for (const r of replicas) r.proc?.kill('SIGTERM');
  await Promise.all([nginx, ...replicas.map((r) => r.proc)].filter(Boolean).map(exited));
  rmSync(dir, { recursive: true, force: true });
});

const direct = (i) => `http://127.0.0.1:${replicas[i].port}`;
const planBody = (map) => JSON.stringify({ map, start: [4, 11.5], goal: [76, 31.5] });
async function until(what, fn, ms = 5000) {
  const end = Date.now() + ms;
  for (;;) {
    if (await fn()) return;
    if (Date.now() > end) throw new Error('timed out: ' + what);
    await sleep(20);
  }
}

test('an upload through nginx is planned through each replica directly', { timeout: 60000 }, async () => {
  const png = readFileSync(path.join(repo, 'maps/demo.png'));
  const up = await fetch(front + '/api/v1/maps?name=via_nginx&format=png&resolution=0.1', { method: 'POST', body: png });
  assert.equal(up.status, 201, await up.text());
  for (let i = 0; i < 3; ++i) {
    await until(`replica ${i} lists it`, async () => (await fetch(direct(i) + '/api/v1/maps/via_nginx')).ok, 1000);
    const plan = await fetch(direct(i) + '/api/v1/plan', { method: 'POST', body: planBody('via_nginx') });
    assert.equal(plan.status, 200, `replica ${i}`);
  }
});

test('an import started on one replica is followed on another', { timeout: 150000 }, async () => {
  const cloud = readFileSync(path.join(repo, 'maps/demo_cloud.pcd'));
  const up = await (await fetch(direct(0) + '/api/v1/maps?name=imported&format=pcd', { method: 'POST', body: cloud })).json();
  let job;
  await until('the import', async () => {
    job = await (await fetch(direct(1) + '/api/v1/jobs/' + up.job.id)).json();
    return job.state === 'done' || job.state === 'failed';
  }, 120000);
  assert.equal(job.state, 'done', JSON.stringify(job));
});

test('two replicas racing to write one id: one 201, one 409, and the map is whole', { timeout: 60000 }, async () => {
  const png = readFileSync(path.join(repo, 'maps/demo.png'));
  const put = (i) => fetch(direct(i) + '/api/v1/maps?name=raced&format=png&resolution=0.1', { method: 'POST', body: png }).then((r) => r.status);
  const statuses = (await Promise.all([put(0), put(1)])).sort();
  assert.deepEqual(statuses, [201, 409]);
  await until('everyone lists it', async () => (await Promise.all([0, 1, 2].map((i) => fetch(direct(i) + '/api/v1/maps/raced')))).every((r) => r.ok), 1000);
  const info = await (await fetch(front + '/api/v1/maps/raced')).json();
  assert.equal(info.width, 800);
});

test('plans through nginx all succeed while a replica is killed and restarted, and while one drains', { timeout: 120000 }, async () => {
  const ws = new WebSocket(front.replace('http', 'ws') + '/api/v1/ws');  // sticky: one replica keeps it
  // Listening before the socket opens: the hello may come in the same turn as the open.
  const hello = await new Promise((resolve, reject) => {
    ws.once('message', (d) => resolve(JSON.parse(d.toString())));
    ws.once('error', reject);
  });
  assert.equal(hello.type, 'hello');
  let done = false, ok = 0;
  const failures = [];
  const load = async () => {
    while (!done) {
      try {
        const r = await fetch(front + '/api/v1/plan', { method: 'POST', body: planBody('demo') });
        if (r.status === 200) ++ok; else failures.push(r.status);
        await r.arrayBuffer();
      } catch (e) { failures.push(String(e)); }
    }
  };
  const loaders = [load(), load()];
  const trace = (m) => process.env.DRIFT_TRACE && console.error(new Date().toISOString(), m, ok, failures.length);
  await sleep(1000);
  trace('kill 2'); replicas[2].proc.kill('SIGKILL');
  await exited(replicas[2].proc);
  await sleep(1500);
  trace('restart 2'); await startReplica(2); trace('restarted 2');
  await sleep(1000);
  trace('term 1'); replicas[1].proc.kill('SIGTERM');  // drains: finishes what it has, then exits
  await exited(replicas[1].proc);
  assert.equal(replicas[1].proc.exitCode, 0, 'a drained replica exits cleanly');
  await sleep(500);
  trace('restart 1'); await startReplica(1); trace('restarted 1');
  await sleep(500);
  done = true;
  await Promise.all(loaders);
  ws.close();
  assert.deepEqual(failures, [], `${ok} plans answered`);
  assert.ok(ok > 50, `${ok} plans`);
});
