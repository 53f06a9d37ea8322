// Trainee and instructor pages. Without ?id: the trainee list (instructors, admins); a trainee token,
// which may not list trainees, is taken to its own page. With ?id=N[&session=M]: session list, score card,
// metrics against the expert cohort, tip paths in 2D and 3D, learning curve and FLS progress per task.
import { api, requireLogin, ApiError, token } from './api.js';
import { el, header, checkDemo, showError, humanize, num, pct, duration } from './ui.js';
import { lineChart, cohortChart, pathChart, View3D, portColour, metricName } from './plots.js';

// FLS proficiency levels as published (../shared/data/fls/fls_reference_values.csv): time at or under the
// proficiency time, repeated as the rule says. The trocar system cannot see accuracy errors (drops, cuts
// off the line), so this page judges the time criterion only and says so.
const FLS = {
  peg_transfer: { time_s: 48, consecutive: 2, nonconsecutive: 10 },
  pattern_cut: { time_s: 98, consecutive: 2, nonconsecutive: 0 },
  ligating_loop: { time_s: 53, consecutive: 2, nonconsecutive: 0 },
  extracorporeal_suture: { time_s: 136, consecutive: 2, nonconsecutive: 0 },
  intracorporeal_suture: { time_s: 112, consecutive: 2, nonconsecutive: 10 },
};

const params = new URLSearchParams(location.search);
const main = document.querySelector('main');
if (requireLogin()) start().catch((e) => showError(main, e));

async function start() {
  header('Training', 'trainee');
  checkDemo();
  const id = params.get('id');
  if (!id) return listOrSelf();
  if (!/^[0-9]+$/.test(id)) throw new Error('The address names no trainee.');
  return traineePage(Number(id));
}

async function listOrSelf() {
  try {
    const list = await api('/trainees');
    main.replaceChildren(el('section', { class: 'panel' }, el('h2', { text: 'Trainees' }),
      el('table', {}, el('thead', {}, el('tr', {}, el('th', { text: 'Name' }), el('th', { text: 'Level' }))),
        el('tbody', {}, list.trainees.map((t) => el('tr', {},
          el('td', {}, el('a', { href: `trainee.html?id=${t.id}`, text: t.name })), el('td', { text: humanize(t.level) })))))));
  } catch (e) {
    if (!(e instanceof ApiError && e.status === 403)) throw e;
    // A trainee token: its own sessions name its trainee.
    const mine = await api('/sessions?limit=1');
    if (!mine.sessions.length || !mine.sessions[0].trainee)
      throw new Error('You have no training sessions yet: your page appears after your first session.');
    location.replace(`trainee.html?id=${mine.sessions[0].trainee}`);
  }
}

async function allSessions(trainee) {
  const out = [];
  let after = 0;
  for (;;) {
    const page = await api(`/sessions?trainee=${trainee}&limit=1000&after=${after}`);
    out.push(...page.sessions);
    if (!page.next_after) return out;
    after = page.next_after;
  }
}

async function traineePage(id) {
  const [trainee, progress, sessions] = await Promise.all([api(`/trainees/${id}`), api(`/trainees/${id}/progress`), allSessions(id)]);
  document.title = `Smart-Trocar · ${trainee.name}`;
  const stopped = sessions.filter((s) => s.state === 'stopped');
  const wanted = params.get('session') ? Number(params.get('session')) : stopped.length ? stopped[stopped.length - 1].id : null;
  const scores = new Map(progress.sessions.map((p) => [p.session, p.score]));

  const head = el('section', { class: 'panel', id: 'trainee-head' },
    el('h2', { text: trainee.name }),
    el('p', { class: 'level-sub', text: `Level on record: ${humanize(trainee.level)} · ${sessions.length} sessions, ${stopped.length} finished` }));
  const list = el('section', { class: 'panel', id: 'session-list' }, el('h2', { text: 'Sessions' }),
    el('table', {}, el('thead', {}, el('tr', {}, ['Session', 'Task', 'Started', 'State', 'Score', 'Report'].map((h) =>
      el('th', { class: h === 'Score' ? 'num' : null, text: h })))),
    el('tbody', {}, sessions.slice().reverse().map((s) => el('tr', { class: s.id === wanted ? 'selected' : null },
      el('td', {}, s.state === 'stopped' ? el('a', { href: `trainee.html?id=${id}&session=${s.id}`, 'aria-current': s.id === wanted ? 'true' : null, text: `#${s.id}` }) : `#${s.id}`),
      el('td', { text: humanize(s.task || s.kind) }),
      el('td', { text: s.started_at ? new Date(s.started_at).toLocaleString() : '–' }),
      el('td', { text: s.state }),
      el('td', { class: 'num', text: num(scores.get(s.id)) }),
      el('td', {}, s.state === 'stopped' ? reportLinks(s.id) : '–'))))));
  const detail = el('div', { id: 'session-detail' });
  const history = el('div', { class: 'grid-2' }, learningCurve(progress), el('section', { class: 'panel', id: 'fls' }, el('h2', { text: 'FLS progress per task' }), el('p', { class: 'note', text: 'Loading…' })));
  main.replaceChildren(head, detail, history, list);
  if (wanted) await sessionDetail(detail, wanted);
  else detail.append(el('section', { class: 'panel' }, el('p', { text: 'No finished session yet.' })));
  flsProgress(history.querySelector('#fls'), stopped);
}

function reportLinks(session) {
  // The reports are the server's (GET /sessions/{id}/report?format=); the token goes in the header, so a
  // link fetches the report and saves it as the file the server names. Saved rather than opened here: a
  // document made from this page would inherit its script and style policy, which the report's own
  // styling does not follow.
  return el('span', { class: 'reports' }, ['html', 'pdf', 'csv'].map((f, i) => [i ? ' · ' : '',
    el('a', { href: `/api/v1/sessions/${session}/report?format=${f}`, 'data-format': f, onclick: (e) => saveReport(e, session, f), text: f.toUpperCase() })]));
}

async function saveReport(e, session, format) {
  e.preventDefault();
  const res = await fetch(`/api/v1/sessions/${session}/report?format=${format}`, { headers: { Authorization: 'Bearer ' + token() } });
  if (!res.ok) {
    const body = await res.json().catch(() => null);
    alertBox(`The ${format.toUpperCase()} report is not available: ${(body && body.error && body.error.message) || res.status}`);
    return;
  }
  const named = /filename="([^"]+)"/.exec(res.headers.get('Content-Disposition') || '');
  const url = URL.createObjectURL(await res.blob());
  const a = el('a', { href: url, download: named ? named[1] : `session-${session}.${format}` });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 60000);
}

function alertBox(text) {
  const box = document.getElementById('notice') || document.body.appendChild(el('p', { id: 'notice', class: 'message', role: 'alert' }));
  box.textContent = text;
}

async function sessionDetail(container, session) {
  const [score, metrics] = await Promise.all([api(`/sessions/${session}/score`), api(`/sessions/${session}/metrics`)]);
  // One request per port: decimating the interleaved samples of all ports at once can keep one port only.
  const engine = metrics.metrics.engine;
  const ports = engine ? [...new Set(engine.instruments.map((i) => i.port))] : [];
  const parts = await Promise.all(ports.length ? ports.map((p) => api(`/sessions/${session}/trajectory?port=${encodeURIComponent(p)}&max_points=2000`))
    : [api(`/sessions/${session}/trajectory?max_points=3000`)]);
  const trajectory = { points: parts.flatMap((t) => t.points), total: parts.reduce((a, t) => a + t.total, 0),
    stride: Math.max(...parts.map((t) => t.stride)) };
  const skill = score.detail && score.detail.skill;
  const practiceNames = new Set(skill ? skill.practice.map((p) => p.metric) : []);
  container.replaceChildren(
    el('div', { class: 'grid-2' }, scoreCard(session, score, skill), cohortPanel(skill, metrics, practiceNames)),
    trajectoryPanel(trajectory));
}

function scoreCard(session, score, skill) {
  const card = el('section', { class: 'panel', id: 'score-card' }, el('h2', { text: `Session #${session}: score card` }));
  if (!skill) {
    card.append(el('p', { class: 'level', text: `Score ${num(score.score)}` }),
      el('p', { class: 'note', text: (score.detail && score.detail.note) || 'No expert cohort for this task: a basic score only.' }));
    return card;
  }
  const levelNames = { N: 'Novice', I: 'Intermediate', E: 'Expert' };
  const probs = skill.probabilities || {};
  card.append(el('div', { class: 'scorecard' },
    el('div', {}, el('p', { class: 'level', id: 'skill-level', text: levelNames[skill.level] || humanize(skill.level) }),
      el('p', { class: 'level-sub', text: `score ${num(score.score, 0)} / 100` })),
    el('div', { class: 'probs', 'aria-label': 'Probability of each level' }, Object.entries(levelNames).map(([k, name]) => [
      el('span', { text: name }),
      el('span', { class: 'prob-bar' }, el('span', { class: 'prob-fill ' + name.toLowerCase(), style: { width: `${Math.round((probs[k] || 0) * 100)}%`, display: 'block' } })),
      el('span', { class: 'num', text: pct(probs[k]) })]))));
  card.append(el('h3', { text: 'Three things to practise' }),
    el('ol', { class: 'practice', id: 'practice' }, skill.practice.map((p) => el('li', {},
      el('strong', { text: metricName(p.metric) }), ` (${num(p.behind_sd)} SD behind the experts): ${p.advice}`))));
  return card;
}

function cohortPanel(skill, metrics, practiceNames) {
  const panel = el('section', { class: 'panel', id: 'cohort-plot' }, el('h2', { text: 'Your metrics against the experts' }));
  if (skill && Object.keys(skill.metrics).length) {
    panel.append(cohortChart(skill.metrics, practiceNames),
      el('p', { class: 'note', text: 'Percentile: share of the expert cohort below your value. ▶ marks the metrics to practise.' }));
    return panel;
  }
  const summary = (metrics.metrics.engine && metrics.metrics.engine.summary) || {};
  const units = (metrics.metrics.engine && metrics.metrics.engine.units) || {};
  panel.append(el('p', { class: 'note', text: 'No expert cohort for this task: your figures alone.' }),
    el('table', {}, el('tbody', {}, Object.entries(summary).map(([k, v]) => el('tr', {}, el('td', { text: metricName(k) }), el('td', { class: 'num', text: `${num(v)} ${units[k] || ''}` }))))));
  return panel;
}

function trajectoryPanel(trajectory) {
  const byPort = new Map();
  for (const p of trajectory.points) {
    if (!p.tip_mm) continue;
    if (!byPort.has(p.port)) byPort.set(p.port, []);
    byPort.get(p.port).push(p.tip_mm);
  }
  const view = new View3D(byPort);
  const panel = el('section', { class: 'panel', id: 'trajectory' }, el('h2', { text: 'Tip trajectory' }),
    el('div', { class: 'grid-3' },
      pathChart(byPort, 0, 1, { title: 'Seen from above (x, y)' }), pathChart(byPort, 0, 2, { title: 'Seen from the side (x, z)' }),
      el('div', {}, el('h3', { text: '3D view (drag or arrow keys)' }), view.canvas,
        el('p', { class: 'note', text: `${trajectory.points.length} of ${trajectory.total} samples shown (every ${trajectory.stride}).` }))));
  requestAnimationFrame(() => view.draw());
  return panel;
}

function learningCurve(progress) {
  const byTask = new Map();
  progress.sessions.forEach((s, i) => {
    if (s.score === null) return;
    const task = s.task || 'procedure';
    if (!byTask.has(task)) byTask.set(task, []);
    byTask.get(task).push([i + 1, s.score]);
  });
  const series = [...byTask.entries()].map(([task, points], i) => ({ name: humanize(task), points, colour: portColour(i) }));
  return el('section', { class: 'panel', id: 'learning-curve' }, el('h2', { text: 'Learning curve' }),
    lineChart(series, { xLabel: 'session number', yLabel: 'score', yMin: 0, yMax: 100 }));
}

async function flsProgress(panel, stopped) {
  const byTask = new Map();
  for (const s of stopped) if (s.task) (byTask.get(s.task) || byTask.set(s.task, []).get(s.task)).push(s);
  const rows = [];
  for (const [task, list] of byTask) {
    const fls = FLS[task];
    const recent = list.slice(-30);
    const times = await Promise.all(recent.map((s) => api(`/sessions/${s.id}/metrics`).then((m) => {
      const sum = m.metrics.engine && m.metrics.engine.summary;
      return sum ? sum.completion_time_s : null;
    }).catch(() => null)));
    let streak = 0, best = 0, atLevel = 0;
    if (fls) for (const t of times) {
      const ok = t !== null && t <= fls.time_s;
      streak = ok ? streak + 1 : 0;
      best = Math.max(best, streak);
      atLevel += ok ? 1 : 0;
    }
    const needed = fls ? fls.consecutive + fls.nonconsecutive : 0;
    const met = fls && best >= fls.consecutive && atLevel >= needed;
    const last = times.filter((t) => t !== null).slice(-1)[0];
    rows.push(el('tr', {},
      el('td', { text: humanize(task) }),
      el('td', { class: 'num', text: String(list.length) }),
      el('td', { class: 'num', text: last !== undefined ? duration(last) : '–' }),
      el('td', { class: 'num', text: fls ? duration(fls.time_s) : '–' }),
      el('td', { text: fls ? (met ? 'Time criterion met' : `${atLevel} of ${needed} at level, best run ${best} of ${fls.consecutive}`) : 'Not an FLS task' })));
  }
  panel.replaceChildren(el('h2', { text: 'FLS progress per task' }),
    rows.length ? el('table', {}, el('thead', {}, el('tr', {}, ['Task', 'Trials', 'Last time', 'Proficiency', 'Status'].map((h, i) =>
      el('th', { class: i && i < 4 ? 'num' : null, text: h })))), el('tbody', {}, rows)) : el('p', { text: 'No finished task yet.' }),
    el('p', { class: 'note', text: 'Judged on time only: drops, cuts off the line and knot security are not seen by the trocar cameras.' }));
}
