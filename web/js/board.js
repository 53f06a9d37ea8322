// The coordinator's board: every room at once from GET /api/v1/board, kept live by the board's event
// stream (a snapshot, then "event", "alert", "status" and "session" messages naming room and session).
import { api, follow, requireLogin } from './api.js';
import { el, header, setLiveState, checkDemo, showDemoBanner, showError, humanize, duration, clock, minutes,
  pct, ruleInfo, typeStyle, TYPE_STYLE, alertSentence } from './ui.js';
import { PortTimeline, drawStrips, legend } from './timeline.js';

if (requireLogin()) start();

// A room is late when its predicted end passes the procedure type's expected duration by this much,
// seconds: five minutes is when a coordinator starts moving the next patient's slot.
const LATE_S = 300;

const state = {
  catalog: new Map(),      // instrument code/name -> {name, type}
  types: new Map(),        // procedure type id -> {name, expected_duration_s}
  rooms: new Map(),        // room id -> {id, name, session, status, ports: [..], card}
  sessions: new Map(),     // session id -> {info, timeline, alerts: [], ready, pending: [], started_ms}
};

async function start() {
  header('Operating rooms', 'board');
  document.getElementById('legend').append(legend(Object.keys(TYPE_STYLE)),
    el('p', { class: 'note', text: 'Ports are drawn as the surgeon faces them. Strips: instrument in each port since the start; ' +
      'white line now, dashed yellow line the predicted end. Late: predicted end more than 5 min past the procedure type’s expected duration.' }));
  const main = document.querySelector('main');
  try {
    const [board, instruments, types] = await Promise.all([api('/board'), api('/instruments'), api('/procedure-types')]);
    for (const i of instruments.instruments) {
      state.catalog.set(i.code, i);
      state.catalog.set(i.name, i);
    }
    for (const t of types.procedure_types) state.types.set(t.id, t);
    checkDemo(board);
    await applyBoard(board, main);
  } catch (e) {
    showError(main, e);
    return;
  }
  follow('/board/events', onMessage, (s, err) => {
    setLiveState(s);
    if (s === 'forbidden') showError(main, err);
  });
  setInterval(() => { for (const r of state.rooms.values()) render(r); }, 1000);
  main.addEventListener('keydown', arrowKeys);
}

async function applyBoard(board, main) {
  if (board.demo) showDemoBanner(board.demo);
  const grid = main.querySelector('.board') || main.appendChild(el('div', { class: 'board', id: 'board' }));
  for (const r of board.rooms) {
    let room = state.rooms.get(r.id);
    if (!room) {
      room = { id: r.id, name: r.name, ports: [], card: el('a', { class: 'room-card', href: `room.html?id=${r.id}`, 'data-room': r.id }) };
      state.rooms.set(r.id, room);
      grid.append(room.card);
      api(`/rooms/${r.id}/ports`).then((p) => { room.ports = p.ports; render(room); }).catch(() => {});
    }
    room.name = r.name;
    room.session = r.session;
    room.status = r.status;
    if (r.session) ensureSession(r.session, r.status);  // renders the room again when loaded
    render(room);
  }
  grid.setAttribute('aria-label', `${board.rooms.length} rooms`);
}

// Loads a session's description and stored events once; live events that arrive meanwhile wait.
async function ensureSession(id, status) {
  if (state.sessions.has(id)) return state.sessions.get(id);
  const s = { info: null, timeline: new PortTimeline(state.catalog), alerts: [], ready: false, pending: [], started_ms: Date.now() };
  state.sessions.set(id, s);
  try {
    const [info, events] = await Promise.all([api(`/sessions/${id}`), api(`/sessions/${id}/events`)]);
    s.info = info;
    if (info.started_at) s.started_ms = Date.parse(info.started_at);
    for (const e of events.events) s.timeline.add(e);
    s.alerts = events.alerts.slice();
  } catch {
    // The card shows what the board alone says; the next message or snapshot tries again.
    setTimeout(() => { if (state.sessions.get(id) === s && !s.info) state.sessions.delete(id); }, 2000);
  }
  if (status) s.timeline.syncCurrent(status.ports, status.t_s || 0);
  s.ready = true;
  for (const [ev, data] of s.pending) apply(s, ev, data);
  s.pending = [];
  for (const room of state.rooms.values()) if (room.session === id) render(room);
  return s;
}

function apply(s, ev, data) {
  if (ev === 'event') s.timeline.add(data);
  else if (ev === 'alert') s.alerts.push(data);
}

async function onMessage(ev, data) {
  if (ev === 'snapshot') {
    await applyBoard(data, document.querySelector('main'));
    return;
  }
  const room = state.rooms.get(data.room);
  if (!room) return;  // a room created after the snapshot shows with the next reconnection's snapshot
  if (ev === 'session') {
    if (data.state === 'running') { room.session = data.session; room.status = null; ensureSession(data.session).then(() => render(room)); }
    else if (data.state === 'stopped' && room.session === data.session) { room.session = null; room.status = null; }
    render(room);
    return;
  }
  if (room.session !== data.session) return;
  const s = state.sessions.get(data.session) || (await ensureSession(data.session));
  if (ev === 'status') room.status = data;
  else if (!s.ready) s.pending.push([ev, data]);
  else apply(s, ev, data);
  if (ev === 'status') s.timeline.syncCurrent(data.ports, data.t_s || 0);
  render(room);
}

function prediction(status) {
  const p = status && status.prediction;
  if (p) return { end: p.predicted_end_t_s, low: p.end_low_t_s, high: p.end_high_t_s, confidence: p.confidence, phase: p.phase };
  if (status && status.predicted_end_s !== null && status.predicted_end_s !== undefined)
    return { end: status.predicted_end_s, low: null, high: null, confidence: null, phase: null };
  return null;
}

function render(room) {
  const card = room.card;
  const s = room.session ? state.sessions.get(room.session) : null;
  const status = room.status;
  card.classList.toggle('idle', !room.session);
  const head = el('div', { class: 'card-head' }, el('h2', { class: 'room-name', text: room.name }));
  if (!room.session || !s) {
    card.replaceChildren(head, el('p', { class: 'idle-text', text: 'No procedure running' }),
      el('div', { class: 'ports-row' }, portLayout(room, null)));
    card.setAttribute('aria-label', `${room.name}: no procedure running`);
    return;
  }
  const info = s.info || {};
  const type = info.procedure_type ? state.types.get(info.procedure_type) : null;
  const what = info.kind === 'training' ? `Training · ${humanize(info.task)}` : type ? humanize(type.name) : 'Procedure';
  const elapsed = Math.max((Date.now() - s.started_ms) / 1000, (status && status.t_s) || 0);
  const dataAge = status && status.t_s !== undefined ? (Date.now() - s.started_ms) / 1000 - status.t_s : 0;
  const pred = prediction(status);
  const startDate = new Date(s.started_ms);
  let late = null;
  if (pred && type && type.expected_duration_s) late = pred.end - type.expected_duration_s;
  if (late !== null) head.append(el('span', { class: 'badge ' + (late > LATE_S ? 'late' : 'ontime'), text: late > LATE_S ? `Late +${minutes(late)}` : 'On time' }));
  const phaseName = status ? humanize(status.phase) : '–';
  const conf = pred && pred.confidence !== null ? pct(pred.confidence) : null;
  const endText = pred ? clock(new Date(s.started_ms + pred.end * 1000)) : '–';
  const interval = pred && pred.low !== null && pred.high !== null
    ? `${clock(new Date(s.started_ms + pred.low * 1000))}–${clock(new Date(s.started_ms + pred.high * 1000))}` : '';
  const remaining = pred ? pred.end - elapsed : null;

  const facts = el('dl', { class: 'facts' },
    el('div', {}, el('dt', { text: 'Elapsed' }), el('dd', { class: 'big elapsed', text: duration(elapsed) })),
    el('div', {}, el('dt', { text: 'Predicted end' }), el('dd', { class: 'big end', text: endText }),
      interval ? el('dd', { class: 'interval', text: `80 % range ${interval}` }) : null,
      remaining !== null ? el('dd', { class: 'interval', text: remaining > 0 ? `in ${minutes(remaining)}` : 'due now' }) : null));
  const phase = el('p', { class: 'phase' }, el('span', { class: 'phase-label', text: 'Phase ' }),
    el('strong', { class: 'phase-name', text: phaseName }), conf ? el('span', { class: 'confidence', text: ` ${conf} sure` }) : null);
  const span = Math.max(elapsed, pred ? (pred.high || pred.end) : 0, type ? type.expected_duration_s : 0, 60) * 1.03;
  const portNames = room.ports.length ? room.ports.map((p) => p.name) : [...s.timeline.ports.keys()].sort();
  const strips = drawStrips(s.timeline, portNames, Math.max(elapsed, (status && status.t_s) || 0), span,
    { marker_s: pred ? pred.end : null, width: 400, rowHeight: 24, labelWidth: 34 });
  const alerts = s.alerts.slice(-3).reverse();
  const alertList = el('ul', { class: 'alerts', 'aria-label': 'Latest alerts' },
    alerts.length ? alerts.map((a) => {
      const r = ruleInfo(a.rule);
      return el('li', { class: 'alert ' + r.severity },
        el('span', { class: 'alert-icon', 'aria-hidden': 'true', text: r.severity === 'safety' ? '⚠' : r.severity === 'anomaly' ? '!' : 'i' }),
        `${r.label}${a.port ? ' · ' + a.port : ''} · ${clock(new Date(s.started_ms + a.t_s * 1000))}`);
    }) : el('li', { class: 'alert none', text: 'No alerts' }));
  // Why late: the latest anomaly of the course (an overrunning phase, phases out of order, repeated exchanges).
  const anomaly = late !== null && late > LATE_S ? s.alerts.filter((a) => ruleInfo(a.rule).severity === 'anomaly').pop() : null;
  const why = anomaly ? el('p', { class: 'why', text: 'Why: ' + alertSentence(anomaly) }) : null;
  const stale = dataAge > 30 ? el('p', { class: 'stale', role: 'status', text: `No data for ${minutes(dataAge)}` }) : null;
  card.replaceChildren(...[head, el('p', { class: 'procedure', text: `${what} · started ${clock(startDate)}` }), facts, phase,
    why, el('div', { class: 'ports-row' }, portLayout(room, s), strips), stale, alertList].filter(Boolean));
  card.setAttribute('aria-label', `${room.name}: ${what}, elapsed ${duration(elapsed)}, phase ${phaseName}, predicted end ${endText}` +
    (late !== null && late > LATE_S ? `, late by ${minutes(late)}` : '') + `, ${s.alerts.length} alerts`);
}

// The ports as the surgeon faces them: rig.layout_xy ([x, y], surgeon's view, x right, y away from the
// surgeon) when the rig says, else side by side in name order. Each shows the instrument in it.
function portLayout(room, s) {
  const ports = room.ports.length ? room.ports : s ? [...s.timeline.ports.keys()].sort().map((name) => ({ name, rig: {} })) : [];
  const W = 180, H = 120;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'port-layout', role: 'img', 'aria-label': 'Ports, surgeon’s view' });
  if (!ports.length) return svg;
  const xy = ports.map((p, i) => (p.rig && Array.isArray(p.rig.layout_xy) ? p.rig.layout_xy : [i, 0]));
  const xs = xy.map((v) => v[0]), ys = xy.map((v) => v[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const sx = (v) => 24 + (W - 48) * (x1 > x0 ? (v - x0) / (x1 - x0) : 0.5);
  const sy = (v) => H - 38 - (H - 62) * (y1 > y0 ? (v - y0) / (y1 - y0) : 0.5);
  ports.forEach((p, i) => {
    const cur = s ? s.timeline.current(p.name) : null;
    const st = cur ? typeStyle(cur.type) : null;
    const g = el('g', { 'data-port': p.name, 'data-type': cur ? cur.type : 'empty', class: 'port' },
      el('circle', { cx: sx(xy[i][0]), cy: sy(xy[i][1]), r: 20, fill: st ? st.colour : 'none', class: cur ? 'port-busy' : 'port-empty' }),
      el('text', { x: sx(xy[i][0]), y: sy(xy[i][1]) + 6, 'text-anchor': 'middle', class: 'port-letter' + (st && isLight(st.colour) ? ' dark' : ''), text: st ? st.letter : '' }),
      el('text', { x: sx(xy[i][0]), y: sy(xy[i][1]) + 36, 'text-anchor': 'middle', class: 'port-name', text: p.name }),
      el('title', { text: `${p.name}: ${cur ? (cur.code || '') + ' (' + humanize(cur.type) + ')' : 'empty'}` }));
    svg.append(g);
  });
  return svg;
}

function isLight(hex) {
  const n = parseInt(hex.slice(1), 16);
  return 0.299 * (n >> 16) + 0.587 * ((n >> 8) & 255) + 0.114 * (n & 255) > 150;
}

// Arrow keys move between room cards in reading order; Enter opens the focused room.
function arrowKeys(e) {
  if (!['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown'].includes(e.key)) return;
  const cards = [...document.querySelectorAll('.room-card')];
  const i = cards.indexOf(document.activeElement);
  if (i < 0) return;
  const cols = Math.max(1, Math.round(cards[0].parentElement.clientWidth / cards[0].offsetWidth));
  const step = { ArrowLeft: -1, ArrowRight: 1, ArrowUp: -cols, ArrowDown: cols }[e.key];
  const next = cards[Math.max(0, Math.min(cards.length - 1, i + step))];
  next.focus();
  e.preventDefault();
}

