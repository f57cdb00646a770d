/**
 * The studio's message line: errors and notices in plain sentences, in an ARIA live region so tests
 * and screen readers see them too. Notices clear after 8 s, errors after 20 s, and either clears
 * on the user's next action once it has been read for a moment; a question (`ask`) stays until
 * answered.
 *
 * @example
 * messages.error('"face.glb" is truncated');   // shown as '"face.glb" is truncated.'
 * const choice = await messages.ask('Import its 4 animations as takes?', ['Import', 'Skip']);
 */
export class Messages {
  private timer = 0;
  private shownAt = 0;
  private asking: ((choice: string | null) => void) | null = null;

  constructor(private el: HTMLElement) {
    el.setAttribute('role', 'status');
    el.setAttribute('aria-live', 'polite');
    el.title = 'Click to dismiss';
    el.addEventListener('click', (e) => { if (!(e.target as HTMLElement).closest('button')) this.clear(); });
    // the next click or key elsewhere clears a message that has been up for a moment
    const onAction = (e: Event) => {
      if (this.el.hidden || this.asking || this.el.contains(e.target as Node)) return;
      if (performance.now() - this.shownAt > 1500) this.clear();
    };
    window.addEventListener('pointerdown', onAction, true);
    window.addEventListener('keydown', onAction, true);
  }

  /** `text` as a sentence: trimmed, ending with a full stop unless it ends with other punctuation. */
  static sentence(text: string): string {
    const t = text.trim().replace(/\s+/g, ' ').replace(/\.\s*\./g, '.');
    return !t || /[.!?…:]$/.test(t) ? t : `${t}.`;
  }

  private show(text: string, kind: 'error' | 'info', ms: number) {
    this.answer(null);
    this.el.textContent = Messages.sentence(text);
    this.el.dataset.kind = kind;
    this.el.hidden = false;
    this.shownAt = performance.now();
    clearTimeout(this.timer);
    this.timer = window.setTimeout(() => this.clear(), ms);
  }
  error(text: string) { this.show(text, 'error', 20_000); }
  info(text: string) { this.show(text, 'info', 8000); }

  /** Asks a question with one button per choice; resolves with the choice (null if dismissed or replaced). */
  ask(text: string, choices: string[]): Promise<string | null> {
    this.answer(null);
    clearTimeout(this.timer);
    this.el.textContent = Messages.sentence(text);
    this.el.dataset.kind = 'ask';
    this.el.hidden = false;
    const row = document.createElement('span');
    row.className = 'message-choices';
    const done = new Promise<string | null>((resolve) => { this.asking = resolve; });
    for (const c of choices) {
      const b = document.createElement('button');
      b.textContent = c;
      b.addEventListener('click', () => { this.answer(c); this.clear(); });
      row.append(b);
    }
    this.el.append(' ', row);
    return done;
  }

  private answer(choice: string | null) {
    const a = this.asking;
    this.asking = null;
    a?.(choice);
  }

  clear() {
    this.answer(null);
    clearTimeout(this.timer);
    this.el.hidden = true;
    this.el.textContent = '';
  }
}
