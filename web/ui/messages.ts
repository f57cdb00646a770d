/**
 * The studio's message line: errors and notices in plain words, in an ARIA live region so tests
 * and screen readers see them too.
 *
 * @example
 * messages.error('"face.glb" is truncated…');
 */
export class Messages {
  constructor(private el: HTMLElement) {
    el.setAttribute('role', 'status');
    el.setAttribute('aria-live', 'polite');
    el.title = 'Click to dismiss';
    el.addEventListener('click', () => this.clear());
  }
  private timer = 0;
  private show(text: string, kind: 'error' | 'info') {
    this.el.textContent = text;
    this.el.dataset.kind = kind;
    this.el.hidden = false;
    clearTimeout(this.timer);
    // notices fade after a while; errors stay until the next message or a click
    if (kind === 'info') this.timer = window.setTimeout(() => this.clear(), 8000);
  }
  error(text: string) { this.show(text, 'error'); }
  info(text: string) { this.show(text, 'info'); }
  clear() { this.el.hidden = true; this.el.textContent = ''; }
}
