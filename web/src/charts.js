// The live learning curves (uPlot): evaluation episode length and return against steps,
// the mean as a line, mean +- one standard deviation as a band; finished runs' means can
// be overlaid as dashed lines (setOverlays).
import uPlot from 'uplot';

import { addEvaluation, evaluationBuffers, joinCurves } from './chart-buffer.js';

const LIVE_SERIES = 4; // step, mean, -1 sd, +1 sd: overlays come after them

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
    this.overlays = [];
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

  // Finished runs' mean curves over the live ones: [{label, color, length: {x, y}, ret: {x, y}}]
  // (run-list.js overlays()); [] takes them away.
  setOverlays(overlays) {
    this.overlays = overlays;
    this.redraw();
  }

  // The chart's series after the live ones are the overlays' (rebuilt when they change;
  // called inside a batch, so nothing draws before the data has their columns).
  syncSeries(u) {
    const labels = this.overlays.map((o) => o.label);
    const drawn = u.series.slice(LIVE_SERIES).map((s) => s.label);
    if (JSON.stringify(drawn) === JSON.stringify(labels)) return;
    while (u.series.length > LIVE_SERIES) u.delSeries(LIVE_SERIES);
    for (const o of this.overlays) u.addSeries({ label: o.label, stroke: o.color, width: 1.5, dash: [6, 4], spanGaps: true, points: { show: false } });
  }

  // One redraw per chart: series, data and scales set inside a batch.
  redraw() {
    const length = joinCurves(this.buffers.length.data(), this.overlays.map((o) => o.length));
    const ret = joinCurves(this.buffers.ret.data(), this.overlays.map((o) => o.ret));
    const xMax = Math.max(this.total, ...length[0]);
    this.length.batch(() => {
      this.syncSeries(this.length);
      this.length.setData(length, false);
      this.length.setScale('x', { min: 0, max: xMax });
      if (this.episodeSteps) this.length.setScale('y', { min: 0, max: this.episodeSteps * 1.04 });
    });
    // The return axis spans the live band and every overlay.
    const bound = (columns, pick, start) => columns.reduce((b, c) => c.reduce((m, v) => (v == null ? m : pick(m, v)), b), start);
    const overlaid = ret.slice(LIVE_SERIES);
    const low = bound([ret[2], ...overlaid], Math.min, Infinity);
    const high = bound([ret[3], ...overlaid], Math.max, 0);
    this.ret.batch(() => {
      this.syncSeries(this.ret);
      this.ret.setData(ret, false);
      this.ret.setScale('x', { min: 0, max: xMax });
      if (Number.isFinite(low)) this.ret.setScale('y', { min: low, max: high });
    });
  }

  // The live curves become `evaluations` (evaluation events) at once: [] clears them.
  show(evaluations) {
    this.buffers.length.clear();
    this.buffers.ret.clear();
    for (const e of evaluations) addEvaluation(this.buffers, e, this.episodeSteps);
    this.redraw();
  }

  clear() {
    this.show([]);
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
