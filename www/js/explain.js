//! "Explain this step": the explanation of the step on screen (lessons.js), one click from the
//! caption; while open it follows the animation from step to step.

import { lessonHtml } from './lessons.js';

const $ = (id) => document.getElementById(id);

export class Explainer {
  constructor(timeline) {
    this.timeline = timeline;
    this.shown = null;
    $('btn-explain').onclick = () => this.toggle();
  }

  get open() {
    return !$('explain').hidden;
  }

  toggle(on = !this.open) {
    $('explain').hidden = !on;
    $('btn-explain').setAttribute('aria-expanded', String(on));
    $('btn-explain').textContent = on ? 'Hide the explanation' : 'Explain this step';
    this.shown = null;
    this.follow();
  }

  /** The step the explanation is about: the stage on screen, or Steps 1-2 with none. */
  step() {
    return this.timeline.current()?.step ?? '1-2';
  }

  follow() {
    if (!this.open) return;
    const id = this.step();
    if (id === this.shown) return;
    this.shown = id;
    $('explain').innerHTML = lessonHtml(id);
  }

  refresh() {
    this.shown = null;
    this.follow();
  }
}
