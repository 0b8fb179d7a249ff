// The page on a whole mine level: `drift generate --mine-level` makes a 2 km x 1 km level
// (at 0.2 m: 10000 x 5000 cells, 50 M), which the page draws from the server's tiles. It
// opens fetching only the tiles in view (checked against the browser's own requests and the
// test's own tile geometry), a plan across it is drawn, and the frame rate while panning
// and zooming is reported.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { drift, artifacts } from './server.mjs';
import { openPageSession, frameRate } from './page_session.mjs';

let session, server, page, problems, shot, clickWorld, frameTimes, mapsDir, info;
const tileRequests = [];  // "z/x/y", as the browser asked for them

// The view's world rectangle and the tiles of level z that meet it, by the test's own
// geometry: a level-z pixel is 2^(levels-1-z) cells, a tile 256 pixels, rows from the top.
async function viewRect() {
  return page.evaluate(() => {
    const v = window.drift.view;
    return { cx: v.cx, cy: v.cy, scale: v.scale, w: v.canvas.width, h: v.canvas.height };
  });
}
function levelFor(scale) {
  const L = info.tiles.levels, k = Math.floor(Math.log2(1 / (info.resolution * scale)));
  return L - 1 - Math.min(L - 1, Math.max(0, k));
}
function tilesMeeting(z, v) {
  const b = 2 ** (info.tiles.levels - 1 - z), side = 256 * b * info.resolution;  // metres a tile
  const top = info.origin[1] + info.height * info.resolution;
  const x0 = v.cx - v.w / 2 / v.scale, x1 = v.cx + v.w / 2 / v.scale, y0 = v.cy - v.h / 2 / v.scale, y1 = v.cy + v.h / 2 / v.scale;
  const out = new Set();
  const cols = Math.ceil(info.width / b / 256), rows = Math.ceil(info.height / b / 256);
  for (let ty = 0; ty < rows; ++ty) {
    for (let tx = 0; tx < cols; ++tx) {
      const l = info.origin[0] + tx * side, r = Math.min(l + side, info.origin[0] + info.width * info.resolution);
      const t = top - ty * side, bt = Math.max(t - side, info.origin[1]);
      if (r > x0 && l < x1 && t > y0 && bt < y1) out.add(`${z}/${tx}/${ty}`);
    }
  }
  return out;
}
const settled = () => page.waitForFunction(() => {
  const t = window.drift.view.tiles;
  return t && t.loading.size === 0 && t.queue.length === 0 && !window.drift.view.dirty;
}, null, { timeout: 60000 });
async function setView(cx, cy, scale) {
  await page.evaluate(([cx, cy, scale]) => { const v = window.drift.view; v.cx = cx; v.cy = cy; v.scale = scale; v.redraw(); }, [cx, cy, scale]);
  await settled();
}

before(async () => {
  mapsDir = mkdtempSync(path.join(tmpdir(), 'drift-level-'));
  execFileSync(drift, ['generate', '--mine-level', '--size', '2000x1000', '--resolution', '0.2', '--image', 'png',
    '-o', path.join(mapsDir, 'level2km.yaml')]);
  session = await openPageSession({ mapsDir });
  ({ server, page, problems, shot, clickWorld, frameTimes } = session);
  page.on('request', (r) => {
    const m = /\/api\/v1\/maps\/level2km\/tiles\/(\d+\/\d+\/\d+)\.png$/.exec(new URL(r.url()).pathname);
    if (m) tileRequests.push(m[1]);
    if (/\/level2km\/(image|grid)/.test(r.url())) problems.push(`the whole map was fetched: ${r.url()}`);
  });
  info = await (await fetch(server.url + 'api/v1/maps/level2km')).json();
});
after(async () => {
  await session?.close();
  if (mapsDir) rmSync(mapsDir, { recursive: true, force: true });
});

test('the 2 km level opens with only the tiles in view fetched', async () => {
  assert.equal(info.width, 10000);
  assert.equal(info.tiles.levels, 7);
  await page.goto(server.url + '?map=level2km');
  await page.waitForFunction(() => window.drift.app.map?.id === 'level2km' && window.drift.ui.state === 'editing', null, { timeout: 60000 });
  await settled();
  assert.match(await page.textContent('#map-info'), /10000×5000 cells \(drawn from tiles\)/);
  const fit = await viewRect();
  const zFit = levelFor(fit.scale);
  assert.deepEqual(new Set(tileRequests), new Set(['0/0/0', ...tilesMeeting(zFit, fit)]));
  await shot('20-level-2km-open');
  // Zoomed in to a panel, a pixel a cell: only the few tiles in view of the finest level's 800.
  tileRequests.length = 0;
  await setView(1010, 500, 8);
  const near = await viewRect();
  assert.equal(levelFor(near.scale), 6);
  const wanted = tilesMeeting(6, near);
  assert.deepEqual(new Set(tileRequests), wanted);
  assert.equal(tileRequests.length, wanted.size, 'no tile asked for twice');
  assert.ok(wanted.size <= 12, `${wanted.size} tiles in view`);
  console.log(`tiles fetched: ${new Set(tileRequests).size} at a pixel a cell (of 800 at that level), ` +
    `${tilesMeeting(zFit, fit).size + 1} to open the level whole`);
  await shot('21-level-2km-panel');
  assert.deepEqual(problems, []);
});

test('a plan across the 2 km level is drawn', async () => {
  // The two dead ends of the roadway graph farthest apart, where the chassis fits.
  const graph = await (await fetch(server.url + 'api/v1/maps/level2km/graph')).json();
  const ends = graph.features.filter((f) => f.geometry.type === 'Point' && f.properties.kind === 'dead_end' && f.properties.clearance_m >= 1.5)
    .map((f) => f.geometry.coordinates);
  let pair = null, far = 0;
  for (const a of ends) for (const b of ends) { const d = Math.hypot(a[0] - b[0], a[1] - b[1]); if (d > far) { far = d; pair = [a, b]; } }
  assert.ok(far > 1500, `dead ends ${far.toFixed(0)} m apart`);
  await page.check('input[name=tool][value=route]');
  for (const p of pair) {
    await setView(p[0], p[1], 20);
    await clickWorld(p[0], p[1]);
  }
  await page.waitForFunction(() => window.drift.app.goal && !document.querySelector('#btn-plan').disabled, null, { timeout: 30000 });
  await page.evaluate(() => window.drift.view.fit());
  await settled();
  await page.click('#btn-plan');
  await page.waitForFunction(() => ['animating', 'planned'].includes(window.drift.ui.state), null, { timeout: 60000 });
  // The search animates on the tiled map too, in a layer of a pixel per 4 x 4 cells (50 M
  // cells: 3.1 M pixels): at least one coloured pixel per 16 cells shown.
  await page.waitForFunction(() => window.drift.player.shown.opened > 20000, null, { timeout: 60000 });
  const search = await page.evaluate(() => {
    const v = window.drift.view, c = v.searchCanvas;
    v.flushSearch();
    const a = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let coloured = 0;
    for (let i = 3; i < a.length; i += 4) coloured += a[i] > 0;
    return { shift: v.searchShift, width: c.width, height: c.height, coloured, shown: window.drift.player.shown.opened + window.drift.player.shown.closed };
  });
  assert.equal(search.shift, 2);
  assert.deepEqual([search.width, search.height], [2500, 1250]);
  assert.ok(search.coloured >= search.shown / 16 / 2 && search.coloured <= search.shown, JSON.stringify(search));
  await shot('22a-level-2km-searching');
  if (await page.isEnabled('#btn-anim-skip')) await page.click('#btn-anim-skip');
  await page.waitForFunction(() => window.drift.view.scene.smoothed && window.drift.ui.state === 'planned', null, { timeout: 120000 });
  await settled();
  const { start, goal, plan } = await page.evaluate(() => ({ start: window.drift.app.start, goal: window.drift.app.goal, plan: window.drift.app.plan }));
  assert.equal(plan.status, 'found');
  assert.equal(plan.search_mode, 'hierarchical');
  const r = await (await fetch(server.url + 'api/v1/plan', { method: 'POST', body: JSON.stringify({ map: 'level2km', start: start.slice(0, 2), goal }) })).json();
  assert.equal(r.status, 'found');
  assert.ok(Math.abs(plan.length_m - r.length_m) / r.length_m < 0.01, `page ${plan.length_m} m, REST ${r.length_m} m`);
  // Drawn: the canvas holds the smoothed path's colour at its points (sampled off the start and goal).
  const hits = await page.evaluate(() => {
    const v = window.drift.view, ctx = v.canvas.getContext('2d'), pts = v.scene.smoothed;
    let hit = 0, tried = 0;
    for (let i = 5; i < pts.length - 5; i += Math.max(1, Math.floor(pts.length / 60))) {
      const [sx, sy] = v.toScreen(pts[i][0], pts[i][1]);
      const d = ctx.getImageData(Math.round(sx), Math.round(sy), 1, 1).data;
      ++tried;
      if (Math.abs(d[0] - 0x4f) < 40 && Math.abs(d[1] - 0xb3) < 40 && d[2] > 200) ++hit;
    }
    return { hit, tried };
  });
  assert.ok(hits.hit >= hits.tried * 0.8, `path colour at ${hits.hit} of ${hits.tried} points`);
  console.log(`plan across the level: ${plan.length_m.toFixed(0)} m (${plan.search_mode}), REST ${r.length_m.toFixed(0)} m`);
  await shot('22-level-2km-planned');
  assert.deepEqual(problems, []);
});

test('frame rate on the 2 km level while panning and zooming', async () => {
  await setView(1000, 500, 1.5);
  const box = await page.locator('#view').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  const panning = frameTimes(4000);
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 0; i < 80; ++i) { await page.mouse.move(cx - i * 6, cy - i * 2); await page.waitForTimeout(40); }
  await page.mouse.up();
  const pan = await panning;
  const zooming = frameTimes(3000);
  for (let i = 0; i < 30; ++i) { await page.mouse.wheel(0, i < 15 ? -120 : 120); await page.waitForTimeout(80); }
  const zoom = await zooming;
  await settled();
  const fetched = await page.evaluate(() => window.drift.view.tiles.fetched.length);
  const result = { panning: frameRate(pan), zooming: frameRate(zoom), tiles_fetched: fetched };
  writeFileSync(path.join(artifacts, 'fps_level2km.json'), JSON.stringify(result, null, 1));
  console.log(`frame rate on the 2 km level: panning median ${result.panning.median.toFixed(1)} / p5 ${result.panning.p5.toFixed(1)} fps; ` +
    `zooming median ${result.zooming.median.toFixed(1)} / p5 ${result.zooming.p5.toFixed(1)} fps; ${fetched} tiles fetched in all`);
  assert.ok(result.panning.frames > 10 && result.zooming.frames > 10, 'the page kept drawing');
  assert.equal(await page.evaluate(() => window.drift.view.tiles.failed), 0);
  await shot('23-level-2km-after-pan-zoom');
  assert.deepEqual(problems, []);
});
