// The report of a point-cloud import, shown after an upload: the stages, the up axis, the
// grades and levels found, the points dropped and why, warnings, and a small preview of
// the ground's height (the job's result carries it; the server keeps nothing else of it).

const fmt = (v, d = 1) => (v === undefined || v === null ? '—' : Number(v).toFixed(d));

function row(table, label, value) {
  const tr = table.insertRow();
  tr.insertCell().textContent = label;
  tr.insertCell().textContent = value;
}

// Heights low to high, blue to yellow; no ground stays dark.
function drawGround(canvas, ground) {
  const ctx = canvas.getContext('2d');
  const { width, height, z } = ground;
  canvas.width = Math.max(1, width);
  canvas.height = Math.max(1, height);
  const img = ctx.createImageData(canvas.width, canvas.height);
  const known = z.filter((v) => v !== null);
  const lo = Math.min(...known), hi = Math.max(...known);
  for (let y = 0; y < height; ++y) {
    for (let x = 0; x < width; ++x) {
      const v = z[y * width + x];
      const at = ((height - 1 - y) * width + x) * 4;  // row 0 is the bottom (south)
      if (v === null) { img.data.set([24, 24, 28, 255], at); continue; }
      const t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
      img.data.set([Math.round(40 + 215 * t), Math.round(80 + 150 * t), Math.round(200 - 170 * t), 255], at);
    }
  }
  ctx.putImageData(img, 0, 0);
  return { lo, hi };
}

export function showImportReport(report) {
  const box = document.getElementById('import-report');
  const table = document.getElementById('import-table');
  const warnings = document.getElementById('import-warnings');
  table.replaceChildren();
  warnings.replaceChildren();
  if (!report) { box.hidden = true; return; }
  box.hidden = false;
  box.open = true;
  row(table, 'read', report.streamed ? 'in chunks' : 'whole');
  row(table, 'up axis', `${report.up_axis} (${report.up_detected ? 'found' : 'given'})`);
  row(table, 'floor tilt levelled', `${fmt(report.floor_tilt_deg, 2)}°`);
  row(table, 'grade p50 / p95 / max', `${fmt(report.grade_deg?.p50)}° / ${fmt(report.grade_deg?.p95)}° / ${fmt(report.grade_deg?.max)}°`);
  row(table, 'too steep', `${report.steep_patches} patches`);
  const levels = report.levels || [];
  row(table, 'levels', levels.map((l, i) => `${i === report.level ? '▶' : ''}${i}: ${fmt(l.floor_m2, 0)} m² at ${fmt(l.z_min)}…${fmt(l.z_max)} m`).join(', '));
  const d = report.dropped || {};
  row(table, 'dropped points', `${d.stray ?? 0} stray, ${d.isolated ?? 0} isolated, ${d.out_of_range ?? 0} out of range, ${d.non_finite ?? 0} not finite`);
  row(table, 'point spacing', `${fmt(report.point_spacing_m, 3)} m (voxel ${fmt(report.voxel_m, 2)} m)`);
  row(table, 'floor coverage', `${fmt(100 * report.floor_coverage, 0)} %`);
  for (const s of report.stages || []) row(table, `stage ${s.stage}`, `${s.points} points, ${fmt(s.ms, 0)} ms`);
  for (const w of report.warnings || []) {
    const li = document.createElement('li');
    li.textContent = w;
    warnings.append(li);
  }
  const canvas = document.getElementById('import-ground');
  if (report.ground && report.ground.width > 0 && report.ground.z.some((v) => v !== null)) {
    const { lo, hi } = drawGround(canvas, report.ground);
    canvas.hidden = false;
    document.getElementById('import-ground-legend').textContent =
      `ground height ${fmt(lo)} m (blue) to ${fmt(hi)} m (yellow), ${fmt(report.ground.cell_m, 2)} m a pixel`;
  } else {
    canvas.hidden = true;
    document.getElementById('import-ground-legend').textContent = '';
  }
}
