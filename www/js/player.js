//! The animation player's chrome: play/pause and step buttons, the stage scrubber, the caption
//! and the step chips (paper numbering) that show which step of the algorithm is on screen.

import { STEP_CHIPS } from './animation.js';

const $ = (id) => document.getElementById(id);
const PLAY_ICON = '<svg viewBox="0 0 16 16" width="16" height="16" aria-hidden="true"><path d="M4 2v12l10-6z" fill="currentColor"/></svg>';
const PAUSE_ICON = '<svg viewBox="0 0 16 16" width="16" height="16" aria-hidden="true"><path d="M3 2h4v12H3zM9 2h4v12H9z" fill="currentColor"/></svg>';

/** Fills the timeline's step chips; `onPick(li)` is called when one is clicked. */
export function buildStepChips(onPick) {
  $('steps').innerHTML = STEP_CHIPS.map((c) => `<li data-step="${c.id}"><button type="button" title="Go to ${c.label}: ${c.hint}"><b>${c.label.replace(/^Step /, '<span class="chip-word">Step </span>')}</b><span class="chip-hint">${c.hint}</span></button></li>`).join('');
  $('steps').addEventListener('click', (e) => {
    const li = e.target.closest('li');
    if (li) onPick(li);
  });
}

/** Brings the player's buttons, scrubber, caption and step chips up to date with timeline `t`. */
export function updatePlayer(t) {
  const n = t.stages.length;
  const stage = t.current();
  $('btn-play').innerHTML = t.playing ? PAUSE_ICON : PLAY_ICON;
  $('btn-play').setAttribute('aria-label', t.playing ? 'Pause' : 'Play');
  for (const id of ['btn-play', 'btn-prev', 'btn-next', 'scrub']) $(id).disabled = n === 0;
  $('btn-prev').disabled ||= t.index === 0;
  $('btn-next').disabled ||= t.index === n - 1 && t.progress >= 1;
  const scrub = $('scrub');
  scrub.max = String(Math.max(0, n - 1));
  scrub.value = String(t.index);
  scrub.setAttribute('aria-valuetext', stage ? `Stage ${t.index + 1} of ${n}` : 'No stages');
  if (stage) $('caption').innerHTML = `<span class="muted">${t.index + 1}/${n}</span> ${stage.caption}`;
  const present = new Set(t.stages.map((s) => s.step));
  const order = STEP_CHIPS.map((c) => c.id);
  const cur = stage ? order.indexOf(stage.step) : -1;
  for (const li of $('steps').children) {
    const i = order.indexOf(li.dataset.step);
    li.classList.toggle('current', i === cur);
    li.classList.toggle('done', cur >= 0 && i < cur && present.has(li.dataset.step));
    li.classList.toggle('absent', n > 0 && !present.has(li.dataset.step));
    li.firstElementChild.disabled = !present.has(li.dataset.step);
    if (i === cur) li.setAttribute('aria-current', 'step'); else li.removeAttribute('aria-current');
  }
}
