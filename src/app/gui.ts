/**
 * The lil-gui panel: the response controls with their units (any change recomputes), playback,
 * views and export. Each controller writes into one Controls object; setControl drives a control
 * exactly as the user would (the test hook uses it).
 */
import GUI, { type Controller } from 'lil-gui';
import { NUMERIC, RESPONSE_KEYS, type Controls } from './controls-state.ts';
import { SPEEDS, speedLabel } from './timeline.ts';

export interface GuiActions {
  /** A response control changed (recompute) or a playback one did (only the URL changes). */
  changed(name: keyof Controls, responseChanged: boolean): void;
  playPause(): void;
  step(frames: number): void;
  frameFight(): void;
  exportJson(): void;
  exportBvh(): void;
}

export class ControlPanel {
  readonly gui: GUI;
  private readonly controllers = new Map<keyof Controls, Controller>();

  /** `clipNames` for the recipient, `strikeNames` (the clips with a strike) for the strike. */
  constructor(private readonly controls: Controls, clipNames: string[], strikeNames: string[], private readonly actions: GuiActions) {
    const gui = new GUI({ title: 'Burst', width: 300 });
    gui.domElement.id = 'gui';
    this.gui = gui;
    const response = gui.addFolder('response (recomputes)');
    this.addNumber(response, 'facingDeg');
    this.addNumber(response, 'delay');
    this.addNumber(response, 'friction');
    this.addClip(response, 'attackerClip', 'strike clip', strikeNames);
    this.addClip(response, 'recipientClip', 'recipient clip', clipNames);
    this.addNumber(response, 'distance');
    this.addNumber(response, 'strength');
    const hold = response.add(controls, 'hold').name('recipient holds its pose').onChange(() => actions.changed('hold', true));
    hold.domElement.dataset.control = 'hold';
    this.controllers.set('hold', hold);

    // a click's hit: its size applies to the next click (nothing recomputes)
    const hit = gui.addFolder('click a body to hit it');
    this.addNumber(hit, 'hitImpulse');
    hit.domElement.title = 'click a body of the recipient in the 3D view: it is struck there along the view direction, this hard (N s)';

    const playback = gui.addFolder('playback');
    playback.add({ play: () => actions.playPause() }, 'play').name('play / pause (space)');
    playback.add({ back: () => actions.step(-1) }, 'back').name('step back one frame (\u2190)');
    playback.add({ fwd: () => actions.step(1) }, 'fwd').name('step one frame (\u2192)');
    // a choice of speeds, not a slider: 1x is real time, slow motion is asked for by name
    const speeds: Record<string, number> = {};
    for (const v of SPEEDS.includes(controls.speed) ? SPEEDS : [...SPEEDS, controls.speed]) speeds[v === 1 ? '1x (real time)' : `${speedLabel(v)} (slow motion)`] = v;
    const speed = playback.add(controls, 'speed', speeds).name('playback speed').onChange(() => actions.changed('speed', false));
    speed.domElement.dataset.control = 'speed';
    this.controllers.set('speed', speed);
    const loop = playback.add(controls, 'loop').name('loop').onChange(() => actions.changed('loop', false));
    loop.domElement.dataset.control = 'loop';
    this.controllers.set('loop', loop);

    const views = gui.addFolder('views');
    const row = views.add(controls, 'showRow').name('Figure 2 strip (every 45\u00B0)').onChange(() => actions.changed('showRow', false));
    row.domElement.dataset.control = 'showRow';
    this.controllers.set('showRow', row);
    // the paper's Figure 1 in the scene: the recipient as each physics pass moved it
    for (const [name, label, title] of [
      ['showSim1', 'show simulation 1', 'a ghost of the naive pass (the ragdoll the search compares), from the impact to the end of the pass'],
      ['showSim2', 'show simulation 2', 'a ghost of the active pass (the controller steering to the found clip), over the transition'],
    ] as const) {
      const c = views.add(controls, name).name(label).onChange(() => actions.changed(name, false));
      c.domElement.dataset.control = name;
      c.domElement.title = title;
      this.controllers.set(name, c);
    }
    views.add({ f: () => actions.frameFight() }, 'f').name('frame the fight');
    const exp = gui.addFolder('export current result');
    exp.add({ f: () => actions.exportBvh() }, 'f').name('download BVH (both characters)');
    exp.add({ f: () => actions.exportJson() }, 'f').name('download JSON');
    exp.close();
  }

  private addNumber(folder: GUI, name: keyof typeof NUMERIC): void {
    const spec = NUMERIC[name];
    const c = folder
      .add(this.controls, name, spec.min, spec.max, spec.step)
      .name(`${spec.label} (${spec.unit})`)
      .onChange(() => this.actions.changed(name, RESPONSE_KEYS.includes(name)));
    c.domElement.dataset.control = name;
    this.controllers.set(name, c);
  }

  private addClip(folder: GUI, name: 'attackerClip' | 'recipientClip', label: string, names: string[]): void {
    const c = folder
      .add(this.controls, name, names)
      .name(label)
      .onChange(() => this.actions.changed(name, true));
    c.domElement.dataset.control = name;
    this.controllers.set(name, c);
  }

  /** Replaces the clip choices (after the library changed), keeping each selection if it still exists. */
  setClipNames(names: string[], strikeNames: string[]): void {
    for (const [name, label, list] of [['attackerClip', 'strike clip', strikeNames], ['recipientClip', 'recipient clip', names]] as const) {
      const old = this.controllers.get(name)!;
      const c = old.options(list).name(label).onChange(() => this.actions.changed(name, true));
      c.domElement.dataset.control = name;
      this.controllers.set(name, c);
    }
  }

  /** Sets a control through its controller, exactly as a user would; throws on an unknown name. */
  setControl(name: keyof Controls, value: unknown): void {
    const c = this.controllers.get(name);
    if (!c) throw new Error(`Burst.App: setControl: no control named "${String(name)}"`);
    c.setValue(value);
  }

  /** Closes the folder titled `title` (small screens keep only the response controls open). */
  closeFolder(title: string): void {
    for (const f of this.gui.folders) if (f._title === title) f.close();
  }

  /** Redraws every controller from the Controls object (after it was changed elsewhere). */
  refresh(): void {
    for (const c of this.controllers.values()) c.updateDisplay();
  }
}
