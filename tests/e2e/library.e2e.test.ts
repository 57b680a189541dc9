/**
 * Bring your own library: a BVH file dropped on the page (a small CMU-style rig the test writes,
 * seeded) is retargeted, appears in the library list and the clip choosers, and is handed to the
 * search; a malformed file shows its error on the page and nothing already loaded is lost.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { dropFiles, hookState, seeded, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

/**
 * A CMU-style hierarchy (cm), `frames` frames at 30 fps of a seeded sway, as BVH text; `prefix`
 * goes before every joint name (a rig no preset knows).
 */
function cmuStyleBvh(frames: number, seed: number, prefix = ''): string {
  const rand = seeded(seed);
  const joints: string[] = [];
  const lines: string[] = ['HIERARCHY', `ROOT ${prefix}Hips`, '{', '  OFFSET 0 0 0', '  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation'];
  const chain = (names: [string, [number, number, number]][], end: [number, number, number], depth: number): void => {
    const pad = (d: number) => '  '.repeat(d);
    let d = depth;
    for (const [name, off] of names) {
      joints.push(name);
      lines.push(`${pad(d)}JOINT ${prefix}${name}`, `${pad(d)}{`, `${pad(d + 1)}OFFSET ${off.join(' ')}`, `${pad(d + 1)}CHANNELS 3 Zrotation Yrotation Xrotation`);
      d++;
    }
    lines.push(`${'  '.repeat(d)}End Site`, `${'  '.repeat(d)}{`, `${'  '.repeat(d + 1)}OFFSET ${end.join(' ')}`, `${'  '.repeat(d)}}`);
    for (let k = d - 1; k >= depth; k--) lines.push(`${'  '.repeat(k)}}`);
  };
  for (const [s, x] of [['Left', 9], ['Right', -9]] as const) {
    chain([[`${s[0]}HipJoint`, [0, 0, 0]], [`${s}UpLeg`, [x, -4, 0]], [`${s}Leg`, [0, -42, 0]], [`${s}Foot`, [0, -41, 0]]], [0, -4, 12], 1);
  }
  // the spine with both arms off its top; CMU nests the arms under Spine1
  joints.push('LowerBack', 'Spine', 'Spine1');
  lines.push(`  JOINT ${prefix}LowerBack`, '  {', '    OFFSET 0 4 0', '    CHANNELS 3 Zrotation Yrotation Xrotation');
  lines.push(`    JOINT ${prefix}Spine`, '    {', '      OFFSET 0 12 0', '      CHANNELS 3 Zrotation Yrotation Xrotation');
  lines.push(`      JOINT ${prefix}Spine1`, '      {', '        OFFSET 0 12 0', '        CHANNELS 3 Zrotation Yrotation Xrotation');
  chain([['Neck', [0, 14, 0]], ['Head', [0, 8, 0]]], [0, 18, 0], 4);
  for (const [s, x] of [['Left', 1], ['Right', -1]] as const) {
    chain([[`${s}Shoulder`, [0, 10, 0]], [`${s}Arm`, [16 * x, 2, 0]], [`${s}ForeArm`, [0, -28, 0]], [`${s}Hand`, [0, -25, 0]]], [0, -15, 0], 4);
  }
  lines.push('      }', '    }', '  }', '}');
  lines.push('MOTION', `Frames: ${frames}`, 'Frame Time: 0.0333333');
  const phase = joints.map(() => rand() * Math.PI * 2);
  for (let f = 0; f < frames; f++) {
    const t = f / 30;
    const row = [(0.5 * t * 100).toFixed(3), (93 + 2 * Math.sin(6 * t)).toFixed(3), '0.000', '0.000', '0.000', '0.000'];
    for (let j = 0; j < joints.length; j++) {
      const a = 12 * Math.sin(4 * t + phase[j]!);
      row.push((a * 0.2).toFixed(3), (a * 0.1).toFixed(3), a.toFixed(3));
    }
    lines.push(row.join(' '));
  }
  return lines.join('\n') + '\n';
}

test('a dropped BVH file appears in the library, the clip choosers and the search; a malformed one shows its error and loses nothing', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  const s0 = await waitReady(page);
  const shipped = s0.library.length;
  expect(shipped).toBeGreaterThan(0);

  const text = cmuStyleBvh(45, 20260517);
  await dropFiles(page, [{ name: 'cmu_fixture_sway.bvh', text }]);
  await page.waitForFunction(() => window.__burst?.library.includes('cmu_fixture_sway'), null, { timeout: 30_000 });
  const s1 = await hookState(page);
  expect(s1.errors).toEqual([]);
  expect(s1.library.length).toBe(shipped + 1);
  const item = page.locator('#library-list li[data-clip="cmu_fixture_sway"]');
  await expect.poll(() => item.count()).toBe(1);
  expect(await item.innerText()).toContain('45 f');
  const options = await page.locator('[data-control="recipientClip"] select option').allInnerTexts();
  expect(options).toContain('cmu_fixture_sway');

  // a file whose frame line is short: its error is shown with the line, and nothing is lost
  const broken = text.replace(/\n([^\n]+)\n$/, (_m, last: string) => `\n${last.split(' ').slice(0, 20).join(' ')}\n`);
  await dropFiles(page, [{ name: 'broken.bvh', text: broken }]);
  await page.waitForFunction(() => (window.__burst?.errors.length ?? 0) > 0, null, { timeout: 30_000 });
  const shown = await page.locator('#library-errors').innerText();
  expect(shown).toContain('Burst.BVH');
  expect(shown).toContain('broken.bvh');
  expect(shown).toMatch(/line \d+/);
  const s2 = await hookState(page);
  expect(s2.library.length).toBe(shipped + 1);
  expect(s2.library).toContain('cmu_fixture_sway');
  expect(await page.locator('#library-list li').count()).toBe(shipped + 1);

  // the search has it: with the responder, the dropped clip plays as the recipient and is answered
  // (ready() warms the workers up first, so on a loaded machine it may still be starting here)
  await page.waitForFunction(() => window.__burst?.responder !== 'starting', null, { timeout: 90_000 });
  expect((await hookState(page)).responder).toBe('ready');
  await page.waitForFunction(() => !window.__burst?.busy, null, { timeout: 90_000 });
  const before = (await hookState(page)).recomputeCount;
  await page.locator('[data-control="recipientClip"] select').selectOption('cmu_fixture_sway');
  const r = await waitForResult(page, before);
  expect(JSON.parse(r.key)).toContain('cmu_fixture_sway');
  expect(r.frameCount).toBeGreaterThan(10);
  expect(errors).toEqual([]);
});

test('BVH files can be picked too, a dropped JSON joint map joins the chooser and is used, and bad maps or files are reported', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  const s0 = await waitReady(page);
  const shipped = s0.library.length;
  const presets = await page.locator('#joint-map option').allInnerTexts();
  expect(presets).toEqual(expect.arrayContaining(['auto', 'cmu', 'mixamo']));

  // picked through the file input, with the cmu preset chosen
  await page.locator('#joint-map').selectOption('cmu');
  await page.locator('#bvh-input').setInputFiles({ name: 'picked_sway.bvh', mimeType: 'application/octet-stream', buffer: Buffer.from(cmuStyleBvh(30, 7)) });
  await page.waitForFunction(() => window.__burst?.library.includes('picked_sway'), null, { timeout: 30_000 });

  // a rig no preset knows (every joint prefixed): without a map it is refused ...
  const rig = cmuStyleBvh(30, 8, 'rig_');
  await page.locator('#joint-map').selectOption('auto');
  await dropFiles(page, [{ name: 'unmapped_sway.bvh', text: rig }]);
  await page.waitForFunction(() => (window.__burst?.errors.length ?? 0) >= 1, null, { timeout: 30_000 });
  expect(await page.locator('#library-errors').innerText()).toContain('unmapped_sway.bvh');
  // ... and with a JSON map naming its joints, dropped with it, it loads
  const j = (n: string) => `rig_${n}`;
  const map = {
    pelvis: j('Hips'), abdomen: j('Spine'), chest: j('Spine1'), head: j('Head'),
    leftUpperArm: j('LeftArm'), leftForearm: j('LeftForeArm'), leftHand: j('LeftHand'),
    rightUpperArm: j('RightArm'), rightForearm: j('RightForeArm'), rightHand: j('RightHand'),
    leftThigh: j('LeftUpLeg'), leftShin: j('LeftLeg'), leftFoot: j('LeftFoot'),
    rightThigh: j('RightUpLeg'), rightShin: j('RightLeg'), rightFoot: j('RightFoot'),
  };
  await dropFiles(page, [
    { name: 'my_rig.json', text: JSON.stringify(map) },
    { name: 'mapped_sway.bvh', text: rig },
  ]);
  await page.waitForFunction(() => window.__burst?.library.includes('mapped_sway'), null, { timeout: 30_000 });
  expect(await page.locator('#joint-map').inputValue()).toBe('map: my_rig.json');

  // a map with an unknown body, and a file that is not BVH: two messages, nothing lost
  await dropFiles(page, [
    { name: 'bad_map.json', text: JSON.stringify({ torso: 'Spine' }) },
    { name: 'notes.txt', text: 'not motion' },
  ]);
  await page.waitForFunction(() => (window.__burst?.errors.length ?? 0) >= 3, null, { timeout: 30_000 });
  const shown = await page.locator('#library-errors').innerText();
  expect(shown).toContain('Burst.BVH: map bad_map.json: unknown body "torso"');
  expect(shown).toContain('notes.txt: not a .bvh file');
  const s1 = await hookState(page);
  expect(s1.library.length).toBe(shipped + 2);
  expect(s1.library).toEqual(expect.arrayContaining(['picked_sway', 'mapped_sway']));
  expect(errors).toEqual([]);
});
