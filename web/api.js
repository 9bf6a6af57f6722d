// seekd's JSON API (docs/web.md): unary calls as Connect-style POSTs, WatchSearch as
// Server-Sent Events read with fetch, so that the token travels in the Authorization header.

const TOKEN_KEY = "seekd.token";

export function token() { return localStorage.getItem(TOKEN_KEY) || ""; }
export function setToken(value) {
  if (value) localStorage.setItem(TOKEN_KEY, value); else localStorage.removeItem(TOKEN_KEY);
}

function headers(extra = {}) {
  const h = { ...extra };
  if (token()) h.Authorization = "Bearer " + token();
  return h;
}

// An error with seekd's {code, message}.
export class ApiError extends Error {
  constructor(code, message) { super(message); this.code = code; }
}

// POST /seekd.v1.<method>; the reply as an object, or an ApiError.
export async function call(method, body = {}) {
  let res;
  try {
    res = await fetch("/seekd.v1." + method, {
      method: "POST", headers: headers({ "Content-Type": "application/json" }),
      body: JSON.stringify(body),
    });
  } catch (e) {
    throw new ApiError("unavailable", "seekd cannot be reached: is it running, and is this the right address?");
  }
  const reply = await res.json().catch(() => ({}));
  if (!res.ok) throw new ApiError(reply.code || "unknown", reply.message || res.statusText);
  return reply;
}

// Calls onEvent(event) for each event of the search after `after`, in order, each once; when
// the connection drops it reconnects with Last-Event-ID. Resolves after the FINISHED event;
// `signal` aborts it.
export async function watch(searchId, after, onEvent, signal) {
  let last = after;
  for (let attempt = 0; !signal.aborted; attempt++) {
    try {
      const finished = await readStream(searchId, last, (e) => {
        const sequence = Number(e.sequence);
        if (sequence <= last) return;  // never twice
        last = sequence;
        onEvent(e);
      }, signal);
      if (finished) return;
    } catch (e) {
      if (signal.aborted) return;
      if (e instanceof ApiError && e.code !== "unavailable") throw e;
    }
    await new Promise((r) => setTimeout(r, Math.min(5000, 500 * (attempt + 1))));
  }
}

async function readStream(searchId, last, onEvent, signal) {
  const h = headers({ Accept: "text/event-stream" });
  if (last > 0) h["Last-Event-ID"] = String(last);
  const res = await fetch("/seekd.v1.SearchService/WatchSearch?id=" + encodeURIComponent(searchId),
                          { headers: h, signal });
  if (!res.ok) {
    const reply = await res.json().catch(() => ({}));
    throw new ApiError(reply.code || "unavailable", reply.message || res.statusText);
  }
  const reader = res.body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = "", finished = false;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) return finished;
    buffer += value;
    let end;
    while ((end = buffer.indexOf("\n\n")) >= 0) {
      const message = parseMessage(buffer.slice(0, end));
      buffer = buffer.slice(end + 2);
      if (message.event === "error") throw new ApiError(message.data.code, message.data.message);
      if (message.data) {
        onEvent(message.data);
        if (message.data.kind === "FINISHED") finished = true;
      }
    }
  }
}

function parseMessage(text) {
  const out = { event: "message", data: null };
  for (const line of text.split("\n")) {
    if (line.startsWith("event: ")) out.event = line.slice(7);
    if (line.startsWith("data: ")) out.data = JSON.parse(line.slice(6));
  }
  return out;
}
