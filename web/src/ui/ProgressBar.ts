/** A progress overlay: stage text and a bar (role="progressbar", aria values). */
export class ProgressBar {
  readonly el: HTMLElement;
  #bar: HTMLElement;
  #label: HTMLElement;

  constructor(parent: HTMLElement) {
    this.el = document.createElement('div');
    this.el.className = 'tuft-progress';
    this.el.setAttribute('role', 'progressbar');
    this.el.setAttribute('aria-label', 'Loading groom');
    this.el.setAttribute('aria-valuemin', '0');
    this.el.setAttribute('aria-valuemax', '100');
    this.#label = document.createElement('div');
    this.#label.className = 'tuft-progress-label';
    const track = document.createElement('div');
    track.className = 'tuft-progress-track';
    this.#bar = document.createElement('div');
    this.#bar.className = 'tuft-progress-bar';
    track.appendChild(this.#bar);
    this.el.append(this.#label, track);
    this.el.hidden = true;
    parent.appendChild(this.el);
  }

  show(stage: string, fraction: number): void {
    const pct = Math.round(Math.min(1, Math.max(0, fraction)) * 100);
    this.el.hidden = false;
    this.#label.textContent = `${stage[0].toUpperCase()}${stage.slice(1)}… ${pct}%`;
    this.#bar.style.width = `${pct}%`;
    this.el.setAttribute('aria-valuenow', String(pct));
  }

  hide(): void {
    this.el.hidden = true;
  }
}
