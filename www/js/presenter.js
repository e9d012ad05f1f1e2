//! Presenter mode: the map and the animation fill the screen of a projector, with large
//! controls and the keyboard shortcuts shown; Escape (or the button) leaves it.

const $ = (id) => document.getElementById(id);

export class Presenter {
  constructor({ onChange }) {
    this.onChange = onChange;
    this.on = false;
    document.addEventListener('fullscreenchange', () => {
      if (!document.fullscreenElement && this.on && this.wentFullscreen) this.toggle(false);
    });
  }

  toggle(on = !this.on) {
    if (on === this.on) return;
    this.on = on;
    document.body.classList.toggle('presenter', on);
    $('btn-present').setAttribute('aria-pressed', String(on));
    $('btn-present').textContent = on ? 'Leave presenter mode' : 'Present';
    if (on) {
      this.wentFullscreen = false;
      // Full screen is a wish, not a need: a browser may refuse it (no user gesture, an iframe).
      document.documentElement.requestFullscreen?.().then(() => { this.wentFullscreen = true; }, () => {});
      $('btn-play').focus();
    } else if (document.fullscreenElement) {
      document.exitFullscreen().catch(() => {});
    }
    this.onChange(on);
  }
}
