// JSON pointers (RFC 6901): the loader's error messages name fields by pointer;
// the editor maps pointers to its inputs and edits documents through them.
export function parsePointer(p) {
  if (p === '' || p === undefined || p === null) return [];
  if (p[0] !== '/') throw new Error(`JSON pointer "${p}" does not start with "/"`);
  return p.slice(1).split('/').map((t) => t.replace(/~1/g, '/').replace(/~0/g, '~'));
}

export function formatPointer(tokens) {
  return tokens.map((t) => '/' + String(t).replace(/~/g, '~0').replace(/\//g, '~1')).join('');
}

export function getPointer(doc, p) {
  let o = doc;
  for (const t of parsePointer(p)) {
    if (o === null || typeof o !== 'object') return undefined;
    o = Array.isArray(o) ? o[Number(t)] : o[t];
  }
  return o;
}

/** Sets the value at pointer p, creating objects on the way; returns doc. */
export function setPointer(doc, p, value) {
  const tokens = parsePointer(p);
  if (tokens.length === 0) throw new Error('cannot set the document root');
  let o = doc;
  for (let i = 0; i < tokens.length - 1; ++i) {
    const t = Array.isArray(o) ? Number(tokens[i]) : tokens[i];
    if (o[t] === undefined || o[t] === null || typeof o[t] !== 'object') {
      o[t] = /^\d+$/.test(tokens[i + 1]) ? [] : {};
    }
    o = o[t];
  }
  const last = tokens[tokens.length - 1];
  if (Array.isArray(o)) o[Number(last)] = value;
  else o[last] = value;
  return doc;
}

/** The longest prefix of `p` present in `known` (a Set of pointers), or null:
 *  a loader message about /agents/0/sigma is shown at /agents/0 if that is all
 *  the editor has. */
export function nearestPointer(p, known) {
  let tokens = parsePointer(p);
  while (tokens.length > 0) {
    const q = formatPointer(tokens);
    if (known.has(q)) return q;
    tokens = tokens.slice(0, -1);
  }
  return known.has('') ? '' : null;
}
