// The page's REST client (docs/dashboard.md "REST API"). Every POST sends
// application/json (the server refuses anything else); answers are returned as
// {status, ok, body} with body the parsed JSON (or {error: text} if not JSON).
export async function request(method, url, body, fetchImpl = globalThis.fetch) {
  const init = { method, headers: { Accept: 'application/json' } };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const res = await fetchImpl(url, init);
  const text = await res.text();
  let parsed;
  try {
    parsed = text ? JSON.parse(text) : null;
  } catch {
    parsed = { error: text };
  }
  return { status: res.status, ok: res.ok, body: parsed, text };
}

export const getJson = (url, f) => request('GET', url, undefined, f);
export const postJson = (url, body, f) => request('POST', url, body, f);

/** The message list of an error answer: [{pointer, message}]. */
export function errorList(body) {
  if (!body) return [{ pointer: '', message: 'empty answer' }];
  if (Array.isArray(body.errors) && body.errors.length) return body.errors;
  return [{ pointer: '', message: body.error || JSON.stringify(body) }];
}

/** Run ids in a compare/race answer ({run_ids: [...]}, {runs: [{run_id}]}, {dt: id, ...}). */
export function runIds(body) {
  if (!body) return [];
  if (Array.isArray(body.run_ids)) return body.run_ids.map(String);
  if (Array.isArray(body.runs)) return body.runs.map((r) => String(typeof r === 'object' ? r.run_id ?? r.id : r));
  if (body.run_id !== undefined) return [String(body.run_id)];
  return Object.values(body).filter((v) => typeof v === 'string' || typeof v === 'number').map(String);
}
