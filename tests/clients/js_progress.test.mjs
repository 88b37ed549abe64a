// clients/js's progress stream against a real dupin-server: onProgress hears every stage in order
// with fractions inside the long ones and the result is the plain request's; an error on the
// stream rejects with the server's error; an AbortSignal cancels the request and frees the worker.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { heightField, startServer } from './dupin_test_server.mjs';
import { Client, DupinError } from '../../clients/js/src/index.js';

const STAGES = ['validate', 'features', 'curvature', 'metric', 'curvature_shape', 'field', 'param', 'extract', 'reshape',
  'planarize', 'measure'];

async function busyWorkers(url) {
  const r = await fetch(`${url}/readyz`);
  return (await r.json()).workers_busy;
}

describe('progress stream', () => {
  let srv, client;
  before(async () => {
    srv = await startServer({ workers: 1, queue: 0, test_hooks: 1 });
    client = new Client(srv.url, { timeout: 120, retries: 0 });
  });
  after(async () => { await srv?.stop(); });

  test('onProgress hears each stage in order, then the same result as a plain request', async () => {
    const { vertices, faces } = heightField(30, 10, 'dome');
    const events = [];
    const streamed = await client.remesh(vertices, faces, {}, { onProgress: (e) => events.push(e) });
    const plain = await client.remesh(vertices, faces);
    assert.deepEqual(streamed.faces, plain.faces);
    assert.deepEqual(streamed.vertices, plain.vertices);
    assert.equal(streamed.raw.event, undefined);
    const starts = events.filter((e) => e.event === 'stage' && e.status === 'start').map((e) => e.stage);
    assert.deepEqual(starts, STAGES);
    const last = {};
    let open = null;
    for (const e of events) {
      if (e.event === 'stage') open = e.status === 'start' ? e.stage : null;
      if (e.event !== 'progress') continue;
      assert.equal(e.stage, open);
      assert.ok(e.fraction > 0 && e.fraction < 1, JSON.stringify(e));
      assert.ok(e.fraction >= (last[e.stage] ?? 0));
      last[e.stage] = e.fraction;
    }
    assert.ok('planarize' in last, JSON.stringify(events));
  });

  test('an error on the stream rejects with the server error', async () => {
    const { vertices, faces } = heightField(8);
    const events = [];
    await assert.rejects(
      client.remesh(vertices, faces, { _test_fail_stage: 'field' }, { onProgress: (e) => events.push(e) }),
      (e) => e instanceof DupinError && e.status === 500 && e.code === 'internal');
    assert.deepEqual(events.at(-1), { event: 'stage', stage: 'field', status: 'start' });
  });

  test('an AbortSignal cancels the request and frees the worker', async () => {
    const { vertices, faces } = heightField(8);
    const controller = new AbortController();
    // The job would hold the only worker for a minute.
    const held = client.remesh(vertices, faces, { _test_sleep_ms: 60000 },
      { onProgress: () => {}, signal: controller.signal });
    for (let w = 0; w < 500 && await busyWorkers(srv.url) < 1; w++) await new Promise((r) => setTimeout(r, 10));
    assert.equal(await busyWorkers(srv.url), 1);
    controller.abort();
    await assert.rejects(held, (e) => e instanceof DupinError && e.code === 'cancelled');
    let busy = 1;
    for (let w = 0; w < 1000 && busy > 0; w++) {  // at most 10 s of the minute
      busy = await busyWorkers(srv.url);
      if (busy > 0) await new Promise((r) => setTimeout(r, 10));
    }
    assert.equal(busy, 0, 'the worker still runs the abandoned job');
    const next = await client.remesh(vertices, faces, { method: 'tpi' }, { onProgress: () => {} });
    assert.ok(next.faces.length > 0);
  });
});
