//! Keeping the scenario: localStorage across reloads, and the share link (URL hash carrying the
//! map, parameters and seed as deflated JSON in base64url).

/** localStorage key of the current scenario. */
export const STORAGE_KEY = 'bppt.scenario.v1';
/** The URL hash parameter that carries a scenario. */
export const HASH_KEY = 's';

/** Saves `{map, base, params}`; returns false (and keeps nothing stale) if the browser refuses. */
export function saveLocal(scenario) {
  try {
    localStorage.setItem(STORAGE_KEY, JSON.stringify(scenario));
    return true;
  } catch {
    return false;
  }
}

/** The saved scenario, or null when there is none or it is unreadable. */
export function loadLocal() {
  try {
    const text = localStorage.getItem(STORAGE_KEY);
    return text ? JSON.parse(text) : null;
  } catch {
    return null;
  }
}

function toBase64Url(bytes) {
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/');
  const bin = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  return Uint8Array.from(bin, (c) => c.charCodeAt(0));
}

async function pipe(bytes, stream) {
  const out = new Response(new Blob([bytes]).stream().pipeThrough(stream));
  return new Uint8Array(await out.arrayBuffer());
}

/** The scenario as compact URL-safe text. */
export async function encodeScenario(scenario) {
  const bytes = new TextEncoder().encode(JSON.stringify(scenario));
  return toBase64Url(await pipe(bytes, new CompressionStream('deflate-raw')));
}

/** Inflates `bytes`, throwing as soon as the output passes `limit` bytes (a small link may
 *  inflate to gigabytes). */
async function inflateWithin(bytes, limit) {
  const reader = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw')).getReader();
  const chunks = [];
  let total = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    total += value.length;
    if (total > limit) {
      reader.cancel().catch(() => {});
      throw new Error(`the scenario is over the limit of ${limit} bytes unpacked`);
    }
    chunks.push(value);
  }
  const out = new Uint8Array(total);
  let at = 0;
  for (const c of chunks) { out.set(c, at); at += c.length; }
  return out;
}

/** The inverse of `encodeScenario`, unpacking at most `limit` bytes (the core's input limit);
 *  throws on text that is not one. */
export async function decodeScenario(text, limit = Infinity) {
  const bytes = await inflateWithin(fromBase64Url(text), limit);
  return JSON.parse(new TextDecoder().decode(bytes));
}

/** What the address asks for: embed mode, and an encoded scenario if any. */
export function readLocation(loc = window.location) {
  const query = new URLSearchParams(loc.search);
  const hash = new URLSearchParams(loc.hash.replace(/^#/, ''));
  return {
    embed: query.get('embed') === '1' || hash.has('embed'),
    scenario: hash.get(HASH_KEY),
  };
}

/** The share link for an encoded scenario (keeps embed mode if asked). */
export function shareUrl(encoded, embed = false, loc = window.location) {
  const url = new URL(loc.href);
  url.search = '';
  url.hash = `${embed ? 'embed&' : ''}${HASH_KEY}=${encoded}`;
  return url.toString();
}
