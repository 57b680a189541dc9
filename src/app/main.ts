/**
 * The demo page: loads the shipped library, starts the responder (physics and search in Web
 * Workers) and the render worker (the 3D view, the timeline bar, the Figure 1 plot and the playback
 * clock). The main thread only routes: it runs the controls and the DOM panels, turns each result
 * into display frames once, and posts messages; nothing runs on it per frame but the orbit camera.
 */
import './style.css';
import * as THREE from 'three';
import { HUMANOID } from '../core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, BODY_NAMES, BODY_STRIDE } from '../core/character/layout.ts';
import type { Clip, MotionLibrary } from '../core/motion/clip.ts';
import { mergeLibraries } from '../core/motion/library-file.ts';
import { fetchLibrary, SHIPPED_LIBRARY_PUBLIC_PATH } from '../core/motion/shipped.ts';
import type { ResponseResult } from '../core/response/types.ts';
import { CameraRig, type ClearRect } from './camera-rig.ts';
import { CandidatesPanel } from './candidates.ts';
import {
  controlsFromQuery, controlsToQuery, DEFAULT_CONTROLS, RESPONSE_KEYS, scenarioKey, scenarioOf, type Controls,
} from './controls-state.ts';
import { download, fileStem, resultToJson } from './export.ts';
import { ControlPanel } from './gui.ts';
import { hashBytes, summariseResult, type BurstHook } from './hook.ts';
import { LibraryPanel, type LibraryEntry } from './library-panel.ts';
import { LoadingScreen } from './loading.ts';
import { presetBar, secondBlowHit, type SecondBlow } from './presets.ts';
import { Figure2Strip } from './figure2-strip.ts';
import { Notices } from './notices.ts';
import { importBvhFiles, JOINT_MAPS, resultToBvh } from './motion-io.ts';
import type { FramesMessage, PlaybackCommand } from './render/protocol.ts';
import { RenderClient } from './render-client.ts';
import { startResponder } from './responder-link.ts';
import { ROW_FACINGS_DEG } from './row-layout.ts';
import { viewCheck } from './view-check.ts';
import { ResponseSession } from './session.ts';
import { shownFromPreview, shownFromResult, type Shown } from './shown.ts';
import { explainMiss, hasStrike } from './strikes.ts';
import { shortClipName } from './candidates.ts';
import { inTasks, nextTask } from './tasks.ts';
import { Timeline } from './timeline.ts';
import { crashWorker, trackWorkers } from './worker-registry.ts';
import { HitChain } from './hit-chain.ts';
import { HelpPanel } from './help.ts';
import { clickImpulse, HitPicker } from './hit-pick.ts';
import { roundHit } from './click-hit.ts';

// before any worker starts, so that the crash hook and diagnostics can find them
trackWorkers();
const loading = new LoadingScreen();

const $ = (id: string): HTMLElement => document.getElementById(id)!;
const statusLine = $('status');
const banner = $('banner');

// --- state -----------------------------------------------------------------------------------
const fromUrl = controlsFromQuery(location.search, DEFAULT_CONTROLS);
const controls: Controls = fromUrl.controls;
let entries: LibraryEntry[] = [];
let library: MotionLibrary = { clips: [] };
const clipByName = new Map<string, Clip>();
let shown: Shown | null = null;
let session: ResponseSession | null = null;
let responder: ReturnType<typeof startResponder> | null = null;
let framedOnce = false;
let resultsShown = 0;
/** When the renderer's last clock arrived (performance.now(), ms): the time shown is extrapolated from it. */
let clockAt = 0;
const picker = new HitPicker(HUMANOID);
const hits = new HitChain({
  request: (key, hit) => session?.request(scenarioOf(controls), key, 0, hit),
  clips: clipByName,
  delay: () => controls.delay,
  friction: () => controls.friction,
});
const hitProblems = hits.fromQuery(location.search);

const hook: BurstHook = {
  ready: false,
  responder: 'starting',
  recomputeCount: 0,
  busy: false,
  counts: { requested: 0, started: 0, shown: 0, stale: 0, failed: 0, background: 0, workerDeaths: 0 },
  lastResult: null,
  controls,
  library: [],
  errors: [],
  workerEvents: [],
  facingRow: { filled: 0, size: ROW_FACINGS_DEG.length, hashes: {}, renders: 0 },
  render: null,
  importing: 0,
  playback: { time: 0, duration: 0, playing: true, speed: 1, played: 0, renderFps: 0, drawnTime: -1, sent: 0, drawnCommands: 0 },
  loading: loading.state,
  camera: { settling: false, userMoved: false },
  lookAt: (from, to) => rig?.lookAt(from, to),
  bodyPose: (role, body, t) => {
    if (!shown) return null;
    const track = role === 'attacker' ? shown.attacker : shown.recipient;
    const f = Math.min(shown.frameCount - 1, Math.max(0, Math.round(t * shown.fps)));
    const o = f * BODY_FRAME_STRIDE + body * BODY_STRIDE;
    const q = new THREE.Quaternion(track[o + 3]!, track[o + 4]!, track[o + 5]!, track[o + 6]!);
    const fwd = new THREE.Vector3(0, 0, 1).applyQuaternion(q);
    return { position: [track[o]!, track[o + 1]!, track[o + 2]!], forward: [fwd.x, fwd.y, fwd.z] };
  },
  viewCheck: () => (rig && shown ? viewCheck(rig.camera, shown, renderClient.viewSize, rig.clearRect) : null),
  query: '',
  status: { text: '', suggestedDistance: null },
  clear: null,
  labels: null,
  setControl: (name, value) => panel?.setControl(name, value),
  seek: (t) => playbackCommand({ op: 'seek', value: t }),
  play: () => playbackCommand({ op: 'play' }),
  pause: () => playbackCommand({ op: 'pause' }),
  pickCandidate: (i) => candidates.pick(i),
  exportJson: () => (shown?.result ? resultToJson(shown.result, controls, location.href) : null),
  exportBvh: () => (shown?.result ? resultToBvh(shown.result) : null),
  clickHits: 0,
  simGhosts: { sim1: null, sim2: null },
  screenOf: (p) => {
    if (!rig) return null;
    const v = new THREE.Vector3(p[0], p[1], p[2]).project(rig.camera);
    const b = $('viewport').getBoundingClientRect();
    return [b.left + ((v.x + 1) / 2) * b.width, b.top + ((1 - v.y) / 2) * b.height];
  },
  crashWorker: async (worker) => {
    if (worker === 'render') {
      renderClient.post({ type: 'crash' });
      return true;
    }
    if (responder && worker !== 'import') return responder.crash(worker);
    return crashWorker(worker);
  },
};
Object.defineProperty(hook, 'busy', { get: () => (session?.busy ?? false) || hits.pending, enumerable: true });
Object.defineProperty(hook, 'clickHits', { get: () => hits.count, enumerable: true });
Object.defineProperty(hook, 'camera', { get: () => ({ settling: rig?.settling ?? false, userMoved: rig?.userMoved ?? false }), enumerable: true });
window.__burst = hook;

function showError(message: string): void {
  hook.errors.push(message);
  libraryPanel.showError(message);
}

const notices = new Notices(banner);
const setNotice = notices.set.bind(notices);

// --- panels ----------------------------------------------------------------------------------
const timeline = new Timeline((c) => playbackCommand(c));
timeline.onSpeed = (v) => panel?.setControl('speed', v);
const candidates = new CandidatesPanel();
const libraryPanel = new LibraryPanel(JOINT_MAPS);
const plotHost = document.createElement('div');
plotHost.id = 'figure1-host';
const strip = new Figure2Strip();
strip.onFacing = (f) => panel?.setControl('facingDeg', f);
$('dock').append(timeline.element, strip.element);
const lower = document.createElement('div');
lower.id = 'dock-lower';
lower.append(plotHost, candidates.element);
$('dock').append(lower);
/** A preset's second blow, landed once the strike it follows (by scenario key) is in. */
let pendingSecond: { key: string; blow: SecondBlow } | null = null;
$('title').append(presetBar((p) => {
  // every control of the preset at once, then one recompute
  Object.assign(controls, p.controls);
  hits.clear();
  pendingSecond = p.second ? { key: scenarioKey(controls), blow: p.second } : null;
  panel?.refresh();
  libraryPanel.markChosen(controls.recipientClip, controls.attackerClip);
  updateUrl();
  recompute(0);
}));
$('side').append(libraryPanel.element);
const help = new HelpPanel();
$('title').prepend(help.button);
$('title').after(help.element);
help.onToggle = () => updateClear();
let panel: ControlPanel | null = null;

// --- drawing: all of it in the render worker; the page keeps the orbit camera ---------------------
const renderClient = new RenderClient({ view: $('viewport'), plot: plotHost, timeline: timeline.barHost, strip: strip.element });
let rig: CameraRig | null = null;
renderClient.onResize = () => updateClear();

/**
 * The part of the 3D view no panel covers, CSS pixels of the view. Each panel over the view takes
 * either a column at its side or a band at its top or bottom, whichever leaves more room.
 */
function clearRect(): ClearRect {
  const v = $('viewport').getBoundingClientRect();
  const r: ClearRect = { left: 0, top: 0, right: v.width, bottom: v.height };
  const area = (c: ClearRect): number => Math.max(0, c.right - c.left) * Math.max(0, c.bottom - c.top);
  const gap = 6;
  const cover = (el: Element | null | undefined, side: 'left' | 'right'): void => {
    if (!el) return;
    const b = el.getBoundingClientRect();
    if (b.width < 1 || b.height < 1 || b.top - v.top > r.bottom || b.bottom - v.top < r.top) return;
    const column = { ...r, [side]: side === 'left' ? Math.max(r.left, b.right - v.left + gap) : Math.min(r.right, b.left - v.left - gap) };
    const fromTop = b.top - v.top < v.height / 2;
    const band = fromTop ? { ...r, top: Math.max(r.top, b.bottom - v.top + gap) } : { ...r, bottom: Math.min(r.bottom, b.top - v.top - gap) };
    Object.assign(r, area(column) >= area(band) ? column : band);
  };
  // the tallest first: it takes a column, and a short one above the view's middle then takes a band
  cover(panel?.gui.domElement, 'right');
  cover($('side'), 'left');
  if (statusLine.textContent) cover(statusLine, 'left');
  return r;
}

function updateClear(): void {
  const v = renderClient.viewSize;
  rig?.setViewport(v.width, v.height, clearRect());
  hook.clear = rig ? rig.clearRect : null;
}

function playbackCommand(command: PlaybackCommand): void {
  hook.playback.sent++;
  renderClient.post({ type: 'playback', command });
}
renderClient.onCanvas = (c) => rig?.attach(c);
renderClient.onRestart = (why) => {
  const text = `the render worker stopped (${why}); a new one was started`;
  hook.workerEvents.push(text);
  setNotice('worker', text, 'warn', why, 15_000);
};
renderClient.onMessage = (m) => {
  if (m.type === 'error') showError(m.message);
  else if (m.type === 'labels') hook.labels = { plot: m.plot, timeline: m.timeline, plotSize: m.plotSize };
  else if (m.type === 'stats') hook.render = { frames: m.frames, pixelRatio: m.pixelRatio, frameMs: m.frameMs, intervalMs: m.intervalMs, mode: renderClient.mode };
  else if (m.type === 'clock') {
    hook.playback.time = m.time;
    hook.playback.duration = m.duration;
    hook.playback.playing = m.playing;
    hook.playback.speed = m.speed;
    hook.playback.played = m.played;
    hook.playback.renderFps = m.renderFps;
    hook.playback.drawnTime = m.drawnTime;
    hook.playback.drawnCommands = m.drawnCommands;
    clockAt = performance.now();
    hook.facingRow.renders = m.stripRenders;
    hook.simGhosts = m.simsDrawn;
    if (hook.render) hook.render.frames = m.frames;
    timeline.setClock(m.time, m.duration, m.playing, m.renderFps);
  }
};
let rowFilled = 0;

function framesOf(s: Shown): FramesMessage {
  return { fps: s.fps, frameCount: s.frameCount, duration: s.duration, recipient: s.recipient, attacker: s.attacker, segment: s.segment, focus: s.focus };
}

candidates.onPick = (c) => {
  const clip = c ? clipByName.get(c.clip) : undefined;
  if (!c || !clip || !shown) {
    renderClient.post({ type: 'ghost', ghost: null });
    return;
  }
  renderClient.post({
    type: 'ghost',
    ghost: {
      bodies: clip.bodies, frameCount: clip.frameCount, fps: clip.fps, clipTime: c.clipTime,
      sceneTime: Math.max(0, shown.impactTime) + c.handoverTime,
      yaw: c.alignment.yaw, x: c.alignment.x, z: c.alignment.z,
    },
  });
};

/** Tells the renderer which simulation ghosts to draw. */
function postSimsVisible(): void {
  renderClient.post({ type: 'sims-visible', sim1: controls.showSim1, sim2: controls.showSim2 });
}

function updateUrl(): void {
  hook.query = controlsToQuery(controls) + hits.query();
  history.replaceState(null, '', `?${hook.query}`);
}

function show(next: Shown): void {
  shown = next;
  renderClient.post({
    type: 'shown',
    frames: framesOf(next),
    marks: { duration: next.duration, fps: next.fps, segment: next.segment, impactTime: next.impactTime, transition: next.transition, later: next.later },
    plot: next.plot,
    sims: next.sims,
  });
  renderClient.post({ type: 'row-facing', facingDeg: controls.facingDeg });
  strip.setCurrent(controls.facingDeg);
  // frame both characters over the whole response: at once the first time, then gliding
  if (rig) {
    rig.frameFight(next.view, { glide: framedOnce });
    framedOnce = true;
  }
}

function showPreview(): void {
  const a = clipByName.get(controls.attackerClip), r = clipByName.get(controls.recipientClip);
  if (!a || !r) return;
  show(shownFromPreview(a, r, controls));
  candidates.setCandidates(null, [], hook.responder === 'failed' ? 'no responder: the clips play as captured' : 'computing\u2026');
}


/** A current result: shown in a few short tasks (frames and 3D, then the panels, then the counts). */
function onResult(key: string, r: ResponseResult, ms: number): void {
  const byClick = key !== scenarioKey(controls);
  inTasks([
    () => {
      show(shownFromResult(HUMANOID, r));
      if (resultsShown++ === 0) {
        loading.advance('response', `${(ms / 1000).toFixed(1)} s`);
        loading.finish();
      }
      renderClient.post({ type: 'ghost', ghost: null });
    },
    () => {
      candidates.setCandidates(r.match, r.match?.alternatives ?? [], r.contact ? 'no match' : 'the strike missed: the clips play through', !byClick);
    },
    () => {
      const t = r.timings;
      const { text, suggestion } = byClick ? describeHit(r) : describe(r);
      hook.status = { text, suggestedDistance: suggestion };
      statusLine.textContent = `${text}\ncomputed in ${(ms / 1000).toFixed(1)} s (hover for the figures)`;
      statusLine.title =
        `response in ${ms.toFixed(0)} ms (simulation 1 ${t.sim1Ms.toFixed(0)}, search ${t.searchMs.toFixed(0)}, ` +
        `simulation 2 ${t.sim2Ms.toFixed(0)}, blend ${t.blendMs.toFixed(0)} ms; physics steps ${t.physicsSteps.one + t.physicsSteps.two}, ${t.physicsSteps.two} with both characters)` +
        (r.match ? `; found ${r.match.clip} at ${r.match.clipTime.toFixed(2)} s` : '') +
        (r.quality ? `\n${qualityLine(r.quality)}` : '');
      const warnings = r.warnings ?? [];
      const first = warnings[0] ?? '';
      const more = first.length > 90 || warnings.length > 1 ? '\u2026' : '';
      setNotice('result', warnings.length ? `${warnings.length} warning${warnings.length > 1 ? 's' : ''}: ${first.slice(0, 90)}${more}` : '', 'info', warnings.join('\n'));
      // a click's hit leaves the strike, and so its Figure 2 strip, as it was
      if (!byClick) clearRow();
      if (controls.showRow) queueRow();
    },
    () => {
      hook.lastResult = summariseResult(key, r, ms);
      hook.recomputeCount++;
    },
  ]);
}

/**
 * The result in plain words: when the strike landed, where the recipient went back to motion
 * capture and after how long a transition; or why it missed, with a distance to try.
 */
function describe(r: ResponseResult): { text: string; suggestion: number | null } {
  const strike = shortClipName(r.scenario.attackerClip);
  if (!r.contact) {
    const a = clipByName.get(r.scenario.attackerClip), b = clipByName.get(r.scenario.recipientClip);
    if (!a || !b) return { text: `the ${strike} missed the recipient`, suggestion: null };
    const m = explainMiss(HUMANOID, r, a, b);
    return { text: m.text, suggestion: m.suggestion };
  }
  const later = r.laterHits ?? [];
  const then = later.length ? `, then ${later.length} more hit${later.length > 1 ? 's' : ''}` : '';
  if (!r.match || !r.transition) return { text: `the ${strike} hit at ${r.impactTime.toFixed(2)} s; no clip fits the reaction, so it plays as simulated${then}`, suggestion: null };
  const fell = r.quality?.fell ? 'was knocked down and ' : '';
  const length = r.transition.end - r.transition.start;
  return {
    text: `the ${strike} hit at ${r.impactTime.toFixed(2)} s: the recipient ${fell}landed on ${shortClipName(r.match.clip)} ` +
      `at ${r.match.clipTime.toFixed(2)} s after a ${length.toFixed(2)} s transition${then}`,
    suggestion: null,
  };
}

/** A click's hit in plain words: where and how hard it landed, and where the recipient went back to motion capture. */
function describeHit(r: ResponseResult): { text: string; suggestion: number | null } {
  const h = lastHit;
  const where = h ? `your ${h.impulse.toFixed(0)} N s hit on the ${BODY_NAMES[h.body]}` : 'your hit';
  const fell = r.quality?.fell ? 'was knocked down and ' : '';
  const tail = r.match && r.transition
    ? `: the recipient ${fell}landed on ${shortClipName(r.match.clip)} at ${r.match.clipTime.toFixed(2)} s after a ${(r.transition.end - r.transition.start).toFixed(2)} s transition`
    : '';
  return { text: `${where} at ${r.impactTime.toFixed(2)} s${tail}`, suggestion: null };
}

/**
 * The result's quality figures in two lines: the seams (degrees, m/s), the transition's peak joint and
 * root speeds, how deep the characters go into each other and into the ground, foot skate, fall.
 */
function qualityLine(q: NonNullable<ResponseResult['quality']>): string {
  const f = (v: number | null | undefined, digits: number) => (v === null || v === undefined || !Number.isFinite(v) ? 'n/a' : v.toFixed(digits));
  return `seam in ${f(q.spliceIn.poseDeg, 1)}\u00B0 ${f(q.spliceIn.rootVelocityJump, 2)} m/s, ` +
    `out ${f(q.spliceOut.poseDeg, 1)}\u00B0 ${f(q.spliceOut.rootVelocityJump, 2)} m/s; ` +
    `fastest joint ${f(q.peakJointSpeed, 0)} rad/s, root ${f(q.peakRootSpeed, 2)} m/s\n` +
    `into the attacker ${f(q.characterPenetrationCm, 1)} cm, into the ground ${f(q.groundPenetrationCm, 1)} cm; ` +
    `foot skate ${f(q.footSkateCm, 1)} cm` + (q.fell ? '; fell' : '');
}

let rowGeneration = 0;
const filledFacings = new Set<number>();
function clearRow(): void {
  rowGeneration++;
  rowFilled = 0;
  hook.facingRow.filled = 0;
  hook.facingRow.hashes = {};
  renderClient.post({ type: 'row-clear' });
  filledFacings.clear();
  strip.setFilled(filledFacings);
}

function queueRow(): void {
  if (!session) return;
  session.queueBackground(
    ROW_FACINGS_DEG.filter((f) => !filledFacings.has(f)).map((f) => ({ tag: String(f), scenario: scenarioOf({ ...controls, facingDeg: f }) })),
  );
}

function recompute(debounceMs = 120): void {
  clearRow();
  if (!session) {
    showPreview();
    return;
  }
  statusLine.textContent = 'computing the response\u2026';
  statusLine.title = '';
  session.request(scenarioOf(controls), scenarioKey(controls), debounceMs);
}

function onControl(name: keyof Controls, responseChanged: boolean): void {
  if (responseChanged && RESPONSE_KEYS.includes(name)) hits.clear();
  if (name === 'attackerClip' || name === 'recipientClip') libraryPanel.markChosen(controls.recipientClip, controls.attackerClip);
  if (name === 'speed') {
    playbackCommand({ op: 'speed', value: controls.speed });
    timeline.setSpeed(controls.speed);
  }
  if (name === 'loop') playbackCommand({ op: 'loop', value: controls.loop });
  if (name === 'showSim1' || name === 'showSim2') postSimsVisible();
  if (name === 'showRow') {
    renderClient.post({ type: 'row-visible', visible: controls.showRow });
    $('app').classList.toggle('row-on', controls.showRow);
    document.documentElement.classList.toggle('row-on', controls.showRow);
    if (controls.showRow && rowFilled === 0 && shown?.result) queueRow();
    if (!controls.showRow) session?.clearBackground();
  }
  updateUrl();
  if (responseChanged && RESPONSE_KEYS.includes(name)) recompute();
}

/** The clips with a detected strike (strikes.ts), and the chosen strike clip even without one. */
function strikeNames(): string[] {
  return hook.library.filter((n) => n === controls.attackerClip || hasStrike(clipByName.get(n)!));
}

function setLibrary(next: LibraryEntry[]): void {
  const merged = mergeLibraries([{ clips: next.map((e) => e.clip) }]);
  entries = next;
  library = merged;
  clipByName.clear();
  for (const c of merged.clips) clipByName.set(c.name, c);
  hook.library = merged.clips.map((c) => c.name);
  libraryPanel.setEntries(entries);
  libraryPanel.markChosen(controls.recipientClip, controls.attackerClip);
  panel?.setClipNames(hook.library, strikeNames());
}

libraryPanel.onChoose = (clip, as) => {
  const c = clipByName.get(clip);
  if (as === 'attacker' && c && !hasStrike(c)) {
    statusLine.textContent = `${shortClipName(clip)} has no strike (no hand or foot reaching out fast at trunk height): pick a kick or a punch`;
    return;
  }
  panel?.setControl(as === 'attacker' ? 'attackerClip' : 'recipientClip', clip);
};

const jointMaps = [...JOINT_MAPS];
libraryPanel.onFiles = (files, jointMap) => {
  hook.importing++;
  void importBvhFiles(files, jointMap, new Set(clipByName.keys()))
    .then(({ clips, errors, maps }) => {
      for (const e of errors) showError(e);
      if (maps.length) {
        jointMaps.push(...maps.filter((m) => !jointMaps.includes(m)));
        libraryPanel.setJointMaps(jointMaps, maps[maps.length - 1]);
      }
      if (clips.length === 0) return;
      setLibrary([...entries, ...clips.map((c) => ({ clip: c.clip, origin: c.file }))]);
      statusLine.textContent = `added ${clips.map((c) => c.clip.name).join(', ')} to the library`;
      hits.clear();
      updateUrl();
      if (session) session.setLibrary(library, scenarioOf(controls), scenarioKey(controls));
    })
    .finally(() => hook.importing--);
};

// --- start -----------------------------------------------------------------------------------
function pickDefault(name: string, fallbacks: RegExp): string {
  if (clipByName.has(name)) return name;
  const names = [...clipByName.keys()];
  return names.find((n) => fallbacks.test(n)) ?? names[0] ?? name;
}

async function start(): Promise<void> {
  for (const p of [...fromUrl.problems, ...hitProblems]) showError(p);
  updateUrl();
  await renderClient.start();
  loading.advance('module');
  rig = new CameraRig(renderClient.canvases.view);
  help.showIfFirstVisit();
  updateClear();
  const panels = new ResizeObserver(() => updateClear());
  for (const el of [$('side'), statusLine]) panels.observe(el);
  playbackCommand({ op: 'speed', value: controls.speed });
  playbackCommand({ op: 'loop', value: controls.loop });
  timeline.setSpeed(controls.speed);
  statusLine.textContent = 'loading the motion library\u2026';
  let shipped: MotionLibrary;
  try {
    shipped = await fetchLibrary(`./${SHIPPED_LIBRARY_PUBLIC_PATH}`);
    loading.advance('library', `${shipped.clips.length} clips`);
  } catch (err) {
    showError(err instanceof Error ? err.message : String(err));
    shipped = { clips: [] };
    loading.set('library', 'failed', 'could not be read (see the message on the left)');
    loading.finish(2500);
  }
  setLibrary(shipped.clips.map((clip) => ({ clip, origin: 'shipped' })));
  for (const key of ['attackerClip', 'recipientClip'] as const) {
    const want = controls[key];
    const got = pickDefault(want, key === 'attackerClip' ? /kick|punch|strike/i : /walk|idle|stand|run/i);
    if (got !== want && clipByName.size > 0) {
      if (want !== DEFAULT_CONTROLS[key]) showError(`Burst.URL: ${key === 'attackerClip' ? 'attacker' : 'recipient'}=${want}: no such clip in the library; using ${got}`);
      controls[key] = got;
    }
  }
  libraryPanel.markChosen(controls.recipientClip, controls.attackerClip);
  panel = new ControlPanel(controls, hook.library, strikeNames(), {
    changed: onControl,
    playPause: () => playbackCommand({ op: 'toggle' }),
    step: (n) => playbackCommand({ op: 'step', value: n }),
    frameFight: () => shown && rig?.frameFight(shown.view, { glide: true, reset: true }),

    exportJson: () => {
      const text = hook.exportJson();
      if (text) download(`${fileStem(controls)}.json`, text, 'application/json');
      else showError('Burst.App: export: no response to export yet');
    },
    exportBvh: () => {
      try {
        const text = hook.exportBvh();
        if (text) download(`${fileStem(controls)}.bvh`, text, 'text/plain');
        else showError('Burst.App: export: no response to export yet');
      } catch (err) {
        showError(err instanceof Error ? err.message : String(err));
      }
    },
  });
  updateUrl();
  new ResizeObserver(() => updateClear()).observe(panel.gui.domElement);
  // small screens: the playback folder closed (the timeline has play and speed) and the library folded
  if (matchMedia('(max-width: 1100px), (max-height: 760px)').matches) {
    panel.closeFolder('playback');
    panel.closeFolder('click a body to hit it');
    panel.closeFolder('views');
    libraryPanel.setCollapsed(true);
  }
  updateClear();
  renderClient.post({ type: 'row-visible', visible: controls.showRow });
  postSimsVisible();
  $('app').classList.toggle('row-on', controls.showRow);
  document.documentElement.classList.toggle('row-on', controls.showRow);
  showPreview();

  try {
    responder = startResponder(library, (t) => {
      const text = `the ${t.worker} worker stopped (${t.message}); a new one was started`;
      hook.counts.workerDeaths++;
      hook.workerEvents.push(text);
      setNotice('worker', text, 'warn', t.message, 15_000);
    });
    session = new ResponseSession(responder, {
      // a link's click hits are replayed on the strike first; only the last stage is shown
      result: (key, r, ms) => {
        const shownNow = hits.onResult(key, scenarioKey(controls), r);
        if (shownNow && pendingSecond && shownNow.key === pendingSecond.key && shownNow.key === scenarioKey(controls)) {
          // a preset's second blow lands on the strike's response; the two are shown together
          const hit = secondBlowHit(HUMANOID, shownNow.result, pendingSecond.blow);
          pendingSecond = null;
          if (hit && hits.add(hit)) return;
        } else if (shownNow && shownNow.key === scenarioKey(controls)) pendingSecond = null; // another strike: the blow is off
        if (shownNow) {
          onResult(shownNow.key, shownNow.result, ms);
          if (shownNow.key !== scenarioKey(controls)) afterHit(shownNow.result);
        }
      },
      background: (tag, r) => {
        const gen = rowGeneration;
        nextTask(() => {
          if (gen !== rowGeneration) return; // the row was cleared meanwhile
          renderClient.post({ type: 'row-result', facingDeg: Number(tag), frames: framesOf(shownFromResult(HUMANOID, r)) });
          hook.facingRow.filled = ++rowFilled;
          filledFacings.add(Number(tag));
          strip.setFilled(filledFacings);
          hook.facingRow.hashes[tag] = hashBytes(r.recipient.poses);
        });
      },
      error: (message, kind) => {
        showError(kind === 'background' ? `Figure 2 row: ${message}` : message);
        const back = kind === 'main' ? hits.failed() : null;
        if (back) onResult(back.key, back.result, 0);
        if (kind === 'main') statusLine.textContent = 'the response failed (see the message on the left)';
      },
    });
    session.counts.workerDeaths = hook.counts.workerDeaths;
    hook.counts = session.counts;
    recompute(0);
    responder.whenReady().then(
      () => {
        hook.responder = 'ready';
        loading.advance('database');
      },
      () => {
        // the failed first request has shown why
        hook.responder = 'failed';
        loading.set('database', 'failed', 'could not start: the clips play as captured');
        loading.finish(2500);
        statusLine.textContent = 'the responder could not start: the clips play as captured';
      },
    );
  } catch (err) {
    hook.responder = 'failed';
    showError(err instanceof Error ? err.message : String(err));
    loading.set('database', 'failed', 'could not start: the clips play as captured');
    loading.finish(2500);
  }
  // ready: the library is in and the view shows a picture
  await renderClient.firstPicture;
  hook.ready = true;
}

// --- click-to-hit: a click (not a drag) on a body of the recipient strikes it there ----------------
let lastHit: { body: number; impulse: number } | null = null;

/** The scene time the view shows now, seconds: the renderer's last clock, moved on by the time since. */
function shownTime(): number {
  const p = hook.playback;
  if (!p.playing) return p.time;
  const t = p.time + ((performance.now() - clockAt) / 1000) * p.speed;
  return p.duration > 0 ? (controls.loop ? t % p.duration : Math.min(t, p.duration)) : 0;
}

function clickHit(x: number, y: number): void {
  if (!shown?.result || !rig || !session) return;
  if (session.busy || hits.pending) {
    statusLine.textContent = 'still computing the last response: click again when it plays';
    return;
  }
  const frame = Math.min(shown.frameCount - 1, Math.max(0, Math.round(shownTime() * shown.fps)));
  const v = renderClient.viewSize;
  const pick = picker.pick(rig.camera, x, y, v.width, v.height, shown.recipient, frame * BODY_FRAME_STRIDE);
  if (!pick) return;
  const hit = roundHit({ frame, body: pick.body, point: pick.point, impulse: clickImpulse(pick.direction, controls.hitImpulse) });
  if (!hits.add(hit)) return;
  lastHit = { body: hit.body, impulse: Math.hypot(...hit.impulse) };
  // hold the struck frame while the response computes
  playbackCommand({ op: 'seek', value: frame / shown.fps, pause: true });
  statusLine.textContent = `hitting the ${BODY_NAMES[hit.body]} with ${lastHit.impulse.toFixed(0)} N s at ${(frame / shown.fps).toFixed(2)} s…`;
  statusLine.title = '';
}

/** A click's response is shown: play it from a little before the hit. */
function afterHit(r: ResponseResult): void {
  updateUrl();
  playbackCommand({ op: 'seek', value: Math.max(0, r.impactTime - 0.5) });
  playbackCommand({ op: 'play' });
}

{
  let down: { x: number; y: number; t: number } | null = null;
  const view = $('viewport');
  view.addEventListener('pointerdown', (e) => {
    down = e.button === 0 ? { x: e.clientX, y: e.clientY, t: performance.now() } : null;
  });
  view.addEventListener('pointerup', (e) => {
    const d = down;
    down = null;
    // a click, not the end of an orbit drag
    if (!d || e.button !== 0 || Math.hypot(e.clientX - d.x, e.clientY - d.y) > 5 || performance.now() - d.t > 600) return;
    const b = view.getBoundingClientRect();
    clickHit(e.clientX - b.left, e.clientY - b.top);
  });
}

// --- the orbit camera: the only per-frame work on the page, and it posts only when the camera moves
function tick(): void {
  const cam = rig?.update();
  if (cam) renderClient.post({ type: 'camera', camera: cam });
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);

void start();
