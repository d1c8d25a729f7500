/**
 * What the app tells the user: the error box (with an optional action), the
 * passing notice, and the progress bar with its log (`state().progress`).
 */
import type { ProgressBar } from '../ui/ProgressBar.js';

export class Messages {
  /** The last load failure, as `state().error` reports it. */
  error: string | null = null;
  /** The last notice shown, as `state().notice` reports it. */
  notice: string | null = null;
  /** Every progress report since the last open. */
  readonly progressLog: { stage: string; fraction: number }[] = [];
  #box: HTMLElement | null = null;

  constructor(
    readonly root: HTMLElement,
    readonly progress: ProgressBar,
    /** Told of every error shown (the `tuft-error` event). */
    readonly onError: (text: string) => void,
  ) {}

  /** Shows `text` in the error box (replacing the one on show), with a button for `action`. */
  showError(text: string, action?: { label: string; run: () => void }): void {
    this.clearError();
    const box = document.createElement('div');
    box.className = 'tuft-error';
    box.setAttribute('role', 'alert');
    box.textContent = text;
    if (action) {
      const b = document.createElement('button');
      b.textContent = action.label;
      b.addEventListener('click', () => {
        this.clearError();
        action.run();
      });
      box.appendChild(b);
    }
    const close = document.createElement('button');
    close.textContent = 'Dismiss';
    close.addEventListener('click', () => this.clearError());
    box.appendChild(close);
    this.root.appendChild(box);
    this.#box = box;
    this.onError(text);
  }

  clearError(): void {
    this.#box?.remove();
    this.#box = null;
  }

  /** Shows `text` for six seconds (role="status") and keeps it as the last notice. */
  showNotice(text: string): void {
    this.notice = text;
    const n = document.createElement('div');
    n.className = 'tuft-notice';
    n.setAttribute('role', 'status');
    n.textContent = text;
    this.root.appendChild(n);
    setTimeout(() => n.remove(), 6000);
  }

  /** Shows a progress report and records it. */
  report(stage: string, fraction: number): void {
    this.progressLog.push({ stage, fraction });
    this.progress.show(stage, fraction);
  }

  /** Starts a new progress log (a new open). */
  restart(): void {
    this.clearError();
    this.progressLog.length = 0;
  }

  hideProgress(): void {
    this.progress.hide();
  }
}
