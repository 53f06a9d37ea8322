// A room's page: today's procedure in full. The observed phases against the model's expected plan, the
// ports' instrument strips, every event, the alert history and how the predicted end moved. Live from
// the room's event stream; a room with nothing running shows its latest session.
import { api, follow, requireLogin } from './api.js';
import { el, header, setLiveState, checkDemo, showError, humanize, duration, clock, minutes, pct, ruleInfo, TYPE_STYLE, alertSentence } from './ui.js';
import { PortTimeline, drawStrips, legend, niceStep } from './timeline.js';

const PHASE_COLOURS = ['#0072B2', '#E69F00', '#009E73', '#CC79A7', '#56B4E9', '#D55E00', '#F0E442'];
const params = new URLSearchParams(location.search);
const main = document.querySelector('main');
const roomId = Number(params.get('id'));
const state = { room: null, session: null, info: null, type: null, status: null, events: [], alerts: [], predictions: [],
  timeline: null, catalog: new Map(), ports: [], started_ms: Date.now(), plan: null };

if (requireLogin()) start().catch((e) => showError(main, e));

async function start() {
  header('Room', 'board');
  checkDemo();
  if (!roomId) throw new Error('The address names no room (room.html?id=N).');
  const [room, ports, instruments, types] = await Promise.all([api(`/rooms/${roomId}`), api(`/rooms/${roomId}/ports`),
    api('/instruments'), api('/procedure-types')]);
  state.room = room;
  state.ports = ports.ports.map((p) => p.name);
  for (const i of instruments.instruments) { state.catalog.set(i.code, i); state.catalog.set(i.name, i); }
  state.types = new Map(types.procedure_types.map((t) => [t.id, t]));
  document.querySelector('.page-header h1').textContent = room.name;
  document.title = `Smart-Trocar · ${room.name}`;
  follow(`/rooms/${roomId}/events`, onMessage, (s, err) => { setLiveState(s); if (s === 'forbidden') showError(main, err); });
  setInterval(render, 1000);
}

async function load(sessionId) {
  const [info, events] = await Promise.all([api(`/sessions/${sessionId}`), api(`/sessions/${sessionId}/events`)]);
  state.session = sessionId;
  state.info = info;
  state.type = info.procedure_type ? state.types.get(info.procedure_type) : null;
  state.started_ms = info.started_at ? Date.parse(info.started_at) : Date.now();
  state.events = events.events;
  state.alerts = events.alerts;
  state.timeline = new PortTimeline(state.catalog);
  for (const e of state.events) state.timeline.add(e);
  // The prediction history: the live analysis' while running, the final analysis' once stopped.
  const t = await api(`/sessions/${sessionId}/timeline`).catch(() => null);
  const proc = t && t.timeline && t.timeline.procedure;
  state.predictions = (t && t.status && t.status.predictions) || (proc && proc.predictions) || [];
  if (proc && proc.plan) state.plan = proc.plan;
  if (t && t.status) { state.status = t.status; absorbStatus(t.status); }
}

async function onMessage(ev, data) {
  if (ev === 'snapshot') {
    if (data && data.session) {
      if (state.session !== data.session) await load(data.session);
      state.status = data.status;
    } else if (!state.session) {
      const list = await api(`/sessions?room=${roomId}&limit=1000`);
      const last = list.sessions.filter((s) => s.state !== 'created').pop();
      if (last) await load(last.id);
    }
    absorbStatus(state.status);
    render();
    return;
  }
  if (ev === 'session' && data.state === 'running' && data.session !== state.session) {
    await load(data.session);
    state.status = null;
  }
  if (data.session !== state.session) return;
  if (ev === 'event') { state.events.push(data); state.timeline.add(data); }
  else if (ev === 'alert') state.alerts.push(data);
  else if (ev === 'status') { state.status = data; absorbStatus(data); }
  else if (ev === 'session') state.info = await api(`/sessions/${state.session}`);
  render();
}

function absorbStatus(status) {
  if (!status) return;
  if (status.plan) state.plan = status.plan;
  if (state.timeline) state.timeline.syncCurrent(status.ports, status.t_s || 0);
  const p = status.prediction;
  if (p && !state.predictions.some((q) => q.t_s === p.t_s)) state.predictions.push(p);
}

function render() {
  if (!state.room) return;
  if (!state.session) {
    main.replaceChildren(el('section', { class: 'panel' }, el('h2', { text: 'No procedure today yet' }),
      el('p', { text: 'This page follows the room live: it fills in when a session starts.' })));
    return;
  }
  const info = state.info, status = state.status, live = info.state === 'running';
  const elapsed = live ? Math.max((Date.now() - state.started_ms) / 1000, (status && status.t_s) || 0)
    : info.stopped_at ? (Date.parse(info.stopped_at) - state.started_ms) / 1000 : 0;
  const p = status && status.prediction;
  const what = info.kind === 'training' ? `Training · ${humanize(info.task)}` : state.type ? humanize(state.type.name) : 'Procedure';
  const planTotal = state.plan ? state.plan.reduce((a, ph) => a + ph.median_s * (ph.presence ?? 1), 0) : 0;
  const span = Math.max(elapsed, p ? p.end_high_t_s : 0, planTotal, state.type ? state.type.expected_duration_s : 0, 60) * 1.03;

  const summary = el('section', { class: 'panel', id: 'room-summary' },
    el('h2', { text: `${what} · session #${state.session} · ${live ? 'running' : info.state}` }),
    el('dl', { class: 'facts' },
      el('div', {}, el('dt', { text: 'Started' }), el('dd', { class: 'big', text: clock(new Date(state.started_ms)) })),
      el('div', {}, el('dt', { text: live ? 'Elapsed' : 'Duration' }), el('dd', { class: 'big', text: duration(elapsed) })),
      el('div', {}, el('dt', { text: 'Phase' }), el('dd', { class: 'big', text: status ? humanize(status.phase) : '–' }),
        p ? el('dd', { class: 'interval', text: `${pct(p.confidence)} sure, ${duration(p.elapsed_in_phase_s)} in phase` }) : null),
      p ? el('div', {}, el('dt', { text: 'Predicted end' }), el('dd', { class: 'big', text: clock(new Date(state.started_ms + p.predicted_end_t_s * 1000)) }),
        el('dd', { class: 'interval', text: `80 % range ${clock(new Date(state.started_ms + p.end_low_t_s * 1000))}–${clock(new Date(state.started_ms + p.end_high_t_s * 1000))}, in ${minutes(p.predicted_end_t_s - elapsed)}` })) : null));

  const phases = el('section', { class: 'panel', id: 'phase-plan' }, el('h2', { text: 'Phases: observed against the expected plan' }),
    phaseChart(span, elapsed), phaseLegend(), el('p', { class: 'note', text: state.plan
      ? 'Expected: the model’s median duration of each phase laid end to end from the start; the whiskers span its 10–90 % range.'
      : 'The model’s plan comes with the live status or the final analysis; this session has neither yet.' }));
  const strips = el('section', { class: 'panel', id: 'port-strips' }, el('h2', { text: 'Instruments per port' }),
    drawStrips(state.timeline, state.ports, elapsed, span, { axis: true, rowHeight: 28, marker_s: p ? p.predicted_end_t_s : null }),
    legend(Object.keys(TYPE_STYLE)));
  const preds = el('section', { class: 'panel', id: 'prediction-history' }, el('h2', { text: 'How the predicted end moved' }), predictionChart());
  const alerts = el('section', { class: 'panel', id: 'alert-history' }, el('h2', { text: `Alerts (${state.alerts.length})` }),
    table(['Time', 'Port', 'Alert', 'Detail'], state.alerts.slice().reverse().map((a) => {
      const r = ruleInfo(a.rule);
      return [duration(a.t_s), a.port || '–', el('span', { class: 'alert ' + r.severity, text: r.label }), alertSentence(a)];
    })));
  const events = el('section', { class: 'panel', id: 'event-list' }, el('h2', { text: `Events (${state.events.length})` }),
    table(['Time', 'Port', 'Event', 'Instrument'], state.events.slice().reverse().map((e) => [duration(e.t_s), e.port || '–',
      e.kind === 'phase' ? `Phase: ${humanize((e.detail || {}).phase)}` : humanize(e.kind),
      e.code ? `${e.code}${e.detail && e.detail.type ? ' (' + humanize(e.detail.type) + ')' : ''}` : ''])));
  const focusId = document.activeElement && document.activeElement.id;
  main.replaceChildren(summary, phases, strips, el('div', { class: 'grid-2' }, preds, alerts), events);
  if (focusId) document.getElementById(focusId)?.focus();
}

function table(headers, rows) {
  if (!rows.length) return el('p', { class: 'note', text: 'None yet.' });
  return el('table', {}, el('thead', {}, el('tr', {}, headers.map((h) => el('th', { text: h })))),
    el('tbody', {}, rows.map((r) => el('tr', {}, r.map((c) => el('td', {}, c))))));
}

function phaseChart(span, now) {
  const W = 1000, labelW = 90, rowH = 34, H = 2 * (rowH + 10) + 26;
  const X = (t) => labelW + (W - labelW) * Math.max(0, Math.min(1, t / span));
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'chart', role: 'img', 'aria-label': 'Observed phases against the expected plan' });
  const row = (i, label) => { svg.append(el('text', { x: 0, y: i * (rowH + 10) + rowH * 0.7, class: 'title', text: label })); return i * (rowH + 10); };
  const colourOf = new Map();
  (state.plan || []).forEach((ph, i) => colourOf.set(ph.phase, PHASE_COLOURS[i % PHASE_COLOURS.length]));
  const y0 = row(0, 'Expected');
  let t = 0;
  for (const ph of state.plan || []) {
    const d = ph.median_s * (ph.presence ?? 1);
    const c = colourOf.get(ph.phase);
    svg.append(el('rect', { x: X(t), y: y0, width: Math.max(X(t + d) - X(t), 1), height: rowH, fill: c, class: 'plan' },
      el('title', { text: `${humanize(ph.phase)}: median ${duration(ph.median_s)} (10–90 %: ${duration(ph.p10_s)}–${duration(ph.p90_s)})` })));
    svg.append(el('line', { x1: X(t + ph.p10_s), x2: X(t + ph.p90_s), y1: y0 + rowH + 3, y2: y0 + rowH + 3, stroke: c, 'stroke-width': 3 }));
    fitLabel(svg, X(t), X(t + d), y0 + rowH * 0.68, ph.phase);
    t += d;
  }
  const y1 = row(1, 'Observed');
  const phaseEvents = state.events.filter((e) => e.kind === 'phase');
  phaseEvents.forEach((e, i) => {
    const name = (e.detail || {}).phase;
    const to = i + 1 < phaseEvents.length ? phaseEvents[i + 1].t_s : now;
    if (!name || name === 'idle') return;
    const c = colourOf.get(name) || '#888888';
    svg.append(el('rect', { x: X(e.t_s), y: y1, width: Math.max(X(to) - X(e.t_s), 1), height: rowH, fill: c, class: 'observed' },
      el('title', { text: `${humanize(name)}: ${duration(e.t_s)}–${duration(to)}` })));
    fitLabel(svg, X(e.t_s), X(to), y1 + rowH * 0.68, name);
  });
  svg.append(el('line', { x1: X(now), x2: X(now), y1: 0, y2: 2 * (rowH + 10), class: 'now-marker' }));
  const step = niceStep(span / 8);
  for (let s = 0; s <= span; s += step)
    svg.append(el('text', { x: X(s), y: H - 4, 'text-anchor': 'middle', class: 'label', text: duration(s) }));
  return svg;
}

// A phase name inside its bar, shortened to what fits (about 9 px a character), or nothing.
function fitLabel(svg, x0, x1, y, phase) {
  const fits = Math.floor((x1 - x0 - 8) / 9);
  let text = humanize(phase);
  if (fits < 4) return;
  if (text.length > fits) text = text.slice(0, fits - 1) + '…';
  svg.append(el('text', { x: x0 + 4, y, class: 'seg-letter', text }));
}

function phaseLegend() {
  return el('ul', { class: 'legend', 'aria-label': 'Phases' }, (state.plan || []).map((ph, i) =>
    el('li', {}, el('span', { class: 'swatch', style: { background: PHASE_COLOURS[i % PHASE_COLOURS.length] } }), humanize(ph.phase))));
}

// Predicted end (minutes from the start) against the time it was made, with its 80 % range.
function predictionChart() {
  const ps = state.predictions;
  const W = 640, H = 260, m = { l: 56, r: 16, t: 12, b: 40 };
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'chart', role: 'img', 'aria-label': 'Predicted end over time' });
  if (!ps.length) {
    svg.append(el('text', { x: W / 2, y: H / 2, 'text-anchor': 'middle', class: 'label', text: 'No prediction yet' }));
    return svg;
  }
  const xs = ps.map((p) => p.t_s), lo = Math.min(...ps.map((p) => p.end_low_t_s)), hi = Math.max(...ps.map((p) => p.end_high_t_s));
  const x0 = Math.min(...xs), x1 = Math.max(...xs, x0 + 60);
  const X = (t) => m.l + (W - m.l - m.r) * (t - x0) / (x1 - x0), Y = (t) => H - m.b - (H - m.t - m.b) * (t - lo) / Math.max(hi - lo, 1);
  const band = ps.map((p) => `${X(p.t_s)},${Y(p.end_high_t_s)}`).concat(ps.slice().reverse().map((p) => `${X(p.t_s)},${Y(p.end_low_t_s)}`));
  svg.append(el('polygon', { points: band.join(' '), class: 'band-2' }));
  svg.append(el('polyline', { points: ps.map((p) => `${X(p.t_s)},${Y(p.predicted_end_t_s)}`).join(' '), class: 'series' }));
  const step = niceStep((hi - lo) / 5);
  for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
    svg.append(el('line', { x1: m.l, x2: W - m.r, y1: Y(v), y2: Y(v), class: 'grid' }));
    svg.append(el('text', { x: m.l - 6, y: Y(v) + 4, 'text-anchor': 'end', class: 'label', text: duration(v) }));
  }
  svg.append(el('text', { x: (W + m.l) / 2, y: H - 6, 'text-anchor': 'middle', class: 'label',
    text: `predicted end since start (line), 80 % range (band); predictions made ${duration(x0)}–${duration(x1)}` }));
  return svg;
}
