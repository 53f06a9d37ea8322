// The pages' one door to the HTTP API (DESIGN.md, "HTTP API"): the bearer token from the log-in form or,
// once, from ?token= in the address (kept in sessionStorage, removed from the address bar), JSON requests,
// and live Server-Sent Events read over fetch() so that the token travels in the Authorization header,
// never in a URL (EventSource cannot send headers, and URLs end up in logs and history).

const KEY = 'smart-trocar.token';

// Takes ?token= from the address once and removes it from the address bar and history.
function takeTokenFromAddress() {
  const url = new URL(location.href);
  const t = url.searchParams.get('token');
  if (t === null) return;
  if (t.trim()) sessionStorage.setItem(KEY, t.trim());
  url.searchParams.delete('token');
  history.replaceState(history.state, '', url.pathname + url.search + url.hash);
}
takeTokenFromAddress();

export function token() { return sessionStorage.getItem(KEY); }
export function setToken(t) { sessionStorage.setItem(KEY, t); }
export function signOut() {
  sessionStorage.removeItem(KEY);
  location.assign('login.html');
}

function loginUrl(reason) {
  const next = location.pathname + location.search;
  return 'login.html?next=' + encodeURIComponent(next) + (reason ? '&reason=' + reason : '');
}

// Sends to the log-in page when there is no token; returns false then.
export function requireLogin() {
  if (token()) return true;
  location.replace(loginUrl(''));
  return false;
}

export class ApiError extends Error {
  constructor(status, body) {
    const e = body && body.error ? body.error : {};
    super(e.message || e.code || `HTTP ${status}`);
    this.status = status;
    this.code = e.code || '';
  }
}

function headers(accept) {
  return { Authorization: 'Bearer ' + (token() || ''), Accept: accept };
}

function expired() {
  sessionStorage.removeItem(KEY);
  location.replace(loginUrl('expired'));
}

// GET /api/v1<path> as JSON; throws ApiError (403 for what this token may not see).
export async function api(path) {
  const res = await fetch('/api/v1' + path, { headers: headers('application/json'), cache: 'no-store' });
  if (res.status === 401) { expired(); throw new ApiError(401, null); }
  const body = await res.json().catch(() => null);
  if (!res.ok) throw new ApiError(res.status, body);
  return body;
}

// /healthz needs no token; `demo` is set by a server running simulated rooms.
export async function health() {
  try {
    const res = await fetch('/healthz', { cache: 'no-store' });
    return await res.json();
  } catch {
    return {};
  }
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Parses one SSE frame ("event: x\ndata: {...}") into [event, data]; comments and bad JSON give null.
export function parseFrame(frame) {
  let event = 'message';
  const data = [];
  for (const line of frame.split('\n')) {
    if (line.startsWith(':')) continue;
    if (line.startsWith('event:')) event = line.slice(6).trim();
    else if (line.startsWith('data:')) data.push(line.slice(5).replace(/^ /, ''));
  }
  if (!data.length) return null;
  try {
    return [event, JSON.parse(data.join('\n'))];
  } catch {
    return null;
  }
}

// Follows an event stream: onMessage(event, data) for each message (a "snapshot" first after every
// (re)connection), onState('live' | 'reconnecting' | 'forbidden', error). Reconnects with back-off.
// Returns a function that stops it.
export function follow(path, onMessage, onState) {
  let stopped = false;
  let ctrl = null;
  (async () => {
    let backoff = 500;
    while (!stopped) {
      ctrl = new AbortController();
      try {
        const res = await fetch('/api/v1' + path, {
          headers: headers('text/event-stream'), cache: 'no-store', signal: ctrl.signal,
        });
        if (res.status === 401) { expired(); return; }
        if (!res.ok) throw new ApiError(res.status, await res.json().catch(() => null));
        onState('live');
        backoff = 500;
        const reader = res.body.pipeThrough(new TextDecoderStream()).getReader();
        let buf = '';
        for (;;) {
          const { value, done } = await reader.read();
          if (done) break;
          buf += value.replace(/\r\n/g, '\n');
          let i;
          while ((i = buf.indexOf('\n\n')) >= 0) {
            const msg = parseFrame(buf.slice(0, i));
            buf = buf.slice(i + 2);
            if (msg) onMessage(msg[0], msg[1]);
          }
        }
      } catch (e) {
        if (stopped) return;
        if (e instanceof ApiError && e.status === 403) { onState('forbidden', e); return; }
      }
      if (stopped) return;
      onState('reconnecting');
      await sleep(backoff);
      backoff = Math.min(backoff * 2, 8000);
    }
  })();
  return () => { stopped = true; if (ctrl) ctrl.abort(); };
}
