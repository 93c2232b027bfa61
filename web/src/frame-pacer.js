// Which of the display's ticks the 3D view draws on, under a frame-rate cap: a tick draws
// once a frame's worth of time has gathered (at 60 Hz and 33 frames/s, about every other
// tick). Time a busy main thread took from the ticks (a stall at Start, a flight check) is
// made up on the ticks after it, so the second it fell in still counts the cap's frames;
// at most `catchUpMs` of it: the rest of a longer stall is dropped.
export class FramePacer {
  constructor(maxFps, { catchUpMs = 250 } = {}) {
    if (!(maxFps >= 0)) throw new RangeError('the frame cap must be 0 (none) or a positive rate');
    if (!(catchUpMs >= 0)) throw new RangeError('the catch-up must be 0 or more milliseconds');
    this.frameMs = maxFps > 0 ? 1000 / maxFps : 0;
    this.limitMs = Math.max(catchUpMs, 2 * this.frameMs);
    this.budget = 0;
    this.last = null;
  }

  // Whether to draw at this tick (`nowMs`, requestAnimationFrame's time).
  draws(nowMs) {
    if (!this.frameMs) return true;
    // A clock that stepped back (or a time that is not a number) adds nothing.
    const tick = this.last === null ? this.frameMs : Math.max(0, nowMs - this.last) || 0;
    this.last = nowMs;
    this.budget = Math.min(this.budget + tick, this.limitMs);
    // A millisecond of slack: ticks at 60 Hz come a little early or late.
    if (this.budget < this.frameMs - 1) return false;
    this.budget -= this.frameMs;
    return true;
  }
}
