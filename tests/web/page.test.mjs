// The operator's page in a real browser (Debian's chromium, headless, via playwright-core)
// against a live `drift serve`: the page's answers are checked against the REST API's.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { McapStreamReader } from '@mcap/core';
import { startServer, drift } from './server.mjs';
import { openPageSession, rectangleDiscGap } from './page_session.mjs';

let session, server, browser, page, problems, shot, state, clickWorld, dragWorld, rest, openMap, metric;

before(async () => {
  session = await openPageSession();
  ({ server, browser, page, problems, shot, state, clickWorld, dragWorld, rest, openMap, metric } = session);
});
after(async () => {
  await session?.close();
});

test('the page loads, lists the bundled maps and connects', async () => {
  await page.goto(server.url);
  await page.waitForFunction(() => window.drift?.app.map && window.drift.socket.up);
  const options = await page.$$eval('#map-select option', (os) => os.map((o) => o.value));
  for (const id of ['demo', 'mine_a', 'mine_b']) assert.ok(options.includes(id), `map ${id} listed`);
  assert.match(await page.textContent('#conn-status'), /connected/);
  assert.equal(await page.isDisabled('#btn-plan'), true, 'no plan without start and goal');
  await openMap('mine_a');
  await openMap('demo');
  await shot('01-loaded');
  assert.deepEqual(problems, []);
});

test('click start and goal, the expansion animates, the path and metrics match a REST plan', async () => {
  await page.fill('#anim-speed', '10');  // 1024 cells a frame: about 80 frames on this route
  await page.dispatchEvent('#anim-speed', 'input');
  await clickWorld(4, 11.5);
  await clickWorld(76, 31.5);
  assert.equal(await page.isDisabled('#btn-plan'), false);
  await page.click('#btn-plan');
  // The count grows over several frames, not all at once.
  const seen = new Set();
  for (let i = 0; i < 40 && seen.size < 4; ++i) {
    seen.add(await page.textContent('#search-count'));
    await page.waitForTimeout(50);
  }
  assert.ok(seen.size >= 4, `the search animated: ${[...seen].join(' | ')}`);
  await shot('02-search-animating');
  await page.waitForFunction(() => window.drift.view.scene.smoothed && document.querySelector('#metrics tr'), null, { timeout: 30000 });
  await shot('03-planned');
  const r = await rest('/api/v1/plan', { map: 'demo', start: [4, 11.5], goal: [76, 31.5] });
  assert.equal(await metric('opened'), String(r.counters.opened));
  assert.equal(await metric('closed'), String(r.counters.closed));
  assert.equal(await metric('length_m'), `${r.smoothed_shape.length_m.toFixed(2)} m`);
  assert.equal(await metric('corner_crossings'), '0');
  assert.match(await page.textContent('#search-count'), new RegExp(`opened ${r.counters.opened} · closed ${r.counters.closed}`));
  const drawn = await page.evaluate(() => window.drift.view.scene.smoothed);
  assert.deepEqual(drawn, r.smoothed_path);
});

test('the comparison table shows classic and improved A* side by side', async () => {
  await page.click('#btn-compare');
  await page.waitForSelector('#comparison tbody tr');
  const rows = await page.$$eval('#comparison tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  const row = (label) => rows.find((r) => r[0].startsWith(label));
  const classic = await rest('/api/v1/plan', { map: 'demo', start: [4, 11.5], goal: [76, 31.5],
    options: { heuristic: 'octile', corner_rule: false, width_term: 'off', lambda: 0, smoothing: 'off' } });
  assert.equal(row('search nodes')[1], String(classic.counters.opened));
  assert.equal(row('corner crossings')[1], String(classic.metrics.corner_crossings));
  assert.ok(classic.metrics.corner_crossings > 0, 'classic A* cuts corners on this route');
  assert.equal(row('corner crossings')[2], '0');
  assert.ok(Number(row('mean centre offset')[2]) < Number(row('mean centre offset')[1]), 'improved nearer the centre');
  await shot('04-comparison');
});

test('the roadway graph layer draws the server\'s junctions, dead ends and segments', async () => {
  await page.click('#layers summary');
  await page.check('#layers input[data-layer="graph"]');
  await page.waitForFunction(() => window.drift.view.scene.graph);
  const shown = await page.evaluate(() => {
    const g = window.drift.view.scene.graph;
    return { junctions: g.junctions, dead_ends: g.dead_ends, edges: g.edges, features: g.features.length };
  });
  const served = await rest('/api/v1/maps/demo/graph');
  assert.deepEqual(shown, { junctions: served.junctions, dead_ends: served.dead_ends, edges: served.edges, features: served.features.length });
  assert.ok(served.junctions >= 5 && served.dead_ends >= 5, JSON.stringify(shown));
  assert.match(await page.textContent('#message'), /Roadway graph: \d+ junctions, \d+ dead ends, \d+ segments/);
  await shot('04b-roadway-graph');
  await page.uncheck('#layers input[data-layer="graph"]');
  await page.click('#layers summary');  // closed again: the panels below stay where the other tests find them
});

test('the roadway width layer colours the free cells by the server\'s DWID layer', async () => {
  await page.click('#layers summary');
  await page.check('#layers input[data-layer="width"]');
  await page.waitForFunction(() => window.drift.view.widthCanvas);
  // The server's layer, read here by the test itself: bytes 40.. after the 'DWID' header.
  const served = new Uint8Array(await (await fetch(server.url + 'api/v1/maps/demo/grid?format=width')).arrayBuffer());
  assert.equal(String.fromCharCode(...served.subarray(0, 4)), 'DWID');
  const cells = served.subarray(40);
  const shown = await page.evaluate(() => {
    const v = window.drift.view, { width: w, height: h } = v.map;
    const a = v.widthCanvas.getContext('2d').getImageData(0, 0, w, h).data, cells = window.drift.app.widthCells;
    let sum = 0, coloured = 0, mismatched = 0;
    for (let i = 0; i < cells.length; ++i) {
      sum = (sum * 31 + cells[i]) >>> 0;
      const x = i % w, y = h - 1 - Math.floor(i / w);  // bottom row first; the canvas from the top
      const alpha = a[(y * w + x) * 4 + 3];
      coloured += alpha > 0;
      mismatched += (alpha > 0) !== (cells[i] !== 255);
    }
    return { length: cells.length, sum, coloured, mismatched };
  });
  let sum = 0, free = 0;
  for (const c of cells) { sum = (sum * 31 + c) >>> 0; free += c !== 255; }
  assert.deepEqual({ length: shown.length, sum: shown.sum }, { length: cells.length, sum });
  assert.equal(shown.mismatched, 0, 'a pixel is coloured exactly where the cell is free');
  assert.equal(shown.coloured, free);
  await shot('04c-roadway-width');
  await page.uncheck('#layers input[data-layer="width"]');
  await page.click('#layers summary');
});

test('the simulation runs to done', async () => {
  await page.fill('#sim-speed', '50');
  await page.click('#btn-sim');
  await page.waitForFunction(() => window.drift.ui.state === 'simulating');
  await page.waitForTimeout(300);
  await shot('05-simulating');
  await page.waitForFunction(() => window.drift.ui.state === 'planned' && document.querySelector('#run-metrics tr'), null, { timeout: 60000 });
  assert.equal((await page.textContent('#run-metrics tr[data-key="status"] td:last-child')).trim(), 'reached');
  const frames = await page.evaluate(() => window.drift.app.frames.length);
  assert.ok(frames > 500, `${frames} frames`);
  await shot('06-run-done');
});

test('the page shows its Foxglove URL, and Export run (MCAP) downloads the run as MCAP', async () => {
  assert.equal(await page.inputValue('#foxglove-url'), `ws://127.0.0.1:${server.port}/api/v1/foxglove`);
  assert.match(await page.textContent('#foxglove-topics'), /^\/session\/\d+\/$/);
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), page.click('#btn-export-mcap')]);
  assert.match(download.suggestedFilename(), /^drift-run-[0-9a-f]{16}\.mcap$/);
  const bytes = readFileSync(await download.path());
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const topics = new Map();
  let robot = 0;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === 'Channel') topics.set(r.id, r.topic);
    if (r.type === 'Message' && topics.get(r.channelId).endsWith('/robot')) ++robot;
  }
  assert.ok(stream.done());
  // The same inputs simulated again: a robot pose for every step of the page's run (the page
  // itself may have seen fewer frames: the socket merges them for a slow reader).
  assert.equal(robot, await page.evaluate(() => window.drift.app.frames.at(-1).step + 1));  // steps count from 0
});

test('a moving obstacle added during a run is avoided', async () => {
  await page.fill('#sim-speed', '3');
  await page.click('#btn-sim');
  await page.waitForFunction(() => window.drift.app.frames.length > 20);
  // A miner walking head-on along the route, 20 m ahead of the robot, keeping 0.8 m to their right.
  const [p, q] = await page.evaluate(() => {
    const route = window.drift.view.scene.smoothed, pose = window.drift.view.scene.robot;
    let best = 0;
    route.forEach((pt, i) => { if (Math.hypot(pt[0] - pose.x, pt[1] - pose.y) < Math.hypot(route[best][0] - pose.x, route[best][1] - pose.y)) best = i; });
    let s = 0, i = best;
    while (i + 1 < route.length && s < 20) { s += Math.hypot(route[i + 1][0] - route[i][0], route[i + 1][1] - route[i][1]); ++i; }
    const a = route[i], b = route[Math.max(0, i - 12)], d = Math.hypot(b[0] - a[0], b[1] - a[1]);
    const tx = (b[0] - a[0]) / d, ty = (b[1] - a[1]) / d;  // towards the robot
    const p = [a[0] - ty * 0.8, a[1] + tx * 0.8];          // the miner's right
    return [p, [p[0] + tx, p[1] + ty]];
  });
  await page.check('input[name=tool][value=moving]');
  const towards = [p[0] + (q[0] - p[0]) * 1.2, p[1] + (q[1] - p[1]) * 1.2];
  await dragWorld(p, towards);  // a 1.2 m arrow is 0.6 m/s towards the robot
  await page.waitForFunction(() => window.drift.app.frames.at(-1).moving?.length === 1, null, { timeout: 10000 });
  await page.waitForTimeout(1500);
  await shot('07-moving-obstacle');
  await page.fill('#sim-speed', '50');
  await page.dispatchEvent('#sim-speed', 'change');
  await page.waitForFunction(() => window.drift.ui.state === 'planned', null, { timeout: 60000 });
  assert.equal((await page.textContent('#run-metrics tr[data-key="status"] td:last-child')).trim(), 'reached');
  // From the frames: the chassis never touched the obstacle, which did come its way.
  const { frames, footprint } = await page.evaluate(() => ({ frames: window.drift.app.frames, footprint: window.drift.view.scene.footprint }));
  assert.equal(footprint.type, 'rectangle');
  let least = Infinity, gapMin = Infinity;
  for (const f of frames) {
    gapMin = Math.min(gapMin, f.min_gap);
    for (const m of f.moving || []) least = Math.min(least, rectangleDiscGap(footprint, f.pose, m.position, m.radius));
  }
  assert.ok(least > 0 && least < 3, `closest approach to the miner ${least} m`);
  assert.ok(gapMin > 0, `least gap ${gapMin} m`);
  await page.check('input[name=tool][value=route]');
  await shot('08-avoided');
});

test('the static obstacle tool adds a disc on a click and a box on a drag', async () => {
  await openMap('demo');
  await page.check('input[name=tool][value=static]');
  await clickWorld(30, 11.5);
  await dragWorld([40, 10], [43, 13]);
  const { statics, draft } = await page.evaluate(() => ({ statics: window.drift.app.statics, draft: window.drift.view.scene.draft }));
  assert.equal(draft, null);
  assert.equal(statics.length, 2);
  const near = (p, q) => Math.hypot(p[0] - q[0], p[1] - q[1]) < 0.2;  // a pixel or two of the view
  assert.equal(statics[0].radius, 0.5);
  assert.ok(near(statics[0].circle, [30, 11.5]), JSON.stringify(statics[0]));
  assert.equal(statics[1].polygon.length, 4);
  [[40, 10], [43, 10], [43, 13], [40, 13]].forEach((q, i) => assert.ok(near(statics[1].polygon[i], q), JSON.stringify(statics[1])));
  await page.check('input[name=tool][value=route]');
  assert.deepEqual(problems, []);
});

test('a start where the chassis does not fit is refused, and the footprint set in the panel plans and drives', async () => {
  await openMap('demo');
  // Nothing left from the tests before (the obstacle tool's obstacles, a start and goal).
  await page.click('#btn-clear');
  await page.check('input[name=tool][value=route]');
  // 0.35 m from the roadway's lower wall, facing along it: a free cell, but the 0.6 m-wide
  // body with its 5 cm margin does not fit.
  const where = await rest('/api/v1/fits', { map: 'demo', pose: [4, 9.75, 0] });
  assert.equal(where.fits, false);
  await page.waitForFunction(() => window.drift.ui.enabled('route-tool'));
  await clickWorld(4, 9.75);
  // Seen once to time out in a cold run of the test command (not again in five runs, two
  // under load): on a timeout, say what the page showed.
  await page.waitForFunction(() => /does not fit/.test(document.querySelector('#message').textContent) && !window.drift.app.start,
    null, { timeout: 10000 }).catch(async (e) => {
    const seen = await page.evaluate(() => ({ message: document.querySelector('#message').textContent, start: window.drift.app.start,
      goal: window.drift.app.goal, state: window.drift.ui.state }));
    throw new Error(`${e.message}: the page showed ${JSON.stringify(seen)}`);
  });
  await shot('13-start-refused');
  // The paper's disc, set in the chassis panel, is what the server plans and drives.
  await page.click('#chassis summary');
  await page.selectOption('#robot-shape', 'circle');
  await page.fill('#robot-radius', '0.6');
  await page.dispatchEvent('#robot-radius', 'change');
  await clickWorld(4, 11.5);
  await clickWorld(76, 31.5);
  await page.waitForTimeout(300);
  await page.click('#btn-plan');
  await page.waitForFunction(() => window.drift.ui.state === 'planned' && document.querySelector('#metrics tr'), null, { timeout: 30000 });
  const disc = await rest('/api/v1/plan', { map: 'demo', start: [4, 11.5], goal: [76, 31.5], robot: { footprint: { type: 'circle', radius: 0.6 } } });
  assert.equal(await metric('opened'), String(disc.counters.opened));
  const rect = await rest('/api/v1/plan', { map: 'demo', start: [4, 11.5], goal: [76, 31.5] });
  assert.notEqual(disc.counters.opened, rect.counters.opened, 'the footprint changes the search');
  await page.selectOption('#robot-shape', 'rectangle');
  await page.dispatchEvent('#robot-shape', 'change');
  // A run from a start facing away from the route: the chassis turns or backs, and the plot's
  // speed axis reaches below zero.
  await page.fill('#sim-speed', '50');
  await page.evaluate(() => { window.drift.app.start[2] = Math.PI; });
  await page.click('#btn-sim');
  await page.waitForFunction(() => window.drift.ui.state === 'planned' && document.querySelector('#run-metrics tr'), null, { timeout: 60000 });
  assert.equal((await page.textContent('#run-metrics tr[data-key="status"] td:last-child')).trim(), 'reached');
  const drawn = await page.evaluate(() => window.drift.view.scene.footprint);
  assert.equal(drawn.type, 'rectangle');
  assert.equal(drawn.length, 1);
  assert.equal(drawn.width, 0.6);
  // Facing away at the start, it had to turn on the spot (or back up) before it could go.
  const first = await page.evaluate(() => window.drift.app.frames.slice(0, 40).map((f) => [f.v, f.w]));
  assert.ok(first.some(([v, w]) => Math.abs(v) < 0.05 && Math.abs(w) > 0.3) || first.some(([v]) => v < -0.05), JSON.stringify(first.slice(0, 10)));
  await page.evaluate(() => {
    const f = window.drift.app.frames[30].pose, v = window.drift.view;
    v.cx = f.x; v.cy = f.y; v.scale *= 8; window.drift.view.scene.robot = f; v.redraw();
  });
  await shot('14-chassis-close-up');
  assert.deepEqual(problems, []);
});

test('a generated cloud uploads, its import reaches 100 % and the new map opens', async () => {
  const cloud = path.join(server.dataDir, 'scan_small.pcd');
  execFileSync(drift, ['generate', '--cloud', cloud, '--size', '30x20', '--seed', '3', '--encoding', 'binary']);
  const progress = [];
  await page.exposeFunction('recordProgress', (v) => progress.push(v));
  await page.evaluate(() => new MutationObserver(() => window.recordProgress(document.querySelector('#upload-text').textContent))
    .observe(document.querySelector('#upload-text'), { childList: true, characterData: true, subtree: true }));
  await page.setInputFiles('#upload-input', cloud);
  await page.waitForFunction(() => window.drift.app.map?.id === 'scan_small', null, { timeout: 60000 });
  assert.equal(await page.textContent('#upload-text'), 'done 100 %');
  assert.equal(await page.$eval('#upload-progress', (e) => e.value), 1);
  assert.ok(progress.some((t) => t.startsWith('sending')), progress.join(' | '));
  assert.ok(progress.some((t) => t.startsWith('import')), progress.join(' | '));
  const maps = await rest('/api/v1/maps');
  assert.ok(maps.maps.some((m) => m.id === 'scan_small'));
  // The import's report: the file read in chunks, the axis found, the stages, and the
  // ground's height drawn.
  assert.equal(await page.$eval('#import-report', (e) => e.hidden), false);
  assert.match(await page.textContent('#import-table'), /read\s*in chunks/);
  assert.match(await page.textContent('#import-table'), /up axis\s*\+z \(found\)/);
  assert.match(await page.textContent('#import-table'), /stage raster/);
  assert.equal(await page.$eval('#import-ground', (e) => e.hidden), false);
  assert.ok(await page.$eval('#import-ground', (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let lit = 0;
    for (let i = 0; i < d.length; i += 4) lit += d[i] > 30 ? 1 : 0;
    return lit > 20;
  }), 'the ground preview draws the floor');
  await shot('09-uploaded-map');
});

test('a corrupt file is rejected with the server\'s message', async () => {
  const bad = path.join(server.dataDir, 'broken.pcd');
  writeFileSync(bad, '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\nthis is not a point cloud\n');
  await page.setInputFiles('#upload-input', bad);
  await page.waitForFunction(() => /Upload rejected/.test(document.querySelector('#message').textContent) && !document.querySelector('#message').hidden,
    null, { timeout: 30000 });
  assert.match(await page.textContent('#message'), /Upload rejected: .+/);
  await shot('10-rejected');
  const maps = await rest('/api/v1/maps');
  assert.ok(!maps.maps.some((m) => m.id === 'broken'), 'nothing of the corrupt file is listed');
  assert.deepEqual(await page.evaluate(() => window.drift.ui.state), 'editing');
});

test('the page says so when the socket drops, and reconnects', async () => {
  await page.evaluate(() => window.drift.socket.drop());
  await page.waitForFunction(() => /lost|unreachable/.test(document.querySelector('#conn-status').textContent));
  await page.waitForFunction(() => document.querySelector('#conn-status').textContent === 'connected', null, { timeout: 15000 });
  assert.deepEqual(problems, []);
});

test('the page asks for the API token when the server answers 401', async () => {
  const guarded = await startServer(['--token', 'open-sesame']);
  const p = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  try {
    p.on('dialog', (d) => d.dismiss());
    await p.goto(guarded.url);
    await p.waitForSelector('#token-dialog[open]');
    await p.fill('#token-input', 'open-sesame');
    await p.click('#token-dialog button');
    await p.waitForFunction(() => window.drift?.app.map?.id === 'demo', null, { timeout: 15000 });
    await p.waitForFunction(() => document.querySelector('#conn-status').textContent === 'connected', null, { timeout: 15000 });
  } finally {
    await p.close();
    await guarded.stop();
  }
});
