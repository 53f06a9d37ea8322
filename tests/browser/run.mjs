// Browser tests of the web pages: starts `smart-trocar serve` on a free loopback port with a temporary
// database and a cohort learned from synthetic labelled trials, seeds rooms, live procedures and
// trainees' sessions through the HTTP API, then drives Debian's headless Chromium (playwright-core):
// the board shows every room; a newly posted batch shows on the board within one second (latency
// printed); keyboard focus moves across room cards; a room page and a trainee page render their data;
// a trainee token cannot open another trainee's page; no page breaks its Content-Security-Policy.
// Screenshots go to --screenshots (default build/browser-screenshots). Exit 77 = skipped.
//   node tests/browser/run.mjs --binary build/smart-trocar [--screenshots DIR]
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { rng, INSTRUMENTS, procedureSamples, pegTransfer, cohortTrials } from './seed.mjs';

const SKIP = 77;
const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..');
const arg = (name, fallback) => {
  const i = process.argv.indexOf('--' + name);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const binary = path.resolve(arg('binary', path.join(root, 'build', 'smart-trocar')));
const shots = path.resolve(arg('screenshots', path.join(root, 'build', 'browser-screenshots')));
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

if (!fs.existsSync(chromiumPath)) {
  console.log(`SKIPPED: no Chromium at ${chromiumPath} (apt-get install chromium, or scripts/setup)`);
  process.exit(SKIP);
}
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  console.log(`SKIPPED: playwright-core is not installed (cd tests/browser && npm ci, or scripts/setup)`);
  process.exit(SKIP);
}
if (!fs.existsSync(binary)) {
  console.log(`FAILED: no server binary at ${binary}`);
  process.exit(1);
}

const results = [];
const tStart = Date.now();
async function check(name, fn) {
  const started = Date.now();
  try {
    await fn();
    results.push([name, true]);
    console.log(`PASS  ${name} (${((Date.now() - started) / 1000).toFixed(1)} s)`);
  } catch (e) {
    results.push([name, false]);
    console.log(`FAIL  ${name}: ${e && e.message ? e.message.split('\n')[0] : e}`);
  }
}
function assert(cond, what) { if (!cond) throw new Error(what); }

// ---- server -------------------------------------------------------------------------------------------
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'st-browser-'));
const random = rng(20261213);

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
  });
}

// The expert cohort for peg_transfer, learned by the real command from labelled synthetic trials.
const trialsDir = path.join(dir, 'trials');
fs.mkdirSync(trialsDir);
const trials = cohortTrials(random);
for (const t of trials) fs.writeFileSync(path.join(trialsDir, t.name + '.csv'), t.csv);
fs.writeFileSync(path.join(dir, 'meta.txt'), trials.map((t) => `${t.name}\t${t.level}\t${t.grs}`).join('\n') + '\n');
const built = spawnSync(binary, ['cohort', 'build', '--labels', path.join(dir, 'meta.txt'), '--trials', trialsDir,
  '--task', 'peg_transfer', '--out', path.join(dir, 'cohort.json')], { encoding: 'utf8' });
if (built.status !== 0) {
  console.log(`FAILED: cohort build: ${built.stderr.trim()}`);
  process.exit(1);
}
fs.writeFileSync(path.join(dir, 'config.json'), JSON.stringify({ cohorts: { peg_transfer: 'cohort.json' } }));

const port = await freePort();
const base = `http://127.0.0.1:${port}`;
const server = spawn(binary, ['serve', '--config', path.join(dir, 'config.json'), '--db', path.join(dir, 'st.db'),
  '--listen', `127.0.0.1:${port}`], { stdio: ['ignore', 'ignore', 'pipe'] });
let serverLog = '';
server.stderr.on('data', (d) => { serverLog += d; });
const cleanup = () => {
  if (server.exitCode === null) server.kill('SIGTERM');
  fs.rmSync(dir, { recursive: true, force: true });
};
process.on('exit', cleanup);

for (let i = 0; ; i++) {
  try { if ((await fetch(base + '/healthz')).ok) break; } catch { /* not yet */ }
  if (i > 100 || server.exitCode !== null) { console.log('FAILED: the server did not start:\n' + serverLog); process.exit(1); }
  await new Promise((r) => setTimeout(r, 100));
}
const admin = fs.readFileSync(path.join(dir, 'admin.token'), 'utf8').trim();

async function call(method, p, body, token = admin) {
  const res = await fetch(base + '/api/v1' + p, { method, headers: { Authorization: 'Bearer ' + token, 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body) });
  const json = await res.json().catch(() => null);
  if (!res.ok) throw new Error(`${method} ${p}: ${res.status} ${JSON.stringify(json)}`);
  return json;
}
const post = (p, body, token) => call('POST', p, body ?? {}, token);

// ---- seed ---------------------------------------------------------------------------------------------
const t0 = Date.now();
console.log(`server up ${((t0 - tStart) / 1000).toFixed(1)} s after the start (cohort built)`);
for (const i of INSTRUMENTS)
  await post('/instruments', { ...i, marker_radius_mm: 20, marker_to_tip_mm: 360, shaft_diameter_mm: 5 });
const type = await post('/procedure-types', { name: 'laparoscopic_cholecystectomy', expected_duration_s: 2700 });
const token = async (role, trainee) => (await post('/tokens', { role, trainee, label: 'browser test' })).token;
const coordinator = await token('coordinator'), instructor = await token('instructor'), device = await token('device');

// Ports as the surgeon faces them (layout_xy): left and right working ports, the assistant's far side.
const layout = { P1: [-1, 0], P2: [1, 0], P3: [0.2, 1], P4: [-0.3, 0.6] };
const rooms = [];
for (const name of ['OR 1', 'OR 2', 'OR 3', 'OR 4', 'Skills lab']) {
  const room = await post('/rooms', { name });
  const ports = name === 'OR 2' ? ['P1', 'P2', 'P3', 'P4'] : ['P1', 'P2', 'P3'];
  for (const p of ports) await post(`/rooms/${room.id}/ports`, { name: p, rig: { layout_xy: layout[p] } });
  rooms.push({ ...room, ports });
}
// Running procedures at different points: OR 1 running slow (its phases take 2.2 times their usual
// time), OR 2 early, OR 3 near the end with one too-fast tip; OR 4 and the skills lab are idle.
const seqs = new Map();
async function postSamples(session, portName, samples, tok = device) {
  const key = `${session}/${portName}`;
  const seq = seqs.get(key) || 0;
  seqs.set(key, seq + 1);
  return post(`/sessions/${session}/samples`, { port: portName, seq, samples }, tok);
}
const procedures = [{ room: rooms[0], until_s: 2300, pace: 2.2 }, { room: rooms[1], until_s: 600 },
  { room: rooms[2], until_s: 2250, spike_s: 2000 }];
for (const p of procedures) {
  const s = await post('/sessions', { kind: 'procedure', room: p.room.id, procedure_type: type.id });
  await post(`/sessions/${s.id}/start`);
  p.session = s.id;
  // A minute per batch, the ports in turn: devices post about every second, so the live analysis must
  // not see one port run minutes ahead of the others (it would judge phases on stale instruments).
  for (let w = 0; w < p.until_s; w += 60)
    for (const portName of ['P1', 'P2', 'P3']) {
      const samples = procedureSamples(portName, w, Math.min(w + 60, p.until_s), 5, random, p.pace);
      if (p.spike_s && portName === 'P2' && p.spike_s >= w && p.spike_s < w + 60)
        for (const x of samples) if (x.tip_mm && x.t_s >= p.spike_s && x.t_s < p.spike_s + 0.6) x.tip_mm[0] += 400 * (x.t_s - p.spike_s) / 0.6;
      await postSamples(s.id, portName, samples);
    }
}
// Trainees: Ana improves over five peg transfers; Ben has one.
const ana = await post('/trainees', { name: 'Ana Ruiz', level: 'novice' });
const ben = await post('/trainees', { name: 'Ben Okafor', level: 'novice' });
const anaToken = await token('trainee', ana.id);
const lab = rooms[4];
for (const [trainee, skill] of [[ana, 0.15], [ana, 0.3], [ana, 0.45], [ana, 0.6], [ana, 0.75], [ben, 0.4]]) {
  const s = await post('/sessions', { kind: 'training', room: lab.id, task: 'peg_transfer', trainee: trainee.id }, instructor);
  if (trainee === ben) ben.session = s.id;
  await post(`/sessions/${s.id}/start`, {}, instructor);
  const samples = pegTransfer(skill, random);
  for (const portName of Object.keys(samples)) await postSamples(s.id, portName, samples[portName]);
  await post(`/sessions/${s.id}/stop`, {}, instructor);
}
console.log(`seeded ${rooms.length} rooms, ${procedures.length} running procedures, 6 training sessions in ${Date.now() - t0} ms`);

// ---- browser ------------------------------------------------------------------------------------------
fs.mkdirSync(shots, { recursive: true });
const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ['--no-sandbox'] });
const problems = [];
async function newPage(viewport = { width: 1920, height: 1080 }) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`${page.url()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`${page.url()}: ${e.message}`));
  return page;
}
const shot = (page, name, fullPage = false) => page.screenshot({ path: path.join(shots, name), fullPage });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const board = await newPage();
await check('the board shows every room, with its phase and predicted end for running ones', async () => {
  await board.goto(`${base}/board.html?token=${encodeURIComponent(coordinator)}`);
  await board.waitForFunction((n) => document.querySelectorAll('.room-card').length === n, rooms.length, { timeout: 10000 });
  for (const r of rooms) {
    const text = await board.locator(`.room-card[data-room="${r.id}"] .room-name`).innerText();
    assert(text === r.name, `room ${r.id} shows '${text}'`);
  }
  for (const p of procedures) {
    const card = board.locator(`.room-card[data-room="${p.room.id}"]`);
    await card.locator('.phase-name').waitFor({ timeout: 5000 });
    assert((await card.locator('.end').innerText()).match(/\d/), `${p.room.name} has no predicted end`);
    assert(await card.locator('.seg').count() > 0, `${p.room.name} has no timeline segment`);
  }
  // OR 1 runs 2.2 times slower than usual: late, with the overrunning phase as the reason.
  const slow = board.locator(`.room-card[data-room="${procedures[0].room.id}"]`);
  await slow.locator('.badge.late').waitFor({ timeout: 5000 });
  assert(/Late \+\d+ min/.test(await slow.locator('.badge').innerText()), 'OR 1 is not shown late');
  assert(/overrun|past its usual/i.test(await slow.locator('.why').innerText()), 'OR 1 does not say why it is late');
  assert(await board.locator(`.room-card[data-room="${procedures[1].room.id}"] .badge.ontime`).count() === 1, 'OR 2 is not on time');
  assert(!board.url().includes('token='), 'the token stayed in the address bar');
  assert(await board.evaluate(() => Object.values(sessionStorage).length === 1), 'the token is not in sessionStorage');
  await sleep(1200);
  await shot(board, 'board.png');
});

await check('a newly posted batch appears on the board within one second', async () => {
  const p = procedures[1];  // OR 2: its P4 is empty until now
  const sel = `.room-card[data-room="${p.room.id}"] [data-port="P4"]`;
  assert(await board.locator(sel).getAttribute('data-type') === 'empty', 'P4 is not empty before the post');
  const clip = INSTRUMENTS.find((i) => i.type === 'clip_applier').code.join('+');
  const latencies = [];
  for (const [from, instrument, expect] of [[p.until_s, clip, 'clip_applier'], [p.until_s + 2, '', 'empty']]) {
    const samples = [];
    for (let k = 0; k < 30; k++)
      samples.push(instrument ? { t_s: from + k / 30, instrument, insertion_mm: 120, tilt_deg: 5, roll_deg: 0, tip_mm: [0, 0, 1450], confidence: 0.95 }
        : { t_s: from + k / 30, instrument: '', confidence: 0.9 });
    // The page notes the moment the change is in its DOM (a MutationObserver, same clock as this script).
    const watch = board.evaluate((target) => new Promise((resolve) => {
      const seen = () => document.querySelector(target);
      const mo = new MutationObserver(() => { if (seen()) { mo.disconnect(); resolve(Date.now()); } });
      mo.observe(document.body, { subtree: true, childList: true, attributes: true });
      setTimeout(() => { mo.disconnect(); resolve(null); }, 5000);
    }), `${sel}[data-type="${expect}"]`);
    await sleep(50);  // the observer is in place
    const start = Date.now();
    await postSamples(p.session, 'P4', samples);
    const acked = Date.now();
    const shown = await watch;
    assert(shown, `P4 never showed '${expect}'`);
    latencies.push(shown - start);
    console.log(`live latency (${expect === 'empty' ? 'removal' : 'insertion'}): on the board ${shown - start} ms after the POST began ` +
      `(its reply reached this script after ${acked - start} ms)`);
    if (expect !== 'empty') await shot(board, 'board-live-insert.png');
  }
  assert(Math.max(...latencies) < 1000, `latency ${Math.max(...latencies)} ms is not under one second`);
});

await check('room cards are reachable and movable by keyboard, with a visible focus ring', async () => {
  await board.keyboard.press('Tab');
  for (let i = 0; i < 10 && !(await board.evaluate(() => document.activeElement.classList.contains('room-card'))); i++)
    await board.keyboard.press('Tab');
  const first = await board.evaluate(() => document.activeElement.dataset.room);
  assert(first, 'Tab never reached a room card');
  const ring = await board.evaluate(() => getComputedStyle(document.activeElement).outlineWidth);
  assert(parseFloat(ring) >= 3, `focus outline is ${ring}`);
  await board.keyboard.press('ArrowRight');
  const second = await board.evaluate(() => document.activeElement.dataset.room);
  assert(second && second !== first, 'ArrowRight did not move to the next room');
  await shot(board, 'board-keyboard-focus.png');
  await board.keyboard.press('Enter');
  await board.waitForURL(/room\.html\?id=/, { timeout: 5000 });
});

await check('a room page shows the phases against the plan, strips, events, alerts and predictions', async () => {
  const page = await newPage();
  await page.goto(`${base}/room.html?id=${procedures[2].room.id}&token=${encodeURIComponent(coordinator)}`);
  await page.locator('#phase-plan svg rect').first().waitFor({ timeout: 10000 });
  await sleep(500);
  await shot(page, 'room.png', true);
  const plan = await page.locator('#phase-plan svg rect.plan').count();
  assert(plan >= 5, `the expected plan has ${plan} phases`);
  assert(await page.locator('#phase-plan svg rect.observed').count() >= 1, 'no observed phase');
  assert(await page.locator('#event-list tbody tr').count() > 5, 'too few events');
  assert(await page.locator('#alert-history tbody tr').count() >= 1, 'no alert in the history');
  assert(await page.locator('#prediction-history svg polyline').count() === 1, 'no prediction history');
  await page.context().close();
});

await check('an instructor signs in with the form and sees a trainee page with metrics and plots', async () => {
  const page = await newPage({ width: 1600, height: 1000 });
  await page.goto(`${base}/login.html?next=${encodeURIComponent('/trainee.html?id=' + ana.id)}`);
  await page.locator('#token').waitFor();
  await shot(page, 'login.png');
  await page.fill('#token', instructor);
  await page.click('#login-form button[type=submit]');
  await page.locator('#score-card #skill-level').waitFor({ timeout: 10000 });
  await page.locator('#fls table').waitFor({ timeout: 5000 });
  await sleep(300);
  await shot(page, 'trainee.png', true);
  assert(/Novice|Intermediate|Expert/.test(await page.locator('#skill-level').innerText()), 'no skill level');
  assert(await page.locator('#practice li').count() === 3, 'not three things to practise');
  assert(await page.locator('#cohort-plot svg polygon').count() >= 5, 'fewer than 5 metrics against the cohort');
  const paths = await page.locator('#trajectory svg polyline').count();
  assert(paths >= 4, `${paths} 2D tip paths, not two views of both ports`);
  assert(await page.locator('#trajectory canvas').count() === 1, 'no 3D view');
  assert(await page.locator('#learning-curve svg circle').count() === 5, 'the learning curve does not have 5 sessions');
  // The report links save the server's reports (h-report's route) as the files it names.
  for (const format of ['html', 'csv']) {
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }),
      page.locator(`#session-list tr.selected a[data-format="${format}"]`).click()]);
    const file = path.join(dir, 'report.' + format);
    await download.saveAs(file);
    const text = fs.readFileSync(file, 'utf8');
    assert(download.suggestedFilename().endsWith('.' + format), `report saved as ${download.suggestedFilename()}`);
    assert(format === 'html' ? /<html/i.test(text) : text.split('\n').length > 10, `the ${format} report is empty`);
    if (format === 'html') {
      const report = await page.context().newPage();
      await report.goto('file://' + file);
      await shot(report, 'report-html.png', true);
      await report.close();
    }
  }
  await page.goto(`${base}/trainee.html`);
  await page.locator(`a[href="trainee.html?id=${ben.id}"]`).waitFor({ timeout: 5000 });
  assert(await page.locator(`a[href="trainee.html?id=${ana.id}"]`).count() === 1, 'the instructor’s list lacks a trainee');
  await shot(page, 'trainee-list.png');
  await page.context().close();
});

await check('a trainee token opens its own page but not another trainee’s', async () => {
  const page = await newPage({ width: 1400, height: 900 });
  await page.goto(`${base}/trainee.html?token=${encodeURIComponent(anaToken)}`);
  await page.waitForURL(new RegExp(`trainee\\.html\\?id=${ana.id}$`), { timeout: 10000 });
  await page.locator('#score-card').waitFor({ timeout: 10000 });
  await page.goto(`${base}/trainee.html?id=${ben.id}`);
  await page.locator('#error-message').waitFor({ timeout: 10000 });
  const text = await page.locator('#error-message').innerText();
  assert(/only your own/.test(text), `message was: ${text}`);
  assert(!(await page.locator('#trainee-head').count()), 'the other trainee’s page rendered');
  // Nor another trainee's session through its own page's address.
  await page.goto(`${base}/trainee.html?id=${ana.id}&session=${ben.session}`);
  await page.locator('#error-message').waitFor({ timeout: 10000 });
  assert(!(await page.locator('#score-card').count()), 'the other trainee’s score card rendered');
  await shot(page, 'trainee-forbidden.png');
  await page.goto(`${base}/board.html`);
  await page.locator('#error-message').waitFor({ timeout: 10000 });
  await page.context().close();
});

await check('every page shows the simulated-data banner when the server says its data are a demo', async () => {
  // The flag is the server's (/healthz "demo"); here the answer is stubbed to check that each page shows it.
  const page = await newPage({ width: 1400, height: 900 });
  await page.route('**/healthz', (route) => route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ status: 'ok', demo: true }) }));
  for (const [p, tok] of [['board.html', coordinator], [`trainee.html?id=${ana.id}`, instructor], ['login.html', '']]) {
    await page.goto(`${base}/${p}${tok ? (p.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(tok) : ''}`);
    await page.locator('#demo-banner').waitFor({ timeout: 5000 }).catch(() => { throw new Error(`${p}: no banner`); });
    assert(/SIMULATED/.test(await page.locator('#demo-banner').innerText()), `${p}: banner without the word`);
    if (p === 'board.html') {
      await page.waitForFunction((n) => document.querySelectorAll('.room-card .seg').length > 0 &&
        [...document.querySelectorAll('.room-card:not(.idle)')].every((c) => c.querySelector('.seg')), null, { timeout: 10000 });
      await shot(page, 'board-demo-banner.png');
    }
  }
  await page.unroute('**/healthz');
  await page.goto(`${base}/board.html?token=${encodeURIComponent(coordinator)}`);
  await page.locator('.room-card').first().waitFor({ timeout: 5000 });
  await sleep(300);
  assert(!(await page.locator('#demo-banner').count()), 'a banner without the flag');
  await page.context().close();
});

await check('no page reported a Content-Security-Policy violation or a script error', async () => {
  const relevant = problems.filter((p) => !/status of 40[34]/.test(p));  // the forbidden pages' expected API answers
  assert(!relevant.length, relevant.join(' | '));
});

await browser.close();
const passed = results.filter((r) => r[1]).length, failed = results.length - passed;
console.log(`screenshots in ${shots}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
