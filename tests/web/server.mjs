// Starts `drift serve` on a free loopback port for the browser tests, with a fresh data
// directory, and stops it afterwards.
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const drift = process.env.DRIFT_BINARY || path.join(repo, 'build/release/server/drift');
export const artifacts = path.join(repo, 'build/web-artifacts');

export function chromiumPath() {
  for (const p of [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'])
    if (p) { try { execFileSync(p, ['--version'], { stdio: 'ignore' }); return p; } catch { /* next */ } }
  throw new Error('no chromium found: install the Debian package chromium (scripts/install-deps.sh does)');
}

export async function startServer(extra = [], { mapsDir = path.join(repo, 'maps') } = {}) {
  const dataDir = mkdtempSync(path.join(tmpdir(), 'drift-web-'));
  const proc = spawn(drift, ['serve', '--port', '0', '--data-dir', dataDir, '--maps-dir', mapsDir,
    '--web-dir', path.join(repo, 'web'), '--quiet', ...extra], { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  const port = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('drift serve did not start: ' + log)), 20000);
    proc.stderr.on('data', (d) => {
      log += d;
      const m = /listening on http:\/\/[^:]+:(\d+)\//.exec(log);
      if (m) { clearTimeout(timer); resolve(Number(m[1])); }
    });
    proc.on('exit', (code) => reject(new Error(`drift serve exited (${code}): ${log}`)));
  });
  return {
    port, dataDir, pid: proc.pid, url: `http://127.0.0.1:${port}/`,
    async stop() {
      proc.kill('SIGTERM');
      await new Promise((r) => (proc.exitCode !== null ? r() : proc.on('exit', r)));
      rmSync(dataDir, { recursive: true, force: true });
    },
  };
}
