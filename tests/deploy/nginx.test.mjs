// Three `drift serve` replicas on one data folder behind real nginx, configured by the
// block in docs/deploy.md: an upload through nginx plans on every replica; an import started
// on one is followed on another; two replicas racing to write one id give one 201 and one
// 409; plans and simulations through nginx all succeed while the replica holding a sticky
// WebSocket session is killed (SIGKILL: that session closes, a new one lands on another
// replica, a session on a replica that lives goes on untouched) and restarted, and while
// another drains (SIGTERM); afterwards every replica has every map whole; the page, when its
// replica is killed, reconnects through nginx to another, says so, and keeps its map and
// route. Needs nginx
// (`apt-get install nginx`; installed here if missing and running as root).
// Run: npm run test:deploy
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import WebSocket from 'ws';
import { chromium } from 'playwright-core';
import { chromiumPath } from '../web/server.mjs';
import { startCluster, sleep, exited, until, repo } from './cluster.mjs';

let cluster, replicas, front;
before(async () => {
  cluster = await startCluster({ count: 3 });
  ({ replicas, front } = cluster);
});
after(async () => { await cluster?.stop(); });
const startReplica = (i) => cluster.start(i);

const direct = (i) => `http://127.0.0.1:${replicas[i].port}`;
const planBody = (map) => JSON.stringify({ map, start: [4, 11.5], goal: [76, 31.5] });
const simulateBody = JSON.stringify({ map: 'demo', start: [4, 11.5], goal: [76, 31.5] });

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

// A Drift socket; the messages it got, and whether it has closed.
function socket(url) {
  // With the Origin a browser sends: the upgrade must pass Drift's Origin rule behind nginx.
  const ws = new WebSocket(url, { origin: new URL(url).origin.replace('ws', 'http') });
  const got = [];
  const state = { ws, got, closed: false, frames: () => got.filter((m) => m.type === 'frame').length };
  ws.on('message', (d, binary) => { if (!binary) got.push(JSON.parse(d.toString())); });
  ws.on('close', () => { state.closed = true; });
  ws.on('error', () => { state.closed = true; });
  return state;
}
const simulation = { type: 'simulate', map: 'demo', start: [4, 11.5], goal: [76, 31.5], speed: 1 };
async function sessionsOn(i) {
  const m = /\ndrift_ws_sessions (\d+)/.exec(await (await fetch(direct(i) + '/metrics')).text());
  return Number(m[1]);
}

test('plans and simulations through nginx all succeed while a replica is killed and restarted, and while one drains', { timeout: 120000 }, async () => {
  // A WebSocket simulation through nginx (sticky: it lives on one replica, found by its
  // sessions gauge), and one directly on another replica.
  const sticky = socket(front.replace('http', 'ws') + '/api/v1/ws');
  await until('hello through nginx', async () => sticky.got.some((m) => m.type === 'hello'));
  sticky.ws.send(JSON.stringify(simulation));
  let holder = -1;
  await until('the sticky session\'s replica', async () => {
    const counts = await Promise.all([0, 1, 2].map(sessionsOn));
    holder = counts.findIndex((n) => n === 1);
    return holder >= 0;
  });
  const other = (holder + 1) % 3, drained = (holder + 2) % 3;
  const steady = socket(direct(other).replace('http', 'ws') + '/api/v1/ws');
  await until('hello on the other replica', async () => steady.got.some((m) => m.type === 'hello'));
  steady.ws.send(JSON.stringify(simulation));
  await until('frames on both', async () => sticky.frames() > 0 && steady.frames() > 0);

  let done = false, ok = 0;
  const failures = [];
  const load = async (route, body) => {
    while (!done) {
      try {
        const r = await fetch(front + route, { method: 'POST', body });
        if (r.status === 200) ++ok; else failures.push(`${route} ${r.status}`);
        await r.arrayBuffer();
      } catch (e) { failures.push(`${route} ${e}`); }
    }
  };
  const loaders = [load('/api/v1/plan', planBody('demo')), load('/api/v1/plan', planBody('via_nginx')),
    load('/api/v1/simulate', simulateBody)];
  const trace = (m) => process.env.DRIFT_TRACE && console.error(new Date().toISOString(), m, ok, failures.length);
  await sleep(1000);
  trace(`kill ${holder}`);
  const before = steady.frames();
  replicas[holder].proc.kill('SIGKILL');
  await exited(replicas[holder].proc);
  // Its session closes; the one on another replica goes on; a new socket lands elsewhere.
  await until('the killed replica\'s session closes', async () => sticky.closed);
  const again = socket(front.replace('http', 'ws') + '/api/v1/ws');
  await until('a new session through nginx', async () => again.got.some((m) => m.type === 'hello'));
  again.ws.close();
  await sleep(1000);
  trace(`restart ${holder}`);
  await startReplica(holder);
  await sleep(1000);
  trace(`term ${drained}`);
  // A drain: health turns 503 at once, a request in flight is answered, the replica exits.
  const inFlight = fetch(direct(drained) + '/api/v1/simulate', { method: 'POST', body: simulateBody });
  await sleep(30);
  replicas[drained].proc.kill('SIGTERM');
  let health;
  await until('health says draining', async () => {
    health = await fetch(direct(drained) + '/api/v1/health');
    return health.status === 503;
  }, 900);
  assert.equal((await health.json()).status, 'draining');
  const answered = await inFlight;
  assert.equal(answered.status, 200, 'the request in flight when SIGTERM came is answered');
  assert.equal((await answered.json()).metrics.status, 'reached', 'with its simulation');
  await exited(replicas[drained].proc);
  assert.equal(replicas[drained].proc.exitCode, 0, 'a drained replica exits cleanly');
  trace(`drained ${drained}`);
  await sleep(500);
  await startReplica(drained);
  await sleep(500);
  done = true;
  await Promise.all(loaders);
  trace('done');
  assert.deepEqual(failures, [], `${ok} plans and simulations answered`);
  assert.ok(ok > 50, `${ok} answered`);
  assert.ok(!steady.closed, 'the session on a replica that lived is untouched');
  assert.ok(steady.frames() > before + 20, `its frames went on: ${before} -> ${steady.frames()}`);
  assert.ok(!steady.got.some((m) => m.type === 'error'), JSON.stringify(steady.got.filter((m) => m.type === 'error')));
  steady.ws.close();
  // No map lost or partial: every replica has each of them whole.
  for (const id of ['via_nginx', 'imported', 'raced']) {
    for (let i = 0; i < 3; ++i) {
      await until(`replica ${i} has ${id}`, async () => (await fetch(direct(i) + '/api/v1/maps/' + id)).ok, 2000);
      const image = await fetch(direct(i) + '/api/v1/maps/' + id + '/image');
      assert.equal(image.status, 200, `${id} on replica ${i}`);
    }
  }
});

test('the page survives its replica dying: it reconnects through nginx to another, says so, and keeps its map and route', { timeout: 120000 }, async () => {
  const browser = await chromium.launch({ executablePath: chromiumPath(), args: ['--no-sandbox'] });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    await page.goto(front + '/');
    await page.waitForFunction(() => window.drift?.app.map && window.drift.ui.state === 'editing' && window.drift.socket.up);
    // Opening a map clears the route: choose demo only if the page did not open it itself.
    if (await page.evaluate(() => window.drift.app.map.id) !== 'demo') {
      await page.selectOption('#map-select', 'demo');
      await page.waitForFunction(() => window.drift.app.map?.id === 'demo' && window.drift.ui.state === 'editing');
    }
    // Start, then goal: each click waits for the page to take the one before.
    for (const [key, [x, y]] of [['start', [4, 11.5]], ['goal', [76, 31.5]]]) {
      const [cx, cy] = await page.evaluate(([x, y]) => window.drift.view.clientOf(x, y), [x, y]);
      await page.mouse.click(cx, cy);
      await page.waitForFunction((key) => window.drift.app[key], key);
    }
    await page.waitForFunction(() => !document.querySelector('#btn-plan').disabled);
    await page.click('#btn-plan');
    await page.waitForFunction(() => window.drift.app.plan, null, { timeout: 60000 });
    await page.click('#btn-anim-skip');  // the search's animation is not what this is about
    await page.waitForFunction(() => window.drift.ui.state === 'planned', null, { timeout: 30000 });
    const route = await page.evaluate(() => window.drift.app.plan.path.length);

    // The replica holding the page's socket dies.
    let holder = -1;
    await until('the page\'s replica', async () => {
      holder = (await Promise.all([0, 1, 2].map(sessionsOn))).findIndex((n) => n === 1);
      return holder >= 0;
    });
    replicas[holder].proc.kill('SIGKILL');
    await exited(replicas[holder].proc);
    await page.waitForFunction(() => /lost|unreachable/.test(document.querySelector('#conn-status').textContent));
    await page.waitForFunction(() => document.querySelector('#conn-status').textContent === 'connected', null, { timeout: 30000 });
    assert.match(await page.textContent('#message'), /Reconnected/);
    // On another replica now, with the map and the route it had.
    const after = await Promise.all([0, 1, 2].filter((i) => i !== holder).map(sessionsOn));
    assert.equal(after.reduce((a, b) => a + b, 0), 1, 'the new socket is on a live replica');
    assert.deepEqual(await page.evaluate(() => [window.drift.app.map.id, window.drift.app.plan?.path.length, window.drift.ui.state]),
      ['demo', route, 'planned']);
    await startReplica(holder);
  } finally {
    await browser.close();
  }
});
