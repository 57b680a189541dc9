/**
 * Bring your own library: drop BVH files anywhere on the page (or pick them), choose the joint map
 * that retargets them onto the Burst character, and see every clip, shipped and yours, in a list.
 * Importing is the caller's (onFiles); a file that fails shows its error here and nothing already
 * loaded is lost.
 */
import type { Clip } from '../core/motion/clip.ts';

export interface LibraryEntry {
  clip: Clip;
  /** 'shipped' for the page's library file, otherwise the file it came from. */
  origin: string;
}

export class LibraryPanel {
  readonly element = document.createElement('div');
  private readonly list = document.createElement('ul');
  private readonly errors = document.createElement('div');
  private readonly count = document.createElement('span');
  private readonly mapSelect = document.createElement('select');
  private readonly input = document.createElement('input');
  /** Called with the dropped or picked files and the chosen joint map. */
  onFiles: (files: File[], jointMap: string) => void = () => {};
  /** Called when a clip in the list is clicked: as the recipient's clip, or (shift-click) the strike's. */
  onChoose: (clip: string, as: 'recipient' | 'attacker') => void = () => {};

  /** Folds the panel to its title (and any errors), or unfolds it. */
  setCollapsed(collapsed: boolean): void {
    this.element.classList.toggle('collapsed', collapsed);
  }

  constructor(jointMaps: string[]) {
    const el = this.element;
    el.id = 'library';
    const title = document.createElement('div');
    title.className = 'panel-title';
    title.append('library ', this.count);
    title.title = 'fold or unfold the library';
    title.addEventListener('click', () => this.setCollapsed(!this.element.classList.contains('collapsed')));
    const row = document.createElement('div');
    row.className = 'row';
    const label = document.createElement('label');
    label.textContent = 'joint map ';
    this.mapSelect.id = 'joint-map';
    this.setJointMaps(jointMaps);
    label.appendChild(this.mapSelect);
    this.input.type = 'file';
    this.input.accept = '.bvh,.json';
    this.input.multiple = true;
    this.input.id = 'bvh-input';
    this.input.hidden = true;
    const pick = document.createElement('button');
    pick.type = 'button';
    pick.textContent = 'add BVH\u2026';
    pick.addEventListener('click', () => this.input.click());
    this.input.addEventListener('change', () => {
      const files = Array.from(this.input.files ?? []);
      this.input.value = '';
      if (files.length) this.onFiles(files, this.mapSelect.value);
    });
    row.append(label, pick, this.input);
    const hint = document.createElement('div');
    hint.className = 'muted';
    hint.textContent = 'drop .bvh files anywhere on the page (and a .json joint map, if your rig needs one)';
    this.errors.id = 'library-errors';
    this.errors.setAttribute('role', 'alert');
    this.list.id = 'library-list';
    this.list.title = 'click: play this clip as the recipient; shift-click: as the strike';
    this.list.addEventListener('click', (e) => {
      const li = (e.target as HTMLElement).closest('li[data-clip]') as HTMLElement | null;
      if (li) this.onChoose(li.dataset.clip!, e.shiftKey ? 'attacker' : 'recipient');
    });
    el.append(title, row, hint, this.errors, this.list);

    const overlay = document.createElement('div');
    overlay.id = 'drop-overlay';
    overlay.textContent = 'drop BVH files to add them to the library';
    document.body.appendChild(overlay);
    let depth = 0;
    window.addEventListener('dragenter', (e) => {
      if (!e.dataTransfer?.types.includes('Files')) return;
      depth++;
      overlay.classList.add('shown');
    });
    window.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) overlay.classList.remove('shown');
    });
    window.addEventListener('dragover', (e) => e.preventDefault());
    window.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      overlay.classList.remove('shown');
      const files = Array.from(e.dataTransfer?.files ?? []);
      if (files.length) this.onFiles(files, this.mapSelect.value);
    });
  }

  /** Sets the joint map choices, selecting `select` (or keeping the current choice). */
  setJointMaps(names: string[], select?: string): void {
    const current = select ?? this.mapSelect.value;
    this.mapSelect.innerHTML = '';
    for (const n of names) {
      const o = document.createElement('option');
      o.value = n;
      o.textContent = n;
      this.mapSelect.appendChild(o);
    }
    if (names.includes(current)) this.mapSelect.value = current;
  }

  get jointMap(): string {
    return this.mapSelect.value;
  }

  /** Marks the clips in use. */
  markChosen(recipient: string, attacker: string): void {
    for (const li of this.list.querySelectorAll('li[data-clip]')) {
      const name = (li as HTMLElement).dataset.clip;
      li.classList.toggle('recipient', name === recipient);
      li.classList.toggle('attacker', name === attacker);
    }
  }

  setEntries(entries: LibraryEntry[]): void {
    this.count.textContent = `(${entries.length} clips)`;
    this.list.innerHTML = '';
    for (const e of entries) {
      const li = document.createElement('li');
      li.dataset.clip = e.clip.name;
      li.className = e.origin === 'shipped' ? 'shipped' : 'user';
      const name = document.createElement('span');
      name.className = 'name';
      name.textContent = e.clip.name;
      const info = document.createElement('span');
      info.className = 'info';
      const secs = (e.clip.frameCount - 1) / e.clip.fps;
      info.textContent = `${secs.toFixed(1)} s, ${e.clip.frameCount} f` + (e.origin === 'shipped' ? '' : `, ${e.origin}`);
      li.title = `${e.clip.source}\nclick: as the recipient; shift-click: as the strike`;
      li.append(name, info);
      this.list.appendChild(li);
    }
  }

  /** Shows an error (kept until dismissed). */
  showError(message: string): void {
    const div = document.createElement('div');
    div.className = 'error';
    div.textContent = message;
    const x = document.createElement('button');
    x.type = 'button';
    x.textContent = '\u00D7';
    x.title = 'dismiss';
    x.addEventListener('click', () => div.remove());
    div.appendChild(x);
    this.errors.appendChild(div);
  }
}
