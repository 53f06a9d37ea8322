// Shared page pieces: a small DOM builder, the colour-blind-safe palette (Okabe & Ito, 2008), number and
// time formats, the page header, the simulated-data banner and the "not for this token" message.
import { health, signOut, ApiError } from './api.js';

// el('div', {class: 'x', text: 'hi'}, child, ...); attributes through setAttribute, never innerHTML.
export function el(tag, attrs = {}, ...children) {
  const svg = ['svg', 'rect', 'line', 'circle', 'path', 'text', 'g', 'polyline', 'title', 'polygon'].includes(tag);
  const node = svg ? document.createElementNS('http://www.w3.org/2000/svg', tag) : document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === 'text') node.textContent = v;
    else if (k === 'style') Object.assign(node.style, v);
    else if (k.startsWith('on')) node.addEventListener(k.slice(2), v);
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children.flat(Infinity)) if (c !== null && c !== undefined && c !== false) node.append(c);
  return node;
}

// Okabe-Ito, then greys: every instrument type keeps a distinct colour and a letter, so that neither a
// colour-blind viewer nor a grey-scale print loses which is which.
export const TYPE_STYLE = {
  grasper:       { colour: '#0072B2', letter: 'G', label: 'Grasper' },
  hook:          { colour: '#E69F00', letter: 'H', label: 'Hook' },
  clip_applier:  { colour: '#D55E00', letter: 'C', label: 'Clip applier' },
  scissors:      { colour: '#CC79A7', letter: 'S', label: 'Scissors' },
  irrigator:     { colour: '#56B4E9', letter: 'I', label: 'Irrigator' },
  bipolar:       { colour: '#F0E442', letter: 'B', label: 'Bipolar' },
  needle_holder: { colour: '#009E73', letter: 'N', label: 'Needle holder' },
  specimen_bag:  { colour: '#BBBBBB', letter: 'Bg', label: 'Specimen bag' },
  retractor:     { colour: '#888888', letter: 'R', label: 'Retractor' },
  laparoscope:   { colour: '#FFFFFF', letter: 'L', label: 'Laparoscope' },
  other:         { colour: '#5A5A5A', letter: '?', label: 'Other' },
};
export function typeStyle(type) { return TYPE_STYLE[type] || TYPE_STYLE.other; }

// Alert rules as a coordinator reads them, and how urgent each is.
const RULES = {
  no_fly_zone: ['Tip in no-fly zone', 'safety'],
  tip_speed: ['Tip moving too fast', 'safety'],
  idle_instrument: ['Instrument left idle', 'safety'],
  phase_overrun: ['Phase overrunning', 'anomaly'],
  phase_out_of_order: ['Phase out of order', 'anomaly'],
  repeated_exchange: ['Repeated instrument exchange', 'anomaly'],
  about_to_finish: ['About to finish', 'info'],
  procedure_started: ['Procedure started', 'info'],
  procedure_ended: ['Procedure ended', 'info'],
};
export function ruleInfo(rule) {
  const r = RULES[rule];
  return r ? { label: r[0], severity: r[1] } : { label: humanize(rule), severity: 'anomaly' };
}

// An alert's one human sentence (the engine's detail), else its rule's label.
export function alertSentence(a) {
  const d = a.detail && typeof a.detail === 'object' ? a.detail.detail : a.detail;
  if (typeof d !== 'string' || !d) return ruleInfo(a.rule).label;
  // "phase 'CalotTriangleDissection' has run 1719 s" reads across a room as "Calot triangle dissection ... 29 min".
  return d.replace(/'([A-Za-z_]+)'/g, (_, name) => humanize(name)).replace(/\b(\d{3,}) s\b/g, (_, s) => minutes(Number(s)));
}

// "CalotTriangleDissection" -> "Calot triangle dissection", "clip_applier" -> "Clip applier".
export function humanize(name) {
  if (!name) return '';
  const s = String(name).replace(/_/g, ' ').replace(/([a-z])([A-Z])/g, '$1 $2').toLowerCase();
  return s.charAt(0).toUpperCase() + s.slice(1);
}

// 3725 -> "1:02:05", 65 -> "1:05".
export function duration(s) {
  if (s === null || s === undefined || !isFinite(s)) return '–';
  const neg = s < 0;
  s = Math.round(Math.abs(s));
  const h = Math.floor(s / 3600), m = Math.floor((s % 3600) / 60), sec = s % 60;
  const mm = h ? String(m).padStart(2, '0') : String(m);
  return (neg ? '−' : '') + (h ? h + ':' : '') + mm + ':' + String(sec).padStart(2, '0');
}
export function minutes(s) {
  if (s === null || s === undefined || !isFinite(s)) return '–';
  return Math.round(s / 60) + ' min';
}
export function clock(date) {
  return date.toLocaleTimeString([], { hour: '2-digit', minute: '2-digit', hourCycle: 'h23' });
}
export function num(v, digits = 1) {
  if (v === null || v === undefined || !isFinite(v)) return '–';
  const a = Math.abs(v);
  if (a >= 1000) return Math.round(v).toLocaleString();
  return Number(v).toFixed(a >= 100 ? 0 : digits);
}
export function pct(p) { return p === null || p === undefined || !isFinite(p) ? '–' : Math.round(p * 100) + ' %'; }

// The page header with its navigation, the connection state and sign-out.
export function header(title, active) {
  const nav = el('nav', { 'aria-label': 'Pages' },
    el('a', { href: 'board.html', 'aria-current': active === 'board' ? 'page' : null, text: 'Board' }),
    el('a', { href: 'trainee.html', 'aria-current': active === 'trainee' ? 'page' : null, text: 'Trainees' }),
    el('button', { type: 'button', class: 'signout', onclick: signOut, text: 'Sign out' }));
  const live = el('span', { id: 'live-state', class: 'live-state', role: 'status', text: '' });
  const h = el('header', { class: 'page-header' }, el('h1', { text: title }), live, nav);
  document.body.prepend(h);
  return h;
}

export function setLiveState(state) {
  const node = document.getElementById('live-state');
  if (!node) return;
  node.dataset.state = state;
  node.textContent = state === 'live' ? '● Live' : state === 'reconnecting' ? '○ Reconnecting…' : '';
}

// A banner on every page when the server says its data are simulated (`demo` in /healthz or the board).
let bannerShown = false;
export function showDemoBanner(detail) {
  if (bannerShown) return;
  bannerShown = true;
  const text = typeof detail === 'string' && detail ? detail
    : 'Simulated data: these rooms and sessions are generated by the demo, not real patients or trainees.';
  const banner = el('div', { class: 'demo-banner', role: 'note', id: 'demo-banner' }, el('strong', { text: 'SIMULATED · ' }), text);
  document.body.prepend(banner);
}
export async function checkDemo(extra) {
  const h = await health();
  const flag = (h && h.demo) || (extra && extra.demo);
  if (flag) showDemoBanner(typeof flag === 'object' ? flag.note : flag);
}

// Replaces `main` with a clear message for an error: 403 says what this token may see.
export function showError(main, error) {
  main.replaceChildren();
  let title = 'Something went wrong', text = error && error.message ? error.message : String(error);
  if (error instanceof ApiError && error.status === 403) {
    title = 'Not available with this sign-in';
    text = /trainee/.test(error.message)
      ? 'You are signed in as a trainee: you can see only your own sessions and pages.'
      : 'Your token’s role may not see this page (' + error.message + ').';
  } else if (error instanceof ApiError && error.status === 404) {
    title = 'Not found';
  }
  main.append(el('section', { class: 'message', role: 'alert', id: 'error-message' },
    el('h2', { text: title }), el('p', { text }),
    el('p', {}, el('a', { href: 'trainee.html', text: 'My pages' }), ' · ', el('a', { href: 'login.html', text: 'Sign in with another token' }))));
}
