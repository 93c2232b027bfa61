import { command, errorText, event, isRequest, replyError, replyOk, transferables, validateCommand, validateEvent } from '../../../web/src/protocol.js';

describe('protocol', () => {
  test('builds and checks commands', () => {
    expect(command('start', { config: { seed: 1 } })).toEqual({ type: 'start', config: { seed: 1 } });
    expect(command('pause')).toEqual({ type: 'pause' });
    expect(command('rollout', { id: 3, drones: 6, steps: 500, seed: 1 }).drones).toBe(6);
  });

  test('rejects unknown types, missing and mistyped fields', () => {
    expect(() => validateCommand({ type: 'strat' })).toThrow('unknown command type "strat"');
    expect(() => validateCommand({ type: 'start' })).toThrow('needs field "config"');
    expect(() => validateCommand({ type: 'rollout', id: 1, drones: '6', steps: 5, seed: 1 })).toThrow('field "drones" must be a number');
    expect(() => validateCommand({ type: 'rollout', id: 1, drones: NaN, steps: 5, seed: 1 })).toThrow('"drones" must be a number');
    expect(() => validateCommand(null)).toThrow('must be an object');
  });

  test('checks events, states and replies', () => {
    expect(event('state', { state: 'running', step: 0, total: 10 }).state).toBe('running');
    expect(() => event('state', { state: 'flying', step: 0, total: 1 })).toThrow('not one of');
    expect(() => validateEvent({ type: 'progress', step: 1, total: 2, elapsed: 0 })).toThrow('"stepsPerSecond"');
    expect(validateEvent(replyOk(4, { a: 1 }))).toEqual({ type: 'reply', id: 4, ok: true, result: { a: 1 } });
    expect(validateEvent(replyError(5, new Error('bad file')))).toMatchObject({ ok: false, error: 'bad file' });
    expect(() => validateEvent({ type: 'reply', id: 1, ok: false })).toThrow('error message');
  });

  test("a finished run's event carries what the run list keeps of it", () => {
    const finished = { step: 3000, elapsed: 1, flight: null, config: { seed: 1 }, keptStep: 3000, header: '#ifndef', checkpoint: new Uint8Array(4) };
    expect(event('finished', finished).keptStep).toBe(3000);
    expect(event('finished', { ...finished, header: null, checkpoint: null }).header).toBeNull(); // the module could not make them
    expect(() => event('finished', { ...finished, config: undefined })).toThrow('event "finished" needs field "config"');
  });

  test('knows which commands are requests', () => {
    expect(isRequest('export-header')).toBe(true);
    expect(isRequest('load-checkpoint')).toBe(true);
    expect(isRequest('start')).toBe(false);
    expect(isRequest('nonsense')).toBe(false);
  });

  test('turns anything thrown into words', () => {
    expect(errorText(new RangeError('Seed must be a whole number'))).toBe('Seed must be a whole number');
    expect(errorText('plain')).toBe('plain');
    expect(errorText({ message: 'from an object' })).toBe('from an object');
    expect(errorText({ code: 3 })).toBe('{"code":3}');
  });

  test('moves buffers but never the kept ones', () => {
    const heap = new ArrayBuffer(16);
    const frames = new Float32Array(4);
    const view = new Uint8Array(heap, 0, 4);
    const list = transferables({ frames, nested: [{ view }], n: 1 }, [heap]);
    expect(list).toEqual([frames.buffer]);
  });
});
