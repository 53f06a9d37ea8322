// Small SVG and canvas plots for the pages: line charts, metrics against the expert cohort (z-scores
// with the experts' ±1 and ±2 SD bands), tip paths in 2D and a rotatable 3D view.
import { el, num, humanize } from './ui.js';
import { niceStep } from './timeline.js';

// "peak_speed_mm_s" -> "Peak speed": the unit is written beside the value.
export function metricName(name) {
  return humanize(String(name).replace(/_(s|mm|rad|mm2|mm3|mm_s|mm_s2|mm_s3)$/, ''));
}

const PORT_COLOURS = ['#56B4E9', '#E69F00', '#009E73', '#CC79A7', '#F0E442', '#D55E00', '#0072B2'];
export function portColour(i) { return PORT_COLOURS[i % PORT_COLOURS.length]; }

function ticks(lo, hi, n = 5) {
  const raw = (hi - lo) / n;
  const mag = Math.pow(10, Math.floor(Math.log10(raw || 1)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9; v += step) out.push(Number(v.toFixed(10)));
  return out;
}

// series: [{name, points: [[x, y], ...], cls}]; x and y labels; optional y range.
export function lineChart(series, { xLabel = '', yLabel = '', yMin, yMax, width = 640, height = 260, title = '' } = {}) {
  const m = { l: 56, r: 16, t: title ? 26 : 12, b: 40 };
  const all = series.flatMap((s) => s.points);
  const svg = el('svg', { viewBox: `0 0 ${width} ${height}`, class: 'chart', role: 'img', 'aria-label': title || yLabel });
  if (title) svg.append(el('text', { x: m.l, y: 16, class: 'title', text: title }));
  if (!all.length) {
    svg.append(el('text', { x: width / 2, y: height / 2, 'text-anchor': 'middle', class: 'label', text: 'No data yet' }));
    return svg;
  }
  let x0 = Math.min(...all.map((p) => p[0])), x1 = Math.max(...all.map((p) => p[0]));
  let y0 = yMin ?? Math.min(...all.map((p) => p[1])), y1 = yMax ?? Math.max(...all.map((p) => p[1]));
  if (x1 === x0) { x0 -= 1; x1 += 1; }
  if (y1 === y0) { y0 -= 1; y1 += 1; }
  const X = (v) => m.l + (width - m.l - m.r) * (v - x0) / (x1 - x0);
  const Y = (v) => height - m.b - (height - m.t - m.b) * (v - y0) / (y1 - y0);
  for (const t of ticks(y0, y1)) {
    svg.append(el('line', { x1: m.l, x2: width - m.r, y1: Y(t), y2: Y(t), class: 'grid' }));
    svg.append(el('text', { x: m.l - 6, y: Y(t) + 4, 'text-anchor': 'end', class: 'label', text: num(t) }));
  }
  for (const t of ticks(x0, x1, 6))
    svg.append(el('text', { x: X(t), y: height - m.b + 16, 'text-anchor': 'middle', class: 'label', text: num(t, 0) }));
  svg.append(el('line', { x1: m.l, x2: width - m.r, y1: height - m.b, y2: height - m.b, class: 'axis' }));
  svg.append(el('text', { x: (m.l + width - m.r) / 2, y: height - 6, 'text-anchor': 'middle', class: 'label', text: xLabel }));
  svg.append(el('text', { x: 12, y: m.t + (height - m.t - m.b) / 2, class: 'label', 'text-anchor': 'middle',
    transform: `rotate(-90 12 ${m.t + (height - m.t - m.b) / 2})`, text: yLabel }));
  series.forEach((s, i) => {
    const colour = s.colour || portColour(i);
    if (s.points.length > 1)
      svg.append(el('polyline', { points: s.points.map((p) => `${X(p[0])},${Y(p[1])}`).join(' '), fill: 'none', stroke: colour, 'stroke-width': 3 }));
    if (s.points.length <= 60)
      for (const p of s.points) svg.append(el('circle', { cx: X(p[0]), cy: Y(p[1]), r: 5, fill: colour, stroke: '#000' }, el('title', { text: `${s.name}: ${num(p[1])}` })));
  });
  if (series.length > 1 || series[0].name)
    series.forEach((s, i) => {
      const lx = m.l + 10 + i * 150;
      svg.append(el('rect', { x: lx, y: m.t, width: 12, height: 12, fill: s.colour || portColour(i) }));
      svg.append(el('text', { x: lx + 16, y: m.t + 11, class: 'label', text: s.name }));
    });
  return svg;
}

// Each metric as a row: the experts' mean ±1 SD (dark band) and ±2 SD (light band), the trainee's value
// as a yellow diamond at its z-score, with value, unit and percentile among experts written beside it.
export function cohortChart(metrics, practiceNames = new Set()) {
  const rows = Object.entries(metrics).filter(([, m]) => m.z !== null && m.z !== undefined);
  const width = 760, rowH = 30, labelW = 250, valueW = 190, top = 26;
  const height = top + rows.length * rowH + 24;
  const svg = el('svg', { viewBox: `0 0 ${width} ${height}`, class: 'chart cohort', role: 'img',
    'aria-label': 'Your metrics against the expert cohort' });
  const zMax = 4;
  const X = (z) => labelW + (width - labelW - valueW) * (Math.max(-zMax, Math.min(zMax, z)) + zMax) / (2 * zMax);
  svg.append(el('text', { x: labelW, y: 14, class: 'label', text: 'experts: ±1 SD dark, ±2 SD light · ◆ you' }));
  rows.forEach(([name, m], i) => {
    const y = top + i * rowH;
    svg.append(el('rect', { x: X(-2), y: y + 4, width: X(2) - X(-2), height: rowH - 8, class: 'band-2' }));
    svg.append(el('rect', { x: X(-1), y: y + 4, width: X(1) - X(-1), height: rowH - 8, class: 'band' }));
    svg.append(el('line', { x1: X(0), x2: X(0), y1: y + 2, y2: y + rowH - 2, class: 'expert' }));
    const behind = practiceNames.has(name);
    svg.append(el('text', { x: labelW - 8, y: y + rowH / 2 + 5, 'text-anchor': 'end', class: 'label' + (behind ? ' title' : ''),
      text: (behind ? '▶ ' : '') + metricName(name) }));
    const cx = X(m.z), cy = y + rowH / 2;
    svg.append(el('polygon', { points: `${cx},${cy - 9} ${cx + 9},${cy} ${cx},${cy + 9} ${cx - 9},${cy}`, class: behind ? 'you behind' : 'you' },
      el('title', { text: `${metricName(name)}: ${num(m.value)} ${m.unit}, z = ${num(m.z, 2)}` })));
    svg.append(el('text', { x: width - valueW + 10, y: y + rowH / 2 + 5, class: 'label',
      text: `${num(m.value)} ${m.unit === '1' ? '' : m.unit} · ${m.percentile === null ? '–' : Math.round(m.percentile)}th pct` }));
  });
  const yb = top + rows.length * rowH + 14;
  for (const z of [-4, -2, 0, 2, 4]) svg.append(el('text', { x: X(z), y: yb, 'text-anchor': 'middle', class: 'label', text: z === 0 ? 'expert mean' : `${z > 0 ? '+' : ''}${z} SD` }));
  return svg;
}

// Tip paths projected on two room axes (mm), one colour per port, equal scale on both axes.
export function pathChart(byPort, ax, ay, { width = 420, height = 340, title = '' } = {}) {
  const m = 36;
  const svg = el('svg', { viewBox: `0 0 ${width} ${height}`, class: 'chart', role: 'img', 'aria-label': title });
  svg.append(el('text', { x: m, y: 16, class: 'title', text: title }));
  const pts = [...byPort.values()].flat();
  if (!pts.length) {
    svg.append(el('text', { x: width / 2, y: height / 2, 'text-anchor': 'middle', class: 'label', text: 'No tip positions' }));
    return svg;
  }
  const xs = pts.map((p) => p[ax]), ys = pts.map((p) => p[ay]);
  const cx = (Math.min(...xs) + Math.max(...xs)) / 2, cy = (Math.min(...ys) + Math.max(...ys)) / 2;
  const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1) * 1.1;
  const s = Math.min(width - 2 * m, height - 2 * m) / span;
  const X = (v) => width / 2 + (v - cx) * s, Y = (v) => height / 2 + 10 - (v - cy) * s;
  const names = 'xyz';
  const bar = niceStep(span / 4);
  svg.append(el('line', { x1: m, x2: m + bar * s, y1: height - 12, y2: height - 12, class: 'axis', 'stroke-width': 3 }));
  svg.append(el('text', { x: m + bar * s + 6, y: height - 8, class: 'label', text: `${bar} mm   (${names[ax]} →, ${names[ay]} ↑)` }));
  [...byPort.entries()].forEach(([port, list], i) => {
    svg.append(el('polyline', { points: list.map((p) => `${X(p[ax]).toFixed(1)},${Y(p[ay]).toFixed(1)}`).join(' '),
      fill: 'none', stroke: portColour(i), 'stroke-width': 1.6, 'stroke-linejoin': 'round' }));
    svg.append(el('text', { x: width - m - 40, y: 16 + 16 * i, class: 'label', style: { fill: portColour(i) }, text: port }));
  });
  return svg;
}

// A 3D view of the tip paths on a canvas: drag or use the arrow keys to turn it, + and - to zoom.
export class View3D {
  constructor(byPort) {
    this.byPort = byPort;
    this.yaw = -0.6; this.pitch = 0.5; this.zoom = 1;
    this.canvas = el('canvas', { class: 'view3d', tabindex: 0, role: 'img',
      'aria-label': 'Tip paths in 3D. Arrow keys turn the view, plus and minus zoom.' });
    const pts = [...byPort.values()].flat();
    this.centre = [0, 1, 2].map((k) => pts.length ? (Math.min(...pts.map((p) => p[k])) + Math.max(...pts.map((p) => p[k]))) / 2 : 0);
    this.span = pts.length ? Math.max(...[0, 1, 2].map((k) => Math.max(...pts.map((p) => p[k])) - Math.min(...pts.map((p) => p[k]))), 1) : 1;
    let drag = null;
    this.canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; this.canvas.setPointerCapture(e.pointerId); });
    this.canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.yaw += (e.clientX - drag[0]) * 0.01; this.pitch += (e.clientY - drag[1]) * 0.01;
      drag = [e.clientX, e.clientY]; this.draw();
    });
    this.canvas.addEventListener('pointerup', () => { drag = null; });
    this.canvas.addEventListener('keydown', (e) => {
      const k = { ArrowLeft: [-0.1, 0], ArrowRight: [0.1, 0], ArrowUp: [0, -0.1], ArrowDown: [0, 0.1] }[e.key];
      if (k) { this.yaw += k[0]; this.pitch += k[1]; }
      else if (e.key === '+' || e.key === '=') this.zoom *= 1.15;
      else if (e.key === '-') this.zoom /= 1.15;
      else return;
      e.preventDefault(); this.draw();
    });
    new ResizeObserver(() => this.draw()).observe(this.canvas);
  }

  project(p, w, h) {
    const [x, y, z] = [p[0] - this.centre[0], p[1] - this.centre[1], p[2] - this.centre[2]];
    const cy = Math.cos(this.yaw), sy = Math.sin(this.yaw), cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
    const x1 = cy * x - sy * y, y1 = sy * x + cy * y;
    const y2 = cp * y1 - sp * z;  // room z points down into the room: screen up is -z
    const s = this.zoom * 0.8 * Math.min(w, h) / this.span;
    return [w / 2 + x1 * s, h / 2 + y2 * s];
  }

  draw() {
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (!w || !h) return;
    c.width = w * dpr; c.height = h * dpr;
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#000'; g.fillRect(0, 0, w, h);
    const L = this.span / 2;
    const axes = [[[L, 0, 0], 'x', '#D55E00'], [[0, L, 0], 'y', '#009E73'], [[0, 0, L], 'z', '#56B4E9']];
    const o = this.project(this.centre, w, h);
    g.lineWidth = 2; g.font = '14px sans-serif';
    for (const [d, name, colour] of axes) {
      const q = this.project([this.centre[0] + d[0], this.centre[1] + d[1], this.centre[2] + d[2]], w, h);
      g.strokeStyle = colour; g.beginPath(); g.moveTo(o[0], o[1]); g.lineTo(q[0], q[1]); g.stroke();
      g.fillStyle = colour; g.fillText(name, q[0] + 4, q[1]);
    }
    [...this.byPort.values()].forEach((list, i) => {
      g.strokeStyle = portColour(i); g.lineWidth = 1.8; g.beginPath();
      list.forEach((p, j) => { const q = this.project(p, w, h); if (j) g.lineTo(q[0], q[1]); else g.moveTo(q[0], q[1]); });
      g.stroke();
    });
    g.fillStyle = '#c8ccd2';
    g.fillText(`drag or arrow keys to turn · ${Math.round(L)} mm half-axes`, 10, h - 10);
  }
}
