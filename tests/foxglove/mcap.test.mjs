// `drift simulate --mcap` and `drift plan --mcap`, read by @mcap/core (the published
// reader): per-channel counts, every message against its schema, and the recorded poses
// against the JSONL frames of the same run.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { open } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { drift, repo } from '../web/server.mjs';
import { checkMessage, yawOf, angleDiff } from './validate.mjs';

const demo = path.join(repo, 'maps/demo.yaml');

async function readIndexed(file) {
  const handle = await open(file, 'r');
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buffer = new Uint8Array(Number(size));
      await handle.read(buffer, 0, Number(size), Number(offset));
      return buffer;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const messages = [];
  for await (const m of reader.readMessages()) messages.push(m);
  await handle.close();
  return { reader, messages };
}

// Every record once more, front to back with CRCs checked: the file is whole as a stream too.
function streamRecords(file) {
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(readFileSync(file));
  const counts = {};
  for (let r; (r = stream.nextRecord()); ) counts[r.type] = (counts[r.type] ?? 0) + 1;
  assert.ok(stream.done(), 'the stream reader reached the end');
  return counts;
}

function byTopic(reader, messages) {
  const out = {};
  for (const m of messages) {
    const channel = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    const decoded = checkMessage(channel.topic, schema.name, new TextDecoder().decode(schema.data), m.data);
    (out[channel.topic.replace(/^\/session\/[^/]+\//, '')] ??= []).push({ time: m.logTime, message: decoded });
  }
  return out;
}

test('drift simulate --mcap: counts, schemas and poses against --frames', async () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'drift-mcap-'));
  try {
    const mcap = path.join(dir, 'run.mcap'), frames = path.join(dir, 'run.jsonl');
    const obstacles = path.join(repo, 'tests/foxglove/data/agents.json');
    execFileSync(drift, ['simulate', '--map', demo, '--start', '4,11.5', '--goal', '76,31.5', '--obstacles', obstacles,
      '--candidates', '--frames', frames, '--mcap', mcap]);
    const jsonl = readFileSync(frames, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
    const { reader, messages } = await readIndexed(mcap);
    const records = streamRecords(mcap);
    assert.equal(records.Footer, 1, JSON.stringify(records));
    assert.ok(reader.chunkIndexes.length > 1, 'a run of this size spans several chunks');

    // The summary's counts per channel: one message a frame on every per-frame topic.
    const counts = {};
    for (const [id, n] of reader.statistics.channelMessageCounts) counts[reader.channelsById.get(id).topic] = Number(n);
    for (const t of ['robot', 'agents', 'dwa/candidates', 'dwa/chosen', 'state']) {
      assert.equal(counts['/session/cli/' + t], jsonl.length, t);
    }
    assert.equal(counts['/session/cli/map'], 1);
    assert.equal(counts['/session/cli/map/width'], 1);
    assert.equal(counts['/session/cli/robot/footprint'], 1);
    assert.equal(counts['/session/cli/log'], 1);
    assert.equal(Number(reader.statistics.messageCount), messages.length);

    const topics = byTopic(reader, messages);
    const robot = topics['robot'];
    assert.equal(robot.length, jsonl.length);
    robot.forEach(({ time, message }, i) => {
      const f = jsonl[i];
      assert.equal(time, BigInt(Math.round(f.t * 1e9)), `frame ${i}: time`);
      assert.ok(Math.abs(message.translation.x - f.pose.x) < 1e-9 && Math.abs(message.translation.y - f.pose.y) < 1e-9, `frame ${i}: position`);
      assert.ok(angleDiff(yawOf(message.rotation), f.pose.theta) < 1e-9, `frame ${i}: heading`);
    });
    topics['state'].forEach(({ message }, i) => {
      assert.equal(message.step, jsonl[i].step);
      assert.equal(message.v, jsonl[i].v);
      assert.equal(message.safety, jsonl[i].safety.action);
    });
    // The people and vehicles of the run, in every frame.
    topics['agents'].forEach(({ message }, i) => {
      const ids = message.entities.map((e) => e.id).filter((id) => id.startsWith('agent/'));
      assert.deepEqual(ids, jsonl[i].agents.map((a) => 'agent/' + a.id), `frame ${i}: agents`);
    });
    const last = jsonl[jsonl.length - 1];
    assert.match(topics['log'][0].message.message, new RegExp('^' + last.status));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('drift plan --mcap: the search cells add up to the counters, and the routes are the plan', async () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'drift-mcap-'));
  try {
    const mcap = path.join(dir, 'plan.mcap');
    const plan = JSON.parse(execFileSync(drift, ['plan', '--map', demo, '--start', '4,11.5', '--goal', '76,31.5', '--mcap', mcap], { encoding: 'utf8' }));
    const { reader, messages } = await readIndexed(mcap);
    streamRecords(mcap);
    const topics = byTopic(reader, messages);
    // Opened and closed cells of every batch, counted from the line lists (2 points a cell).
    let opened = 0, closed = 0;
    for (const { message } of topics['search']) {
      for (const line of message.entities[0].lines) {
        if (line.color.g > 0.7) opened += line.points.length / 2; else closed += line.points.length / 2;
      }
    }
    assert.equal(opened, plan.counters.opened);
    assert.equal(closed, plan.counters.closed);
    // The CLI prints micrometres; the recording keeps every digit.
    const samePoints = (poses, points, what) => {
      assert.equal(poses.length, points.length, what);
      poses.forEach((p, i) => assert.ok(Math.hypot(p.position.x - points[i][0], p.position.y - points[i][1]) <= 1e-6, `${what} ${i}`));
    };
    samePoints(topics['route/raw'][0].message.poses, plan.path, 'route/raw');
    samePoints(topics['route/smoothed'][0].message.poses, plan.smoothed_path, 'route/smoothed');
    assert.ok(topics['smoothing'].length >= 2, 'the smoothing steps');
    // Messages come in time order, a millisecond apart.
    const times = messages.map((m) => m.logTime);
    for (let i = 1; i < times.length; ++i) assert.ok(times[i] >= times[i - 1]);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
