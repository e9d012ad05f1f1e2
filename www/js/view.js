//! Map metres to canvas pixels and back: x east, y north (the canvas's y axis points down).

/** Largest canvas height as a fraction of the viewport height, so the whole map stays in view. */
export const MAX_VIEW_HEIGHT_FRACTION = 0.62;

/**
 * A view of a `width x height` m map drawn `cssWidth` CSS pixels wide with device pixel
 * ratio `dpr`. `px`/`py` give backing-store pixels (for drawing); `toMetres` takes CSS pixels
 * relative to the canvas (for pointer events).
 */
export function makeView(width, height, cssWidth, dpr) {
  const cssScale = cssWidth / width;
  const k = cssScale * dpr;
  return {
    width, height, dpr, cssScale, k,
    cssWidth, cssHeight: height * cssScale,
    pixelWidth: Math.max(1, Math.round(width * k)),
    pixelHeight: Math.max(1, Math.round(height * k)),
    px: (x) => x * k,
    py: (y) => (height - y) * k,
    toMetres: (cx, cy) => [cx / cssScale, height - cy / cssScale],
  };
}

/** The CSS width that fits a map of this aspect into `availWidth` and `maxHeight` CSS pixels
 *  (the page passes `MAX_VIEW_HEIGHT_FRACTION` of the window, or more in presenter mode). */
export function fitWidth(width, height, availWidth, maxHeight) {
  return Math.max(120, Math.min(availWidth, maxHeight * width / height));
}
