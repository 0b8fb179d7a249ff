// A live `drift serve` seen through the published Foxglove client (@foxglove/ws-protocol's
// FoxgloveClient): a simulation started over Drift's own socket shows up as channels; every
// message decodes against its advertised schema and the published one; the robot's poses
// are the frames POST /api/v1/simulate gives for the same inputs; the map grids are
// GET /maps/{id}/grid; a client that comes in mid-run is told of the run, and both are
// told when it ends.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import WebSocket from 'ws';
import wsProtocol from '@foxglove/ws-protocol';
import { startServer, repo } from '../web/server.mjs';
import { checkMessage, yawOf, angleDiff } from './validate.mjs';

let server;
before(async () => { server = await startServer(); });
after(async () => { await server?.stop(); });

async function until(what, predicate, timeoutMs = 30000) {
  const deadline = Date.now() + timeoutMs;
  while (!predicate()) {
    if (Date.now() > deadline) throw new Error('timed out waiting for ' + what);
    await new Promise((r) => setTimeout(r, 10));
  }
}

// A Foxglove client that keeps what it is told.
async function foxglove(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/api/v1/foxglove`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const seen = { info: null, channels: new Map(), gone: new Set(), subscriptions: new Map(), messages: [], statuses: [], client };
  client.on('serverInfo', (i) => { seen.info = i; });
  client.on('advertise', (list) => list.forEach((c) => seen.channels.set(c.id, c)));
  client.on('unadvertise', (ids) => ids.forEach((id) => seen.gone.add(id)));
  client.on('status', (s) => seen.statuses.push(s));
  client.on('message', ({ subscriptionId, timestamp, data }) => {
    seen.messages.push({ channel: seen.subscriptions.get(subscriptionId), timestamp,
      bytes: new Uint8Array(data.buffer, data.byteOffset, data.byteLength).slice() });
  });
  seen.subscribeAll = (channels) => channels.forEach((c) => seen.subscriptions.set(client.subscribe(c.id), c));
  seen.ofSession = (session) => [...seen.channels.values()].filter((c) => c.topic.startsWith(`/session/${session}/`));
  await until('serverInfo', () => seen.info);
  return seen;
}

// Drift's own socket, as the page uses it.
async function driftSocket(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/api/v1/ws`);
  const got = [];
  ws.on('message', (data, binary) => { if (!binary) got.push(JSON.parse(data.toString())); });
  await new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
  await until('hello', () => got.some((m) => m.type === 'hello'));
  return { ws, got, send: (m) => ws.send(JSON.stringify(m)), session: got.find((m) => m.type === 'hello').session };
}

const { FoxgloveClient } = wsProtocol;
const suffix = (topic) => topic.replace(/^\/session\/[^/]+\//, '');

test('a simulation over Drift\'s socket, watched by FoxgloveClient, equals POST /api/v1/simulate', async () => {
  const obstacles = JSON.parse(readFileSync(path.join(repo, 'tests/foxglove/data/agents.json'), 'utf8'));
  const inputs = { map: 'demo', start: [4, 11.5], goal: [76, 31.5], obstacles };
  const fox = await foxglove(server.port);
  const drift = await driftSocket(server.port);
  // Paused at once, so the subscriptions are in place before the first frame.
  drift.send({ type: 'simulate', ...inputs, speed: 50 });
  drift.send({ type: 'pause' });
  await until('the session\'s channels', () => fox.ofSession(drift.session).length === 10);
  const channels = fox.ofSession(drift.session);
  assert.deepEqual(channels.map((c) => suffix(c.topic)).sort(),
    ['agents', 'dwa/candidates', 'dwa/chosen', 'log', 'map', 'map/width', 'robot', 'robot/footprint', 'route/smoothed', 'state']);
  fox.subscribeAll(channels);
  await until('the set-up', () => drift.got.some((m) => m.type === 'simulation' || m.type === 'error'));
  assert.ok(!drift.got.some((m) => m.type === 'error'), JSON.stringify(drift.got));
  drift.send({ type: 'resume' });

  // Mid-run, a second client comes in: it is told of the run at once, and gets the latched map.
  await until('a few frames', () => fox.messages.filter((m) => suffix(m.channel.topic) === 'robot').length > 20);
  const late = await foxglove(server.port);
  await until('the late client\'s advertise', () => late.ofSession(drift.session).length === 10);
  late.subscribeAll(late.ofSession(drift.session).filter((c) => suffix(c.topic) === 'map'));
  await until('the latched map', () => late.messages.length === 1);

  await until('the end of the run', () => drift.got.some((m) => m.type === 'done'), 120000);
  const ids = channels.map((c) => c.id);
  await until('unadvertise', () => ids.every((id) => fox.gone.has(id) && late.gone.has(id)));
  assert.equal(fox.statuses.length, 0, JSON.stringify(fox.statuses));

  // Every message against its schema; then by topic.
  const topics = {};
  for (const m of [...fox.messages]) {
    const message = checkMessage(m.channel.topic, m.channel.schemaName, m.channel.schema, m.bytes);
    (topics[suffix(m.channel.topic)] ??= []).push({ timestamp: m.timestamp, message });
  }
  checkMessage('late map', late.messages[0].channel.schemaName, late.messages[0].channel.schema, late.messages[0].bytes);

  // The same inputs over REST: the robot's poses are its frames, time stamps their times.
  const rest = await (await fetch(server.url + 'api/v1/simulate', { method: 'POST', body: JSON.stringify({ ...inputs, frames: true }) })).json();
  const frames = rest.frames;
  const robot = topics['robot'];
  assert.equal(robot.length, frames.length, 'one transform a frame');
  robot.forEach(({ timestamp, message }, i) => {
    const f = frames[i];
    assert.equal(timestamp, BigInt(Math.round(f.t * 1e9)), `frame ${i}: time`);
    assert.ok(Math.abs(message.translation.x - f.pose.x) < 1e-9 && Math.abs(message.translation.y - f.pose.y) < 1e-9, `frame ${i}: position`);
    assert.ok(angleDiff(yawOf(message.rotation), f.pose.theta) < 1e-9, `frame ${i}: heading`);
  });
  for (const t of ['agents', 'dwa/chosen', 'dwa/candidates', 'state']) assert.equal(topics[t].length, frames.length, t);
  assert.equal(topics['state'].at(-1).message.status, rest.metrics.status);
  assert.match(topics['log'].at(-1).message.message, new RegExp('^' + rest.metrics.status));

  // The map grids are GET /maps/demo/grid's bytes (after its 40-byte head).
  for (const [topic, format] of [['map', 'binary'], ['map/width', 'width']]) {
    const body = new Uint8Array(await (await fetch(server.url + `api/v1/maps/demo/grid?format=${format}`)).arrayBuffer());
    const view = new DataView(body.buffer);
    const [width, resolution, ox, oy] = [view.getUint32(8, true), view.getFloat64(16, true), view.getFloat64(24, true), view.getFloat64(32, true)];
    const grid = topics[topic][0].message;
    assert.equal(grid.column_count, width);
    assert.equal(grid.cell_size.x, resolution);
    assert.deepEqual([grid.pose.position.x, grid.pose.position.y], [ox, oy]);
    assert.deepEqual(new Uint8Array(Buffer.from(grid.data, 'base64')), body.subarray(40), topic);
  }
  fox.client.close();
  late.client.close();
  drift.ws.close();
});

test('a plan over Drift\'s socket streams its search, smoothing and routes', async () => {
  const fox = await foxglove(server.port);
  const drift = await driftSocket(server.port);
  // Subscriptions are made as soon as the plan's channels are advertised; the latched map and
  // routes reach a subscriber whenever it comes.
  fox.client.on('advertise', (list) => fox.subscribeAll(list.filter((c) => c.topic.startsWith(`/session/${drift.session}/`))));
  drift.send({ type: 'plan', map: 'mine_a', start: [5, 15], goal: [150, 95] });
  await until('the plan', () => drift.got.some((m) => m.type === 'done'), 60000);
  const result = drift.got.find((m) => m.type === 'plan_result').result;
  await until('unadvertise', () => fox.ofSession(drift.session).every((c) => fox.gone.has(c.id)) && fox.ofSession(drift.session).length === 7);
  const topics = {};
  for (const m of fox.messages) {
    const message = checkMessage(m.channel.topic, m.channel.schemaName, m.channel.schema, m.bytes);
    (topics[suffix(m.channel.topic)] ??= []).push(message);
  }
  const raw = topics['route/raw'][0].poses.map((p) => [p.position.x, p.position.y]);
  assert.equal(raw.length, result.path.length);
  raw.forEach((p, i) => assert.ok(Math.hypot(p[0] - result.path[i][0], p[1] - result.path[i][1]) <= 1e-6));
  assert.ok(topics['smoothing'].length >= 2);
  assert.ok(topics['search'].length >= 1);
  fox.client.close();
  drift.ws.close();
});
