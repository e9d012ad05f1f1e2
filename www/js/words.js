//! The core's messages in the page's words: `obstacles[5]` is "building 6" to a reader, and a
//! field name like `.w` is "width".

/** The Map panel's names for an obstacle's fields. */
const FIELD_WORDS = { x: 'west edge x', y: 'south edge y', w: 'width', h: 'depth', height: 'height', label: 'label' };

/** `text` with `obstacles[i].field` and `obstacles[i]` named as a person would; `map` (optional)
 *  adds a building's label when it has one. */
export function humanize(text, map = null) {
  return String(text).replace(/obstacles\[(\d+)\](?:\.(\w+))?/g, (_, i, field) => {
    const n = Number(i);
    const label = map?.obstacles?.[n]?.label;
    const name = `building ${n + 1}${label ? ` (“${label}”)` : ''}`;
    return field ? `the ${FIELD_WORDS[field] || field} of ${name}` : name;
  });
}

/** A highest flyable speed as the core names it: in tenths of a m/s, in hundredths below 0.1. */
export const speedText = (v) => Number(v).toFixed(v >= 0.1 ? 1 : 2);
