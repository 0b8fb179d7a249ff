// Replicas of `drift serve` on one data folder behind real nginx, configured by the nginx
// block of docs/deploy.md (with this run's ports): for tests/deploy and bench/replicas.mjs.
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { drift, repo } from '../web/server.mjs';

export { repo };

// nginx from Debian; installed when missing and this runs as root.
export function nginxBinary() {
  for (const p of ['/usr/sbin/nginx', '/usr/bin/nginx']) {
    try { execFileSync(p, ['-v'], { stdio: 'ignore' }); return p; } catch { /* next */ }
  }
  if (process.getuid?.() === 0) {
    execFileSync('apt-get', ['install', '-y', '-q', '--no-install-recommends', 'nginx'],
      { stdio: 'ignore', env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' } });
    return '/usr/sbin/nginx';
  }
  throw new Error('nginx is missing: apt-get install nginx');
}

export const freePort = () => new Promise((resolve) => {
  const s = net.createServer().listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
});
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
export const exited = (proc) => new Promise((r) => (proc.exitCode !== null || proc.signalCode !== null ? r() : proc.once('exit', r)));

export async function until(what, fn, ms = 5000) {
  const end = Date.now() + ms;
  for (;;) {
    if (await fn()) return;
    if (Date.now() > end) throw new Error('timed out: ' + what);
    await sleep(20);
  }
}

// `count` replicas (ports found free) and nginx in front of the first `upstreams` of them.
export async function startCluster({ count = 3, upstreams = count } = {}) {
  const dir = mkdtempSync(path.join(tmpdir(), 'drift-deploy-'));
  const dataDir = path.join(dir, 'data');
  const replicas = [];
  for (let i = 0; i < count; ++i) replicas.push({ port: await freePort(), proc: null });

  const start = (i) => {
    const proc = spawn(drift, ['serve', '--port', String(replicas[i].port), '--data-dir', dataDir,
      '--maps-dir', path.join(repo, 'maps'), '--web-dir', path.join(repo, 'web'), '--drain-seconds', '1', '--quiet'],
    { stdio: ['ignore', 'ignore', 'pipe'] });
    replicas[i].proc = proc;
    let log = '';
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error('replica did not start: ' + log)), 20000);
      proc.stderr.on('data', (d) => { log += d; if (/listening on/.test(log)) { clearTimeout(timer); resolve(); } });
      proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`replica exited (${code}): ${log}`)); });
    });
  };
  await Promise.all(replicas.map((_, i) => start(i)));

  // The documented block, its three servers mapped onto this run's replicas.
  const doc = readFileSync(path.join(repo, 'docs/deploy.md'), 'utf8');
  let block = /```nginx\n([\s\S]*?)```/.exec(doc)[1];
  const documented = [8081, 8082, 8083];
  const keep = documented.slice(0, upstreams);
  block = block.split('\n').filter((line) => !documented.slice(upstreams).some((p) => line.includes(`127.0.0.1:${p} `))).join('\n');
  keep.forEach((p, i) => { block = block.replaceAll(`127.0.0.1:${p}`, `127.0.0.1:${replicas[i].port}`); });
  const port = await freePort();
  block = block.replace('listen 8080;', `listen 127.0.0.1:${port};`);
  const t = path.join(dir, 'nginx');
  mkdirSync(t, { recursive: true });
  const conf = path.join(dir, 'nginx.conf');
  writeFileSync(conf, `daemon off;\nworker_processes 1;\nerror_log ${t}/error.log warn;\npid ${t}/nginx.pid;\n` +
    `${process.getuid?.() === 0 ? 'user root;\n' : ''}events { worker_connections 1024; }\nhttp {\n  access_log off;\n` +
    `  client_body_temp_path ${t}/body;\n  proxy_temp_path ${t}/proxy;\n  fastcgi_temp_path ${t}/fastcgi;\n` +
    `  uwsgi_temp_path ${t}/uwsgi;\n  scgi_temp_path ${t}/scgi;\n${block}\n}\n`);
  const nginx = spawn(nginxBinary(), ['-p', t, '-c', conf], { stdio: ['ignore', 'ignore', 'pipe'] });
  const front = `http://127.0.0.1:${port}`;
  await until('nginx', async () => { try { return (await fetch(front + '/api/v1/health')).ok; } catch { return false; } }, 10000);

  return {
    replicas, front, nginx,
    direct: (i) => `http://127.0.0.1:${replicas[i].port}`,
    start,
    async stop() {
      nginx.kill('SIGTERM');
      for (const r of replicas) r.proc?.kill('SIGTERM');
      await Promise.all([nginx, ...replicas.map((r) => r.proc)].filter(Boolean).map(exited));
      rmSync(dir, { recursive: true, force: true });
    },
  };
}
