// Which of the display's ticks the 3D view draws on, under a frame-rate cap: a tick draws
// once a frame's worth of time has gathered (at 60 Hz and 32 frames/s, about every other
// tick). Time a busy main thread took from the ticks (a stall at Start, a flight check) is
// made up on the ticks after it, up to `catchUpMs` of it, so the second it fell in still
// counts the cap's frames; a longer stall is dropped, not drawn in a burst.
export class FramePacer {
  constructor(maxFps, { catchUpMs = 250 } = {}) {
    if (!(maxFps >= 0)) throw new RangeError('the frame cap must be 0 (none) or a positive rate');
    this.frameMs = maxFps > 0 ? 1000 / maxFps : 0;
    this.limitMs = Math.max(catchUpMs, 2 * this.frameMs);
    this.budget = 0;
    this.last = null;
  }

  // Whether to draw at this tick (`nowMs`, requestAnimationFrame's time).
  draws(nowMs) {
    if (!this.frameMs) return true;
    const tick = this.last === null ? this.frameMs : nowMs - this.last;
    this.last = nowMs;
    this.budget = Math.min(this.budget + tick, this.limitMs);
    // A millisecond of slack: ticks at 60 Hz come a little early or late.
    if (this.budget < this.frameMs - 1) return false;
    this.budget -= this.frameMs;
    return true;
  }
}
