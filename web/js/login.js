// Log-in by token: the token is checked against the API (any route this role may read), kept in
// sessionStorage, then the page asked for opens.
import { setToken, token } from './api.js';
import { checkDemo } from './ui.js';

checkDemo();
const params = new URLSearchParams(location.search);
const next = params.get('next');
// Only same-site paths: ?next= must not send a signed-in user elsewhere.
const target = next && /^\/[^/\\]/.test(next) ? next : null;
const reason = document.getElementById('login-reason');
if (params.get('reason') === 'expired') reason.textContent = 'Your token was refused (revoked or mistyped). Please sign in again.';

async function probe(t) {
  // The catalogue is readable by every role but device; a device token gets 403 and cannot browse.
  for (const path of ['/api/v1/rooms', '/api/v1/sessions?limit=1']) {
    const res = await fetch(path, { headers: { Authorization: 'Bearer ' + t }, cache: 'no-store' });
    if (res.status === 401) return 'This token is not valid.';
    if (res.ok) return '';
  }
  return 'This token may not view pages (device tokens only send data).';
}

// Where a role starts: coordinators the board, trainees their own page, instructors the trainee list.
async function landing(t) {
  if (target) return target;
  const board = await fetch('/api/v1/board', { headers: { Authorization: 'Bearer ' + t } });
  return board.ok ? 'board.html' : 'trainee.html';
}

document.getElementById('login-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  const t = document.getElementById('token').value.trim();
  const error = document.getElementById('login-error');
  error.textContent = '';
  const why = await probe(t).catch(() => 'The server did not answer.');
  if (why) { error.textContent = why; return; }
  setToken(t);
  location.assign(await landing(t));
});
if (token() && !params.get('reason') && target) location.replace(target);
