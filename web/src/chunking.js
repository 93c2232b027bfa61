// How many training steps the worker runs before it looks at its messages again. The
// cost of a step changes as training goes (critic updates from 15k steps, actor updates
// from 30k, evaluations), so the size follows a running estimate of the time per step
// to keep each chunk near the target (default 25 ms: replies within ~50 ms).

export class ChunkSizer {
  constructor({ targetMs = 25, min = 10, max = 20000, initial = 200, smoothing = 0.3 } = {}) {
    this.targetMs = targetMs;
    this.min = min;
    this.max = max;
    this.smoothing = smoothing;
    this.msPerStep = null;
    this.initial = initial;
  }

  // Steps for the next chunk.
  next() {
    if (this.msPerStep === null) return this.initial;
    const n = Math.round(this.targetMs / Math.max(this.msPerStep, 1e-6));
    return Math.min(this.max, Math.max(this.min, n));
  }

  // After a chunk of `steps` that took `ms`.
  record(steps, ms) {
    if (!(steps > 0) || !(ms >= 0)) return;
    const sample = ms / steps;
    // A chunk far over budget (a step got much dearer, e.g. the first critic update)
    // takes effect at once; otherwise smooth out timer noise.
    if (this.msPerStep === null || sample > 2 * this.msPerStep) this.msPerStep = sample;
    else this.msPerStep += this.smoothing * (sample - this.msPerStep);
  }
}

// Steps per second over a sliding window of (time ms, step) samples.
export class RateMeter {
  constructor(windowMs = 2000) {
    this.windowMs = windowMs;
    this.samples = [];
  }
  add(timeMs, step) {
    this.samples.push([timeMs, step]);
    while (this.samples.length > 2 && timeMs - this.samples[0][0] > this.windowMs) this.samples.shift();
  }
  rate() {
    if (this.samples.length < 2) return 0;
    const [t0, s0] = this.samples[0];
    const [t1, s1] = this.samples[this.samples.length - 1];
    return t1 > t0 ? ((s1 - s0) * 1000) / (t1 - t0) : 0;
  }
  reset() {
    this.samples = [];
  }
}
