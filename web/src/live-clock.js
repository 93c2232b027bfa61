// How many control steps a live flight owes for the real time since it last flew: real
// time in, whole steps out, the remainder kept. A slow turn (a long training chunk, a
// hidden tab) flies at most `maxSteps` at once and drops the rest: the drones slow down
// for a moment instead of catching up in a burst the page would never see.
export class LiveClock {
  constructor(dt, { maxSteps = 10 } = {}) {
    if (!(dt > 0)) throw new RangeError('the live clock needs a positive step');
    this.dt = dt;
    this.maxSteps = maxSteps;
    this.last = null;
    this.owed = 0; // seconds not yet flown
  }

  // Steps to fly now, at `nowMs` (performance.now()).
  steps(nowMs) {
    if (this.last === null) {
      this.last = nowMs;
      return 0;
    }
    this.owed += Math.max(0, nowMs - this.last) / 1000;
    this.last = nowMs;
    const n = Math.floor(this.owed / this.dt + 1e-9);
    if (n > this.maxSteps) {
      this.owed = 0;
      return this.maxSteps;
    }
    this.owed -= n * this.dt;
    return n;
  }

  restart() {
    this.last = null;
    this.owed = 0;
  }
}
