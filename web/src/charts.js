// The live learning curves (uPlot): evaluation episode length and return against steps,
// the mean as a line, mean +- one standard deviation as a band.
import uPlot from 'uplot';

import { addEvaluation, evaluationBuffers } from './chart-buffer.js';

function steps(v) {
  return v >= 1000 ? `${Math.round(v / 1000)}k` : String(Math.round(v));
}

function options(title, yLabel, color, width, height, yRange) {
  return {
    title,
    width,
    height,
    scales: { x: { time: false }, y: yRange ? { range: yRange } : {} },
    axes: [
      { label: 'environment steps', values: (u, vals) => vals.map(steps) },
      { label: yLabel, size: 55 },
    ],
    series: [
      { label: 'step', value: (u, v) => (v == null ? '' : Math.round(v).toLocaleString('en-US')) },
      { label: 'mean', stroke: color, width: 2, points: { show: true, size: 5 } },
      { label: '-1 sd', stroke: `${color}55`, width: 1, points: { show: false } },
      { label: '+1 sd', stroke: `${color}55`, width: 1, points: { show: false } },
    ],
    bands: [{ series: [3, 2], fill: `${color}22` }],
    legend: { show: true },
  };
}

export class LearningCurves {
  // The x range comes with setTotal, once the run length is known.
  constructor(lengthEl, returnEl) {
    this.buffers = evaluationBuffers();
    this.lengthEl = lengthEl;
    this.returnEl = returnEl;
    const w = Math.max(200, lengthEl.clientWidth || 360);
    this.length = new uPlot(options('Evaluation episode length', 'steps in the episode', '#2f80ed', w, 190), this.buffers.length.data(), lengthEl);
    this.ret = new uPlot(options('Evaluation return', 'return', '#f2994a', w, 190), this.buffers.ret.data(), returnEl);
    this.total = 0;
    this.episodeSteps = 0;
    if (typeof ResizeObserver !== 'undefined') {
      this.observer = new ResizeObserver(() => this.resize());
      this.observer.observe(lengthEl);
    }
  }

  setTotal(total) {
    this.total = total;
    this.length.setScale('x', { min: 0, max: total });
    this.ret.setScale('x', { min: 0, max: total });
  }

  // The longest episode, from the module's constants: the length axis runs to it.
  setEpisodeSteps(n) {
    this.episodeSteps = n;
    this.redraw();
  }

  add(e) {
    addEvaluation(this.buffers, e, this.episodeSteps);
    this.redraw();
  }

  // One redraw per chart: data and scales set inside a batch.
  redraw() {
    const total = this.total;
    const ret = this.buffers.ret;
    this.length.batch(() => {
      this.length.setData(this.buffers.length.data(), false);
      this.length.setScale('x', { min: 0, max: total });
      if (this.episodeSteps) this.length.setScale('y', { min: 0, max: this.episodeSteps * 1.04 });
    });
    let low = Infinity;
    let high = 0;
    for (let i = 0; i < ret.length; ++i) {
      if (ret.columns[1][i] != null) low = Math.min(low, ret.columns[1][i]);
      if (ret.columns[2][i] != null) high = Math.max(high, ret.columns[2][i]);
    }
    this.ret.batch(() => {
      this.ret.setData(ret.data(), false);
      this.ret.setScale('x', { min: 0, max: total });
      if (Number.isFinite(low)) this.ret.setScale('y', { min: low, max: high });
    });
  }

  clear() {
    this.buffers.length.clear();
    this.buffers.ret.clear();
    this.redraw();
  }

  points() {
    return this.buffers.length.length;
  }

  resize() {
    const w = Math.max(200, this.lengthEl.clientWidth);
    this.length.setSize({ width: w, height: 190 });
    this.ret.setSize({ width: w, height: 190 });
  }
}
