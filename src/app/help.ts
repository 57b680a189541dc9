/**
 * The help panel: what the demo shows, what each control does and what the colours mean. It opens
 * by itself on a first visit (remembered in localStorage, so the second visit starts without it),
 * closes with its close button, and the "?" button beside the title opens and closes it again.
 * It sits in the side column under the title, whose space the camera leaves clear (main.ts
 * clearRect), so it never hides the fight.
 */
import { ATTACKER_COLOUR, cssColour, GHOST_COLOUR, SEGMENT_COLOURS, SIM1_COLOUR, SIM2_COLOUR } from './colours.ts';

/** The localStorage key that says the help was shown once. */
export const HELP_SEEN_KEY = 'burst.help.seen';

const sw = (hex: number | string): string => `<span class="sw" style="background:${typeof hex === 'number' ? cssColour(hex) : hex}"></span>`;

const HTML = `
<div class="help-head"><b>What you are looking at</b><button type="button" class="help-close" aria-label="close the help" title="close (? opens it again)">\u00D7</button></div>
<p>The grey attacker strikes the recipient; at the impact the recipient is handed to a physics
simulation, which reacts and then steers back into a motion-capture clip that a search found
(Zordan et al. 2005). Drag to turn the view, scroll to zoom, space plays and pauses.</p>
<p><b>Colours.</b> ${sw(SEGMENT_COLOURS[0]!)}motion capture before the impact, ${sw(SEGMENT_COLOURS[1]!)}the simulated transition,
${sw(SEGMENT_COLOURS[2]!)}the found clip after it, ${sw(ATTACKER_COLOUR)}the attacker, ${sw(GHOST_COLOUR)}a picked candidate's ghost.
In the plot below (the paper's Figure 1), the waist's height: ${sw(SIM1_COLOUR)}simulation 1 (the naive ragdoll),
${sw(SIM2_COLOUR)}simulation 2 (the active response) and ${sw('#5fd7e8')}the final blend.</p>
<p><b>Ghosts</b> (views: show simulation 1, show simulation 2): see-through figures of the recipient
as each physics pass moved it, from the impact on: ${sw(SIM1_COLOUR)}simulation 1, the naive ragdoll
the search compares with the library, until that pass ends; ${sw(SIM2_COLOUR)}simulation 2, the active
response, over the transition. The recipient you see is simulation 2 blended into the found clip.</p>
<p><b>Controls</b> (each recomputes the response):</p>
<ul>
<li><b>facing</b>: how the recipient stands to the attacker (0\u00B0 faces it, 90\u00B0 shows its left side, 180\u00B0 its back).</li>
<li><b>reaction delay</b>: how long the recipient takes before it acts on the hit.</li>
<li><b>friction</b>: the ground's grip (the naive pass runs on twice it, as the paper's 1.0 for 0.5): low, the feet slip where the blow asks more of the floor than it holds, and the naive pass may find another clip.</li>
<li><b>strike strength</b>: scales the momentum of the strike (the striking limb's mass, at the captured speed).</li>
<li><b>click hit</b>: click any body of the recipient to strike it there, along the view, this hard (N s).</li>
</ul>
<p>The table lists the search's candidates in cost order (the chosen one marked); the strip
(Figure 2) shows the same strike at eight facings: click one to take it. The address bar's link
reproduces what you see.</p>`;

export class HelpPanel {
  readonly element = document.createElement('div');
  readonly button = document.createElement('button');
  /** Called after the panel opens or closes (the page then re-measures the clear part of the view). */
  onToggle: () => void = () => {};

  constructor(private readonly storage: Pick<Storage, 'getItem' | 'setItem'> | null = safeStorage()) {
    this.element.id = 'help';
    this.element.innerHTML = HTML;
    this.element.hidden = true;
    this.element.querySelector('.help-close')!.addEventListener('click', () => this.set(false));
    this.button.type = 'button';
    this.button.id = 'help-button';
    this.button.textContent = '?';
    this.button.title = 'what this demo shows, what the controls do, what the colours mean';
    this.button.setAttribute('aria-label', 'help');
    this.button.addEventListener('click', () => this.set(this.element.hidden));
  }

  /** Opens the panel if this browser has not seen it yet, and remembers that it has. */
  showIfFirstVisit(): void {
    if (this.storage?.getItem(HELP_SEEN_KEY)) return;
    this.storage?.setItem(HELP_SEEN_KEY, '1');
    this.set(true);
  }

  get open(): boolean {
    return !this.element.hidden;
  }

  set(open: boolean): void {
    this.element.hidden = !open;
    // the side column lets the library shrink first while the help is open (style.css)
    this.element.parentElement?.classList.toggle('help-open', open);
    this.button.classList.toggle('on', open);
    this.button.setAttribute('aria-expanded', String(open));
    this.onToggle();
  }
}

/** localStorage, or null where the page may not use it (a sandboxed frame, storage turned off). */
function safeStorage(): Storage | null {
  try {
    return typeof localStorage === 'undefined' ? null : localStorage;
  } catch {
    return null;
  }
}
