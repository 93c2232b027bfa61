import { jest } from '@jest/globals';

import { TrainerClient } from '../../../web/src/trainer-client.js';

class FakeWorker {
  constructor() {
    this.sent = [];
  }
  postMessage(m) {
    this.sent.push(m);
  }
  reply(data) {
    this.onmessage({ data });
  }
}

describe('TrainerClient', () => {
  test('requests resolve with the reply of the same id', async () => {
    const w = new FakeWorker();
    const c = new TrainerClient(w);
    const p = c.request('export-header');
    expect(w.sent[0]).toEqual({ type: 'export-header', id: 1 });
    w.reply({ type: 'reply', id: 1, ok: true, result: { text: 'h' } });
    await expect(p).resolves.toEqual({ text: 'h' });
  });

  test("failed requests reject with the worker's words", async () => {
    const w = new FakeWorker();
    const c = new TrainerClient(w);
    const p = c.request('load-checkpoint', { bytes: new Uint8Array(1) });
    w.reply({ type: 'reply', id: 1, ok: false, error: 'checkpoint is corrupted (checksum mismatch)' });
    await expect(p).rejects.toThrow('checkpoint is corrupted (checksum mismatch)');
  });

  test('events reach their listeners; bad messages become errors', () => {
    const w = new FakeWorker();
    const c = new TrainerClient(w);
    const progress = jest.fn();
    const errors = jest.fn();
    c.on('progress', progress);
    c.on('error', errors);
    w.reply({ type: 'progress', step: 10, total: 20, stepsPerSecond: 5, elapsed: 2 });
    expect(progress).toHaveBeenCalledWith(expect.objectContaining({ step: 10 }));
    w.reply({ type: 'progress', step: 10 });
    expect(errors.mock.calls[0][0].message).toMatch('bad message');
    w.onerror({ message: 'SyntaxError: x', filename: 'worker.js', lineno: 3, preventDefault() {} });
    expect(errors.mock.calls[1][0].message).toBe('The trainer worker failed: SyntaxError: x (worker.js:3)');
  });

  test('refuses malformed commands before sending', async () => {
    const w = new FakeWorker();
    const c = new TrainerClient(w);
    expect(() => c.send('start')).toThrow('needs field "config"');
    await expect(c.request('start', { config: {} })).rejects.toThrow('not a request');
    await expect(c.request('rollout', { drones: 1 })).rejects.toThrow('needs field');
    expect(w.sent).toEqual([]);
  });

  test('pending requests fail when the worker is stopped', async () => {
    const w = new FakeWorker();
    w.terminate = jest.fn();
    const c = new TrainerClient(w);
    const p = c.request('stats');
    c.terminate();
    await expect(p).rejects.toThrow('stopped');
    expect(w.terminate).toHaveBeenCalled();
  });
});
