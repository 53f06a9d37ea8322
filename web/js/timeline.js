// Per-port instrument intervals from the event list of a session (stored events, then live ones), and
// their drawing as strips coloured by instrument type. Event kinds: the analytics engine's "insertion",
// "removal", "exchange" (detail.type = the instrument type) and the built-in analyzer's "insert"/"remove".
import { el, typeStyle, humanize, duration } from './ui.js';

export class PortTimeline {
  constructor(catalog) {
    this.catalog = catalog;   // code or name -> {name, type}
    this.ports = new Map();   // port -> {open: {from, type, code} | null, done: [{from, to, type, code}]}
    this.seen = new Set();    // event keys, so a live event already fetched is not counted twice
  }

  typeOf(event) {
    const d = event.detail || {};
    if (d.type) return d.type;
    const hit = this.catalog.get(event.code) || this.catalog.get(d.instrument);
    return hit ? hit.type : 'other';
  }

  port(name) {
    if (!this.ports.has(name)) this.ports.set(name, { open: null, done: [] });
    return this.ports.get(name);
  }

  add(event) {
    if (!event.port) return false;
    const key = [event.t_s, event.port, event.kind, event.code].join('|');
    if (this.seen.has(key)) return false;
    this.seen.add(key);
    const p = this.port(event.port);
    const t = event.t_s;
    const close = () => { if (p.open) { p.done.push({ ...p.open, to: t }); p.open = null; } };
    if (event.kind === 'insertion' || event.kind === 'insert' || event.kind === 'exchange') {
      close();
      p.open = { from: t, type: this.typeOf(event), code: event.code || (event.detail || {}).instrument || '' };
    } else if (event.kind === 'removal' || event.kind === 'remove') {
      close();
    }
    return true;
  }

  // The status' current instrument per port fills ports whose insertion happened before any event we saw.
  syncCurrent(ports, t_s) {
    for (const [name, code] of Object.entries(ports || {})) {
      const p = this.port(name);
      if (code && !p.open) {
        const hit = this.catalog.get(code);
        p.open = { from: t_s, type: hit ? hit.type : 'other', code };
      }
    }
  }

  current(name) {
    const p = this.ports.get(name);
    return p && p.open ? p.open : null;
  }
}

// An SVG strip per port, time 0..span_s; `now_s` closes open intervals, `marker_s` draws the predicted end.
export function drawStrips(timeline, portNames, now_s, span_s, options = {}) {
  const rowH = options.rowHeight || 22, labelW = options.labelWidth || 44, width = options.width || 1000;
  const names = portNames.length ? portNames : [...timeline.ports.keys()].sort();
  const height = names.length * (rowH + 6) + (options.axis ? 22 : 0);
  const x = (t) => labelW + (width - labelW) * Math.max(0, Math.min(1, t / Math.max(span_s, 1)));
  const svg = el('svg', { viewBox: `0 0 ${width} ${Math.max(height, rowH)}`, class: 'strips', role: 'img',
    'aria-label': 'Instrument use per port over time', preserveAspectRatio: 'none' });
  names.forEach((name, i) => {
    const y = i * (rowH + 6);
    svg.append(el('text', { x: 0, y: y + rowH * 0.75, class: 'strip-label', text: name }));
    svg.append(el('rect', { x: labelW, y, width: width - labelW, height: rowH, class: 'strip-bg' }));
    const p = timeline.ports.get(name);
    if (!p) return;
    const segs = p.done.concat(p.open ? [{ ...p.open, to: now_s }] : []);
    for (const s of segs) {
      const st = typeStyle(s.type);
      const x0 = x(s.from), x1 = Math.max(x(s.to), x0 + 2);
      const r = el('rect', { x: x0, y, width: x1 - x0, height: rowH, fill: st.colour, class: 'seg', 'data-type': s.type },
        el('title', { text: `${name}: ${s.code || st.label} (${humanize(s.type)}), ${duration(s.from)}–${duration(s.to)}` }));
      svg.append(r);
      if (x1 - x0 > 26) svg.append(el('text', { x: x0 + 4, y: y + rowH * 0.75, class: 'seg-letter', text: st.letter }));
    }
  });
  if (options.marker_s !== undefined && options.marker_s !== null && isFinite(options.marker_s)) {
    const mx = x(options.marker_s);
    svg.append(el('line', { x1: mx, x2: mx, y1: 0, y2: names.length * (rowH + 6), class: 'end-marker' }));
  }
  const nx = x(now_s);
  svg.append(el('line', { x1: nx, x2: nx, y1: 0, y2: names.length * (rowH + 6), class: 'now-marker' }));
  if (options.axis) {
    const y = names.length * (rowH + 6) + 16;
    const step = niceStep(span_s / 6);
    for (let t = 0; t <= span_s; t += step)
      svg.append(el('text', { x: x(t), y, class: 'axis-label', 'text-anchor': 'middle', text: duration(t) }));
  }
  return svg;
}

export function niceStep(raw) {
  const steps = [1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 900, 1200, 1800, 3600, 7200];
  return steps.find((s) => s >= raw) || 7200;
}

// The legend of the instrument types that appear.
export function legend(types) {
  return el('ul', { class: 'legend', 'aria-label': 'Instrument types' },
    [...types].map((t) => {
      const st = typeStyle(t);
      return el('li', {}, el('span', { class: 'swatch', style: { background: st.colour } }), `${st.letter} ${st.label}`);
    }));
}
