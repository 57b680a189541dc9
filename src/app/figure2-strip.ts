/**
 * The Figure 2 strip on the page: a host for the renderer's strip canvas (render/facing-row.ts
 * draws the eight cells) and, over it, one button per facing, labelled, that sets the facing.
 */
import { ROW_FACINGS_DEG } from './row-layout.ts';

export class Figure2Strip {
  readonly element = document.createElement('div');
  private readonly buttons: HTMLButtonElement[] = [];
  /** A cell was clicked: its facing, degrees. */
  onFacing: (facingDeg: number) => void = () => {};

  constructor() {
    this.element.id = 'strip';
    this.element.title = 'Figure 2: the same strike with the recipient turned every 45 degrees; click one to take its facing';
    const cells = document.createElement('div');
    cells.className = 'cells';
    for (const f of ROW_FACINGS_DEG) {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.facing = String(f);
      b.textContent = `${f}\u00B0`;
      b.setAttribute('aria-label', `facing ${f} degrees`);
      b.addEventListener('click', () => this.onFacing(f));
      this.buttons.push(b);
      cells.append(b);
    }
    this.element.append(cells);
  }

  /** Marks the cell of the main response's facing (degrees), if it has one. */
  setCurrent(facingDeg: number): void {
    for (const b of this.buttons) b.classList.toggle('current', Number(b.dataset.facing) === facingDeg);
  }

  /** Marks how many cells have a result, by facing. */
  setFilled(facings: Set<number>): void {
    for (const b of this.buttons) b.classList.toggle('filled', facings.has(Number(b.dataset.facing)));
  }
}
