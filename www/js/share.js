//! What a share link carries: the parameters, and the map either by name (a collection map
//! nobody edited: a short link that loads the same file) or inline (a drawn or edited map,
//! compressed by storage.js). A user's own photo stays behind: it would not fit in a URL.

/** Version of the scenario a link carries; version 1 links (always inline) still open. */
export const LINK_VERSION = 2;

/**
 * The scenario for a link to `map` planned with `params`; `source` is `{file, json}` when the
 * map came from the collection. Returns `{scenario, dropped}` (`dropped`: a photo left out).
 */
export function scenarioForLink(map, base, params, source) {
  if (source && JSON.stringify(map) === source.json) {
    return { scenario: { v: LINK_VERSION, mapRef: source.file, params }, dropped: false };
  }
  const copy = JSON.parse(JSON.stringify(map));
  let dropped = false;
  if (copy.background?.image?.startsWith('data:')) { delete copy.background; dropped = true; }
  return { scenario: { v: LINK_VERSION, map: copy, base, params }, dropped };
}

/**
 * The map a decoded link scenario names or carries, validated by the core; resolves to
 * `{map, base, source}` or throws in words (the page then keeps the map it had).
 */
export async function mapFromLink(wasm, scenario, list, fetchMap) {
  if (!scenario || typeof scenario !== 'object') throw new Error('the link holds no scenario');
  if (typeof scenario.mapRef === 'string') {
    if (!list.some((m) => m.file === scenario.mapRef)) throw new Error(`the link names the map ${scenario.mapRef}, which this page's collection does not have`);
    const { map, base } = await fetchMap(wasm, scenario.mapRef);
    return { map, base, source: { file: scenario.mapRef, json: JSON.stringify(map) } };
  }
  if (!scenario.map) throw new Error('the link holds no map');
  return { map: wasm.validateMap(scenario.map), base: scenario.base ?? null, source: null };
}
