// One page of the operator's UI against its own `drift serve` (a fresh data directory), and
// the tests' ways of driving it in world coordinates: shared by the page's test files, which
// node runs at the same time.
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { startServer, chromiumPath, artifacts } from './server.mjs';

// serverOptions: startServer's (a maps directory of the test's own).
export async function openPageSession(serverOptions = {}) {
  mkdirSync(artifacts, { recursive: true });
  const server = await startServer([], serverOptions);
  const browser = await chromium.launch({ executablePath: chromiumPath(), args: ['--no-sandbox'] });
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
  const problems = [];  // console errors and uncaught exceptions of the page
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`exception: ${e.message}`));
  return {
    server, browser, page, problems,
    shot: (name) => page.screenshot({ path: path.join(artifacts, `${name}.png`) }),
    state: () => page.evaluate(() => window.drift.ui.state),
    async clickWorld(x, y, button) {
      const [cx, cy] = await page.evaluate(([x, y]) => window.drift.view.clientOf(x, y), [x, y]);
      await page.mouse.click(cx, cy, button ? { button } : undefined);
    },
    async dragWorld(a, b) {
      const [ax, ay] = await page.evaluate(([x, y]) => window.drift.view.clientOf(x, y), a);
      const [bx, by] = await page.evaluate(([x, y]) => window.drift.view.clientOf(x, y), b);
      await page.mouse.move(ax, ay);
      await page.mouse.down();
      await page.mouse.move((ax + bx) / 2, (ay + by) / 2);
      await page.mouse.move(bx, by);
      await page.mouse.up();
    },
    async rest(pathname, body) {
      const res = await fetch(server.url + pathname.slice(1), body ? { method: 'POST', body: JSON.stringify(body) } : undefined);
      return res.json();
    },
    async openMap(id) {
      await page.selectOption('#map-select', id);
      await page.waitForFunction((id) => window.drift.app.map?.id === id && window.drift.ui.state === 'editing', id);
    },
    // The times of the animation frames the page draws over ms milliseconds.
    frameTimes: (ms) => page.evaluate((ms) => new Promise((resolve) => {
      const t = [];
      const tick = (now) => { t.push(now); if (now - t[0] < ms) requestAnimationFrame(tick); else resolve(t); };
      requestAnimationFrame(tick);
    }), ms),
    metric: async (key) => (await page.textContent(`#metrics tr[data-key="${key}"] td:last-child`)).trim(),
    async close() {
      await browser.close();
      await server.stop();
    },
  };
}

// The gap between a rectangle footprint at a pose and a disc, in the rectangle's frame (the
// test's own geometry).
export function rectangleDiscGap(f, pose, centre, radius) {
  const c = Math.cos(pose.theta), s = Math.sin(pose.theta), dx = centre[0] - pose.x, dy = centre[1] - pose.y;
  const u = Math.abs(dx * c + dy * s + (f.offset || 0)) - f.length / 2, v = Math.abs(-dx * s + dy * c) - f.width / 2;
  return Math.hypot(Math.max(0, u), Math.max(0, v)) - radius;
}

// Frame rates from frame times: how many, the median and the 5th percentile [fps].
export function frameRate(t) {
  const rates = t.slice(1).map((x, i) => 1000 / (x - t[i])).sort((a, b) => a - b);
  return { frames: rates.length, median: rates[Math.floor(rates.length / 2)], p5: rates[Math.floor(rates.length * 0.05)] };
}
