/**
 * A response as a filmstrip PNG, to look at motion frame by frame: each panel a moment, a side
 * view along the line from the attacker to the recipient above and a top view below, bodies as
 * their capsule proxies; the recipient coloured by segment (blue before the impact, red the
 * transition, green the found clip), the attacker grey. Drawn as SVG by Debian's Chromium.
 *
 *   npx tsx scripts/filmstrip.ts out.png '{"attackerClip":"humanoid3d_kick","recipientClip":"humanoid3d_walk","recipientHold":true,"facingDeg":0}' [panels] [stepSeconds] [libraryDir... | reactions]
 *
 * A game's hit instead of a strike: '{"hit":{"clip":"humanoid3d_run","time":0.3,"directionDeg":90,"impulse":90}}'
 * (bench/impulse-audit.ts; the view along the impulse, from where it came).
 * Library folders after the step (burst import's output) are added to the shipped clips.
 * BURST_OPTIONS (JSON) sets response options, e.g. BURST_OPTIONS='{"minActiveTime":0.35}'.
 * FILM_FROM (seconds) starts the strip there instead of 0.1 s before the impact; FILM_ZOOM magnifies
 * the bodies (2: each panel spans 2 m instead of 4).
 */
import { writeFileSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../src/core/character/layout.ts';
import { computeBodyTransforms } from '../src/core/motion/fk.ts';
import { loadShippedLibrary, readLibraryDir } from '../src/core/motion/node-library.ts';
import { mergeLibraries } from '../src/core/motion/library-file.ts';
import { reactionLibrary } from '../bench/reactions-audit.ts';
import { LocalPhysics, LocalSearch } from '../src/core/response/local.ts';
import { computeResponse, type ResponseContext } from '../src/core/response/pipeline.ts';
import { computeImpulseResponse } from '../src/core/response/impulse.ts';
import { impulseScenario } from '../bench/impulse-audit.ts';
import { capsuleProxies, worldSegments } from '../src/core/response/proxies.ts';

const out = process.argv[2] ?? 'film.png';
const scen = JSON.parse(process.argv[3] ?? '{"attackerClip":"humanoid3d_kick","recipientClip":"humanoid3d_walk","recipientHold":true,"facingDeg":0}');
const panels = Number(process.argv[4] ?? 14);
const step = Number(process.argv[5] ?? 0.1);
const extra = process.argv.slice(6);
const library = extra[0] === 'reactions' ? await reactionLibrary() : extra.length === 0 ? await loadShippedLibrary() : mergeLibraries([await loadShippedLibrary(), ...extra.map((d) => readLibraryDir(d))], ['the shipped library', ...extra]);
const physics = await LocalPhysics.load(HUMANOID);
const search = new LocalSearch(library, HUMANOID);
const ctx: ResponseContext = { character: HUMANOID, library, physics, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate, options: JSON.parse(process.env.BURST_OPTIONS ?? '{}') };
// A game's hit ({"hit": {"clip", "time", "directionDeg", "impulse"}}, bench/impulse-audit.ts) or a strike.
const hit = scen.hit ? impulseScenario(library, scen.hit) : null;
const r = hit ? await computeImpulseResponse(ctx, hit) : await computeResponse(ctx, scen);
physics.free();
const proxies = capsuleProxies(HUMANOID);
const B = r.scenario.recipientRootAtImpact;
const ih = hit ? Math.hypot(hit.impulse[0], hit.impulse[2]) || 1 : 1;
const A = hit ? [B[0] - hit.impulse[0] / ih, B[1], B[2] - hit.impulse[2] / ih] : r.scenario.attackerRootAtImpact;
let ux = B[0] - A[0], uz = B[2] - A[2];
const n = Math.hypot(ux, uz) || 1; ux /= n; uz /= n;
// FILM_FOLLOW=1 centres each panel on the recipient's root (a body that travels far, a runner's hit).
let cx = (A[0] + B[0]) / 2, cz = (A[2] + B[2]) / 2;
const follow = process.env.FILM_FOLLOW === '1';
// px per metre: each panel spans 4 m along the strike, or 4 / FILM_ZOOM m.
const W = 220, H = 230, TOP = 170, S = 55 * (Number(process.env.FILM_ZOOM) || 1);
const t0 = process.env.FILM_FROM ? Number(process.env.FILM_FROM) : Math.max(0, r.impactTime - 0.1);
const segs = (poses: Float32Array, k: number) => {
  const b = new Float64Array(BODY_FRAME_STRIDE), s = new Float64Array(96);
  computeBodyTransforms(HUMANOID, poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, b);
  worldSegments(proxies, b, 0, s);
  return s;
};
const colour = (seg: number) => (seg === 0 ? '#2a6fdb' : seg === 1 ? '#d62828' : '#2a9d3a');
let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${W * panels}" height="${H + TOP + 20}" font-family="sans-serif" font-size="11"><rect width="100%" height="100%" fill="white"/>`;
for (let p = 0; p < panels; p++) {
  const t = t0 + p * step;
  const k = Math.min(r.frameCount - 1, Math.round(t * r.fps));
  const ox = p * W + W / 2, gy = H - 15;
  if (follow) [cx, cz] = [r.recipient.poses[k * POSE_STRIDE]!, r.recipient.poses[k * POSE_STRIDE + 2]!];
  // Each panel drawn inside its own clip, so a body that travels off it does not show in the next.
  svg += `<clipPath id="c${p}"><rect x="${p * W}" y="0" width="${W}" height="${H + TOP}"/></clipPath><g clip-path="url(#c${p})">`;
  svg += `<line x1="${p * W}" y1="${gy}" x2="${(p + 1) * W}" y2="${gy}" stroke="#888"/><line x1="${(p + 1) * W}" y1="0" x2="${(p + 1) * W}" y2="${H + TOP}" stroke="#ddd"/>`;
  svg += `<text x="${p * W + 4}" y="12">${t.toFixed(2)} s${k / r.fps >= r.transition!.start && k / r.fps <= r.transition!.end ? ' T' : ''}</text>`;
  const draw = (s: Float64Array, c: string, view: 'side' | 'top') => {
    for (let i = 0; i < 16; i++) {
      const rad = proxies[7 * i + 6]!;
      const P = [0, 3].map((e) => {
        const x = s[6 * i + e]! - cx, y = s[6 * i + e + 1]!, z = s[6 * i + e + 2]! - cz;
        const along = x * ux + z * uz, across = -x * uz + z * ux;
        return view === 'side' ? [ox + along * S, gy - y * S] : [ox + along * S, H + TOP / 2 + across * S];
      });
      svg += `<line x1="${P[0]![0]}" y1="${P[0]![1]}" x2="${P[1]![0]}" y2="${P[1]![1]}" stroke="${c}" stroke-opacity="0.75" stroke-width="${Math.max(1, 2 * rad * S)}" stroke-linecap="round"/>`;
    }
  };
  const sa = r.attacker.poses.length > 0 ? segs(r.attacker.poses, k) : null, sr = segs(r.recipient.poses, k);
  if (sa) draw(sa, '#777', 'side');
  draw(sr, colour(r.recipient.segment[k]!), 'side');
  if (sa) draw(sa, '#777', 'top');
  draw(sr, colour(r.recipient.segment[k]!), 'top');
  svg += '</g>';
}
svg += `<text x="4" y="${H + TOP + 14}">${JSON.stringify(scen)} match ${r.match?.clip}@${r.match?.clipTime.toFixed(2)} handover ${r.match?.handoverTime.toFixed(2)} s; impact ${r.impactTime.toFixed(3)} s</text></svg>`;
const browser = await chromium.launch({ executablePath: process.env.BURST_CHROMIUM ?? '/usr/bin/chromium', args: ['--no-sandbox'] });
const page = await browser.newPage({ viewport: { width: W * panels, height: H + TOP + 20 } });
await page.setContent(svg);
writeFileSync(out, await page.screenshot());
await browser.close();
console.log(out, r.warnings);
