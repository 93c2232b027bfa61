import { addEvaluation, evaluationBuffers, joinCurves, SeriesBuffer } from '../../../web/src/chart-buffer.js';

describe('SeriesBuffer', () => {
  test('collects columns in the shape uPlot draws', () => {
    const b = new SeriesBuffer(['a', 'b']);
    b.push(1000, { a: 1, b: 2 });
    b.push(2000, { a: 3, b: 4 });
    expect(b.data()).toEqual([
      [1000, 2000],
      [1, 3],
      [2, 4],
    ]);
    expect(b.length).toBe(2);
    expect(b.last()).toEqual({ x: 2000, a: 3, b: 4 });
  });

  test('draws missing and non-finite values as gaps', () => {
    const b = new SeriesBuffer(['a', 'b']);
    b.push(1, { a: NaN });
    expect(b.data()).toEqual([[1], [null], [null]]);
  });

  test('a point not after the last drops the later ones (continued from a checkpoint)', () => {
    const b = new SeriesBuffer(['a']);
    for (const x of [10, 20, 30, 40]) b.push(x, { a: x });
    b.push(20, { a: -1 });
    expect(b.data()).toEqual([
      [10, 20],
      [10, -1],
    ]);
  });

  test('clears, exports CSV and refuses bad input', () => {
    const b = new SeriesBuffer(['mean']);
    b.push(5, { mean: 1.5 });
    expect(b.toCSV()).toBe('step,mean\n5,1.5\n');
    b.clear();
    expect(b.length).toBe(0);
    expect(b.last()).toBeNull();
    expect(() => b.push(Infinity, {})).toThrow('finite');
    expect(() => new SeriesBuffer([])).toThrow('names');
  });

  test('evaluations become mean and one-sd bands, lengths capped at the episode length', () => {
    const buffers = evaluationBuffers();
    addEvaluation(buffers, { step: 10000, lengthMean: 480, lengthStd: 40, returnMean: -100, returnStd: 10 }, 500);
    expect(buffers.length.data()).toEqual([[10000], [480], [440], [500]]);
    expect(buffers.ret.data()).toEqual([[10000], [-100], [-110], [-90]]);
    addEvaluation(buffers, { step: 20000, lengthMean: 190, lengthStd: 40, returnMean: -100, returnStd: 10 }, 200);
    expect(buffers.length.data()[3]).toEqual([500, 200]);
  });
});

describe('joinCurves', () => {
  test('puts overlaid runs on the union of the steps, null where a curve has no point', () => {
    const base = [
      [1000, 2000],
      [1, 2],
      [0, 1],
    ];
    expect(joinCurves(base, [{ x: [500, 2000], y: [7, 8] }, { x: [], y: [] }])).toEqual([
      [500, 1000, 2000],
      [null, 1, 2],
      [null, 0, 1],
      [7, null, 8],
      [null, null, null],
    ]);
    expect(joinCurves(base, [])).toEqual(base);
  });

  test('a curve with more values than steps is refused in words', () => {
    expect(() => joinCurves([[1], [1]], [{ x: [1], y: [1, 2] }])).toThrow('a curve needs as many values as steps (2 for 1)');
  });
});
