// Column buffers for the learning curves, in the shape uPlot draws: [x[], y1[], y2[], ...].
// Points arrive in step order; one that is not after the last (a run continued from an
// earlier checkpoint) drops the points from its step on, so the curve never folds back.

export class SeriesBuffer {
  constructor(names) {
    if (!Array.isArray(names) || names.length === 0) throw new TypeError('SeriesBuffer needs series names');
    this.names = names;
    this.clear();
  }

  clear() {
    this.x = [];
    this.columns = this.names.map(() => []);
  }

  get length() {
    return this.x.length;
  }

  // x: the step; values: {name: number} (a missing or non-finite value is drawn as a gap).
  push(x, values) {
    if (!Number.isFinite(x)) throw new TypeError('x must be a finite number');
    let keep = this.x.length;
    while (keep > 0 && this.x[keep - 1] >= x) keep -= 1;
    if (keep < this.x.length) {
      this.x.length = keep;
      for (const c of this.columns) c.length = keep;
    }
    this.x.push(x);
    this.names.forEach((name, i) => {
      const v = values[name];
      this.columns[i].push(Number.isFinite(v) ? v : null);
    });
  }

  // uPlot's data argument.
  data() {
    return [this.x, ...this.columns];
  }

  last() {
    if (this.x.length === 0) return null;
    const i = this.x.length - 1;
    return Object.fromEntries([['x', this.x[i]], ...this.names.map((n, k) => [n, this.columns[k][i]])]);
  }

  toCSV(xName = 'step') {
    const rows = [[xName, ...this.names].join(',')];
    for (let i = 0; i < this.x.length; ++i) rows.push([this.x[i], ...this.columns.map((c) => c[i] ?? '')].join(','));
    return `${rows.join('\n')}\n`;
  }
}

// The two learning curves the page shows, from evaluation events.
export function evaluationBuffers() {
  return {
    length: new SeriesBuffer(['mean', 'low', 'high']),
    ret: new SeriesBuffer(['mean', 'low', 'high']),
  };
}

// `episodeSteps`: the longest episode (the module's constants.episode_steps), where the
// length's band is cut off.
export function addEvaluation(buffers, e, episodeSteps) {
  buffers.length.push(e.step, {
    mean: e.lengthMean,
    low: e.lengthMean - e.lengthStd,
    high: Math.min(e.lengthMean + e.lengthStd, episodeSteps),
  });
  buffers.ret.push(e.step, { mean: e.returnMean, low: e.returnMean - e.returnStd, high: e.returnMean + e.returnStd });
}

// Curves on one x axis, as uPlot draws several runs together: `base` is [x[], ...columns]
// (a SeriesBuffer's data()), each overlay {x[], y[]} a curve of its own steps. Returns
// [X[], ...base columns, ...one column per overlay] over the union X of the steps, with
// null where a curve has no point (its series spans those gaps).
export function joinCurves(base, overlays) {
  const [bx, ...columns] = base;
  const xs = [...new Set([...bx, ...overlays.flatMap((o) => o.x)])].sort((a, b) => a - b);
  const column = (x, y) => {
    if (x.length !== y.length) throw new RangeError(`a curve needs as many values as steps (${y.length} for ${x.length})`);
    const at = new Map(x.map((step, i) => [step, y[i]]));
    return xs.map((step) => (at.has(step) ? at.get(step) : null));
  };
  return [xs, ...columns.map((c) => column(bx, c)), ...overlays.map((o) => column(o.x, o.y))];
}
