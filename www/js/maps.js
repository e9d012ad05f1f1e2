//! Where maps come from: the collection in maps/index.json, JSON files the user imports, photos
//! the user loads as backgrounds (kept in the page as data: URLs; nothing is uploaded).

/** The collection's manifest, `[{file, name}]`, relative to the page. */
export const MANIFEST_URL = 'maps/index.json';
/** Photos are shrunk to at most this many pixels on their longer side before they are kept. */
export const PHOTO_MAX_PX = 2048;
/** JPEG quality of a kept photo. */
export const PHOTO_QUALITY = 0.85;

/** In the single-file build the collection travels inside the page (file:// cannot fetch):
 *  `BPPT_SINGLE.files` maps a path relative to the page to parsed JSON or a data: URL. */
function embedded(url) {
  const files = globalThis.BPPT_SINGLE?.files;
  if (!files) return undefined;
  const page = new URL('.', document.baseURI).href;
  const href = new URL(url, document.baseURI).href;
  return href.startsWith(page) ? files[href.slice(page.length)] : undefined;
}

/** Fetches JSON, from the embedded collection when there is one. */
async function getJson(url) {
  const inside = embedded(url);
  if (inside !== undefined) return { ok: true, status: 200, json: async () => structuredClone(inside) };
  return fetch(url, { cache: 'no-cache' });
}

/** The collection, or an empty list when the manifest is missing (the page still works). */
export async function loadManifest() {
  try {
    const res = await getJson(MANIFEST_URL);
    if (!res.ok) return [];
    const list = await res.json();
    return Array.isArray(list) ? list.filter((m) => m && typeof m.file === 'string') : [];
  } catch {
    return [];
  }
}

/** Fetches and validates one map of the collection; resolves to `{map, base}` or throws in words. */
export async function fetchMap(wasm, file) {
  const url = new URL(file, new URL(MANIFEST_URL, document.baseURI));
  const res = await getJson(url);
  if (!res.ok) throw new Error(`could not load ${file} (HTTP ${res.status})`);
  const raw = await res.json();
  return { map: wasm.validateMap(raw), base: new URL('.', url).href };
}

/** Parses and validates an imported JSON file's text; throws with the reason. */
export function parseMapText(wasm, text) {
  // The core reads the text itself: JSON.parse would keep the last of two keys silently.
  return wasm.parseMap(text);
}

/** The URL a map's background image loads from: data: URLs as they are, others against `base`. */
export function backgroundUrl(map, base) {
  const img = map.background?.image;
  if (!img) return null;
  if (/^(data:|blob:|https?:)/.test(img)) return img;
  const href = new URL(img, base || document.baseURI).href;
  return embedded(href) ?? href;
}

/** Loads an image; resolves to the element, or null if it cannot be loaded. */
export function loadImage(url) {
  return new Promise((resolve) => {
    if (!url) { resolve(null); return; }
    const img = new Image();
    img.onload = () => resolve(img);
    img.onerror = () => resolve(null);
    img.src = url;
  });
}

/** Reads a photo file into a JPEG data: URL no larger than PHOTO_MAX_PX; resolves to `{url, aspect}`. */
export async function readPhoto(file) {
  if (!file.type.startsWith('image/')) throw new Error(`${file.name} is not an image`);
  const src = URL.createObjectURL(file);
  try {
    const img = await loadImage(src);
    if (!img) throw new Error(`${file.name} could not be read as an image`);
    const scale = Math.min(1, PHOTO_MAX_PX / Math.max(img.naturalWidth, img.naturalHeight));
    const c = document.createElement('canvas');
    c.width = Math.round(img.naturalWidth * scale);
    c.height = Math.round(img.naturalHeight * scale);
    c.getContext('2d').drawImage(img, 0, 0, c.width, c.height);
    return { url: c.toDataURL('image/jpeg', PHOTO_QUALITY), aspect: img.naturalHeight / img.naturalWidth };
  } finally {
    URL.revokeObjectURL(src);
  }
}

/** Offers `text` as a download called `name`. */
export function download(name, text, type = 'application/json') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A file name for a map: its name in lower-case words joined by dashes. */
export function fileName(map) {
  const stem = (map.name || 'map').toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '') || 'map';
  return `${stem}.json`;
}
