// Numbers for the status panel: steps, steps/s, achieved GFLOP/s, elapsed time and ETA, as text.

export function formatDuration(seconds) {
  if (!Number.isFinite(seconds) || seconds < 0) return '–';
  if (seconds < 60) return `${seconds.toFixed(1)} s`;
  const m = Math.floor(seconds / 60);
  const s = Math.round(seconds - 60 * m);
  return s === 60 ? `${m + 1} min 0 s` : `${m} min ${s} s`;
}

export function formatSteps(step, total) {
  const fmt = (n) => Math.round(n).toLocaleString('en-US');
  return total ? `${fmt(step)} / ${fmt(total)}` : fmt(step);
}

// Seconds left at the current rate (null when unknown).
export function eta(step, total, stepsPerSecond) {
  if (!(stepsPerSecond > 0) || !(total > 0)) return null;
  return Math.max(0, (total - step) / stepsPerSecond);
}

export function formatRate(stepsPerSecond) {
  return Number.isFinite(stepsPerSecond) && stepsPerSecond > 0 ? `${Math.round(stepsPerSecond).toLocaleString('en-US')} steps/s` : '–';
}

export function formatGflops(gflopsPerSecond) {
  return Number.isFinite(gflopsPerSecond) && gflopsPerSecond > 0 ? `${gflopsPerSecond.toFixed(1)} GFLOP/s` : '–';
}

export function formatBytes(bytes) {
  if (!(bytes > 0)) return '–';
  return bytes >= 1 << 20 ? `${(bytes / (1 << 20)).toFixed(0)} MB` : `${(bytes / 1024).toFixed(0)} kB`;
}
