// The flight readiness table (core/rl/readiness.hpp, `rotorlab eval --readiness`): what the
// worker's report becomes on the page, one row per condition and per figure eight, and the
// verdict. Plain functions over the report, so Jest checks them without a browser.

const percent = (x) => `${(100 * x).toFixed(1)} %`;

// Rows of cells: condition, hover survival, hover error xy in m, verdict ("yes" / "NO");
// the figure eights' RMSE in m (or "lost control") without a verdict.
export function readinessRows(report) {
  if (!report || !Array.isArray(report.conditions)) throw new TypeError('a readiness report needs its conditions');
  const rows = report.conditions.map((c) => ({
    cells: [c.name, percent(c.hover_survival), c.hover_position_error_xy_m === null ? '–' : c.hover_position_error_xy_m.toFixed(3), c.passes ? 'yes' : 'NO'],
    passes: c.passes,
  }));
  for (const f of report.figure_eight || []) {
    rows.push({ cells: [`figure eight, period ${f.period_s} s`, '', f.lost_control ? 'lost control' : `RMSE ${f.rmse_m.toFixed(3)}`, ''], passes: null });
  }
  return rows;
}

export function readinessVerdict(report) {
  const passing = report.conditions.filter((c) => c.passes).length;
  const rule = report.rule;
  return `${report.ready ? 'Ready' : 'NOT ready'}: ${passing} of ${report.conditions.length} conditions pass (hover survival ≥ ${(100 * rule.min_hover_survival).toFixed(0)} %, error ≤ ${rule.max_hover_error_xy_m} m in xy); the downloaded header carries this table.`;
}

// Fills `table` (a <table> element) with the report.
export function renderReadiness(table, report) {
  const doc = table.ownerDocument;
  table.replaceChildren();
  const head = table.createTHead().insertRow();
  for (const h of ['Condition', 'Hover survival', 'xy error (m)', 'Passes']) {
    const th = doc.createElement('th');
    th.textContent = h;
    head.appendChild(th);
  }
  const body = table.createTBody();
  for (const row of readinessRows(report)) {
    const tr = body.insertRow();
    if (row.passes === false) tr.className = 'fails';
    for (const text of row.cells) tr.insertCell().textContent = text;
  }
}
