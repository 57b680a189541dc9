/**
 * The banner at the top of the view: one line per kind of notice, 'worker' (a worker died and was
 * replaced; a warning) and 'result' (the current result's warnings; information). A notice with a
 * lifetime clears itself.
 */
type Kind = 'warn' | 'info';

export class Notices {
  private readonly lines = new Map<string, { text: string; title: string; kind: Kind; timer?: ReturnType<typeof setTimeout> }>();

  constructor(private readonly element: HTMLElement) {}

  /** Sets (or, with empty text, clears) the notice `key`; `title` is the full text on hover. */
  set(key: 'worker' | 'result', text: string, kind: Kind, title = '', lifetimeMs = 0): void {
    clearTimeout(this.lines.get(key)?.timer);
    if (text) {
      const timer = lifetimeMs > 0 ? setTimeout(() => this.set(key, '', kind), lifetimeMs) : undefined;
      this.lines.set(key, { text, title, kind, timer });
    } else {
      this.lines.delete(key);
    }
    this.element.replaceChildren(
      ...[...this.lines.values()].map((n) => {
        const line = document.createElement('div');
        line.className = n.kind;
        line.textContent = n.text;
        if (n.title) line.title = n.title;
        return line;
      }),
    );
  }
}
