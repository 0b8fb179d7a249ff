// The page on mine_b, beside page.test.mjs (node runs the files at the same time): the frame
// rate while a large search animates and a simulation shows its candidates, and the "Miner
// head-on" demonstration on the route it names.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { artifacts } from './server.mjs';
import { openPageSession, rectangleDiscGap, frameRate } from './page_session.mjs';

let session, server, page, problems, shot, clickWorld, openMap, frameTimes;

before(async () => {
  session = await openPageSession();
  ({ server, page, problems, shot, clickWorld, openMap, frameTimes } = session);
  await page.goto(server.url);
  await page.waitForFunction(() => window.drift?.app.map && window.drift.socket.up);
});
after(async () => {
  await session?.close();
});

test('frame rate while a large search animates and while a simulation shows candidates', async () => {
  await page.check('input[name=tool][value=route]');
  await openMap('mine_b');
  await page.fill('#anim-speed', '11');
  await page.dispatchEvent('#anim-speed', 'input');
  await clickWorld(4.05, 12.55);
  await clickWorld(195.95, 82.05);
  await page.click('#btn-plan');
  await page.waitForFunction(() => window.drift.player.shown.opened > 0);
  const search = await frameTimes(3000);
  const searchAnimated = await page.evaluate(() => !window.drift.player.complete);
  await shot('11-mine-b-search');
  await page.click('#btn-anim-skip');
  await page.waitForFunction(() => window.drift.ui.state === 'planned');
  await page.fill('#sim-speed', '2');
  await page.click('#btn-sim');
  await page.waitForFunction(() => window.drift.app.frames.length > 5 && window.drift.view.scene.candidates);
  const sim = await frameTimes(4000);
  await shot('12-mine-b-simulation');
  await page.click('#btn-stop');
  await page.waitForFunction(() => window.drift.ui.state === 'planned');
  const result = { search: frameRate(search), search_still_animating_after: searchAnimated, simulation: frameRate(sim) };
  writeFileSync(path.join(artifacts, 'fps.json'), JSON.stringify(result, null, 1));
  console.log(`frame rate: search animation median ${result.search.median.toFixed(1)} / p5 ${result.search.p5.toFixed(1)} fps; ` +
    `simulation with candidates median ${result.simulation.median.toFixed(1)} / p5 ${result.simulation.p5.toFixed(1)} fps`);
  assert.ok(result.search.frames > 10 && result.simulation.frames > 10, 'the page kept drawing');
  assert.deepEqual(problems, []);
});

test('Miner head-on on mine_b: the miner keeps to the roadway, meets the robot, and there is no contact', async () => {
  await page.check('input[name=tool][value=route]');
  await openMap('mine_b');
  await clickWorld(4.05, 12.55);
  await clickWorld(195.95, 82.05);
  await page.click('#demo-buttons button[data-demo=miner]');
  await page.waitForFunction(() => window.drift.app.agents.length === 1, null, { timeout: 30000 });
  const agent = await page.evaluate(() => window.drift.app.agents[0]);
  assert.equal(agent.kind, 'miner');
  await page.click('#zoom-follow');
  await page.fill('#sim-speed', '20');  // slow enough that the page gets every frame
  await page.click('#btn-sim');
  await page.waitForFunction(() => window.drift.ui.state === 'simulating');
  // The path metrics are on screen during the run, and the safety zone is drawn.
  await page.waitForFunction(() => window.drift.app.frames.length > 50);
  assert.ok(await page.$('#metrics tr'), 'path metrics during the run');
  assert.ok(await page.evaluate(() => !!window.drift.view.scene.safety), 'the safety layer\'s action in the scene');
  await shot('13-miner-head-on');
  await page.waitForFunction(() => window.drift.ui.state === 'planned', null, { timeout: 120000 });
  assert.ok(await page.$('#metrics tr'), 'path metrics after the run');
  assert.equal((await page.textContent('#run-metrics tr[data-key="contacts at fault / not"] td:last-child')).trim(), '0 / 0');
  const { frames, footprint, trail } = await page.evaluate(() => ({
    frames: window.drift.app.frames.map((f) => ({ pose: f.pose, agents: f.agents })),
    footprint: window.drift.view.scene.footprint,
    trail: [...window.drift.view.scene.agentTrails.values()][0].points,
  }));
  // The miner's trail on free cells of the map as the server gives it (the binary grid).
  const grid = Buffer.from(await (await fetch(server.url + 'api/v1/maps/mine_b/grid?format=binary')).arrayBuffer());
  const width = grid.readUInt32LE(8), height = grid.readUInt32LE(12), res = grid.readDoubleLE(16);
  const ox = grid.readDoubleLE(24), oy = grid.readDoubleLE(32);
  assert.ok(trail.length > 100, `${trail.length} trail points`);
  for (const [x, y] of trail) {
    const cx = Math.floor((x - ox) / res), cy = Math.floor((y - oy) / res);
    assert.ok(cx >= 0 && cy >= 0 && cx < width && cy < height && grid[40 + cy * width + cx] === 0, `miner at (${x}, ${y}) off the free cells`);
  }
  // It came within 3 m of the robot, and the chassis never touched it.
  let closest = Infinity, least = Infinity;
  for (const f of frames) {
    for (const a of f.agents || []) {
      closest = Math.min(closest, Math.hypot(a.x - f.pose.x, a.y - f.pose.y));
      least = Math.min(least, rectangleDiscGap(footprint, f.pose, [a.x, a.y], 0.35));
    }
  }
  assert.ok(closest < 3, `closest approach ${closest} m`);
  assert.ok(least > 0, `least gap to the miner ${least} m`);
  await shot('14-miner-passed');
  await page.click('#zoom-follow');
  assert.deepEqual(problems, []);
});
