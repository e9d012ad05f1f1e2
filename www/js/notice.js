//! The notice bar under the top bar: short messages in words (imports, photos, links), with a
//! Dismiss button; errors stay until dismissed, the rest fade after a while.

/** How long an informational notice stays, ms. */
export const NOTICE_MS = 6000;

let timer = 0;

/** Shows `text` (HTML when `html`); `kind` 'bad' for errors; `sticky` keeps it until dismissed. */
export function notify(text, kind = 'info', { html = false, sticky = false } = {}) {
  const el = document.getElementById('notice');
  el.className = `notice ${kind === 'bad' ? 'bad' : ''}`;
  el.innerHTML = '';
  const span = document.createElement('span');
  if (html) span.innerHTML = text; else span.textContent = text;
  const close = document.createElement('button');
  close.type = 'button';
  close.textContent = 'Dismiss';
  close.setAttribute('aria-label', 'Dismiss this message');
  close.onclick = () => { el.hidden = true; };
  el.append(span, close);
  el.hidden = false;
  clearTimeout(timer);
  if (!sticky && kind !== 'bad') timer = setTimeout(() => { el.hidden = true; }, NOTICE_MS);
}
