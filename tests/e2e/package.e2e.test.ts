/**
 * Burst as a package for games: `npm pack` (which runs the library build), a fresh vite project in
 * a temporary folder that installs the tarball and imports 'burst', built with vite and served with
 * the cross-origin isolation headers, then opened in Chromium; and the same package imported by
 * plain Node from that project. Both must compute a response from the shipped library, using the
 * wasm module and the workers that came inside the package, and agree with each other.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import { tmpdir } from 'node:os';
import { extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, expect, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';

const repo = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const SCENARIO = { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 45 };

/** What both consumers report: the parts of the result that must agree between Node and the page. */
const SUMMARY_JS = `(r) => ({
  contact: r.contact,
  clip: r.match ? r.match.clip : null,
  clipTime: r.match ? r.match.clipTime : null,
  distance: r.match ? r.match.distance : null,
  frameCount: r.frameCount,
  fps: r.fps,
  transition: r.transition,
  segments: [0, 1, 2].map((s) => r.recipient.segment.filter((x) => x === s).length),
  finitePoses: r.recipient.poses.every(Number.isFinite) && r.attacker.poses.every(Number.isFinite),
  quality: r.quality,
  totalMs: r.timings.totalMs,
})`;

const MAIN_JS = `import { createResponder, POSE_STRIDE } from 'burst';
import { fetchShippedLibrary, SHIPPED_LIBRARY_ASSET_URL } from 'burst/shipped-library';

const summarize = ${SUMMARY_JS};
try {
  const library = await fetchShippedLibrary();
  const responder = createResponder({ library });
  const result = await responder.respond(${JSON.stringify(SCENARIO)});
  responder.free();
  window.__burst = { ok: true, poseStride: POSE_STRIDE, libraryUrl: SHIPPED_LIBRARY_ASSET_URL, isolated: crossOriginIsolated, ...summarize(result) };
} catch (e) {
  window.__burst = { ok: false, error: String((e && e.stack) || e) };
}
`;

const NODE_JS = `import { createResponder } from 'burst';
import { loadShippedLibrary } from 'burst/node';
const summarize = ${SUMMARY_JS};
const responder = createResponder({ library: await loadShippedLibrary() });
const result = await responder.respond(${JSON.stringify(SCENARIO)});
responder.free();
process.stdout.write(JSON.stringify(summarize(result)));
`;

const MIME: Record<string, string> = {
  '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.json': 'application/json',
};

let work: string;
let site: string;
let server: Server | undefined;
let origin = '';
const served: string[] = [];
const missing: string[] = [];
let session: BrowserSession | undefined;

function run(cmd: string, args: string[], cwd: string): string {
  const r = spawnSync(cmd, args, { cwd, encoding: 'utf8', maxBuffer: 64 << 20 });
  if (r.status !== 0) throw new Error(`package e2e: ${cmd} ${args.join(' ')} (in ${cwd}) failed with ${r.status}:\n${r.stdout}\n${r.stderr}`);
  return r.stdout;
}

/** A static server for the consumer's build, with the headers that make the page cross-origin isolated. */
function serve(dir: string): Promise<string> {
  server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    const file = normalize(join(dir, path === '/' ? 'index.html' : path));
    served.push(path);
    if (!file.startsWith(dir) || !existsSync(file) || !statSync(file).isFile()) {
      missing.push(path);
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, {
      'Content-Type': MIME[extname(file)] ?? 'application/octet-stream',
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
    });
    res.end(readFileSync(file));
  });
  return new Promise((ok) => server!.listen(0, '127.0.0.1', () => ok(`http://127.0.0.1:${(server!.address() as { port: number }).port}`)));
}

beforeAll(async () => {
  work = mkdtempSync(join(tmpdir(), 'burst-package-'));
  // npm pack runs prepack: set-up (already done) and the library build.
  run('npm', ['pack', '--pack-destination', work, '--loglevel=error'], repo);
  const tarball = readdirSync(work).find((f) => /^burst-.*\.tgz$/.test(f));
  if (!tarball) throw new Error(`package e2e: npm pack left no burst-*.tgz in ${work}`);

  writeFileSync(join(work, 'package.json'), JSON.stringify({ name: 'burst-consumer', private: true, type: 'module' }, null, 2));
  writeFileSync(join(work, 'index.html'), '<!doctype html><html><head><link rel="icon" href="data:,"></head><body><script type="module" src="./main.js"></script></body></html>\n');
  writeFileSync(join(work, 'main.js'), MAIN_JS);
  // A game's vite config needs nothing for Burst: the workers build in vite's default format.
  writeFileSync(join(work, 'vite.config.js'), "export default { logLevel: 'error' };\n");
  run('npm', ['install', '--no-audit', '--no-fund', '--prefer-offline', '--loglevel=error', `./${tarball}`], work);
  run(join(repo, 'node_modules/.bin/vite'), ['build', work], work);
  site = join(work, 'dist');
  origin = await serve(site);
}, 170_000);

afterAll(async () => {
  await session?.close();
  await new Promise((ok) => (server ? server.close(ok) : ok(undefined)));
  if (work) rmSync(work, { recursive: true, force: true });
});

test('the tarball holds the library build, its workers and one wasm, the shipped library and the licences, and no dependency', () => {
  const pkg = join(work, 'node_modules/burst');
  for (const f of [
    'dist/lib/burst.js', 'dist/lib/node.js', 'dist/lib/index.d.ts', 'dist/lib/physics.worker.js', 'dist/lib/search.worker.js', 'dist/lib/burst_physics.wasm',
    'dist/lib/three.js', 'dist/lib/three/index.d.ts', 'public/motions/deepmimic.burstlib', 'bin/burst.js', 'LICENSE', 'THIRD-PARTY-NOTICES.md',
  ]) {
    expect(existsSync(join(pkg, f)), f).toBe(true);
  }
  // The CLI is bundled into dist/lib: no sources, no second wasm, no tsx.
  expect(existsSync(join(pkg, 'src'))).toBe(false);
  expect(existsSync(join(pkg, 'wasm'))).toBe(false);
  expect(existsSync(join(work, 'node_modules/tsx'))).toBe(false);
  const wasm = readFileSync(join(pkg, 'dist/lib/burst_physics.wasm'));
  expect([...wasm.subarray(0, 4)]).toEqual([0x00, 0x61, 0x73, 0x6d]);
  const meta = JSON.parse(readFileSync(join(pkg, 'package.json'), 'utf8')) as { dependencies?: Record<string, string> };
  expect(Object.keys(meta.dependencies ?? {})).toEqual([]);
  // Nothing the demo page uses came along.
  expect(existsSync(join(work, 'node_modules/three'))).toBe(false);
  expect(existsSync(join(work, 'node_modules/lil-gui'))).toBe(false);
});

test('a fresh vite project bundles the package and responds in Chromium, through the workers', async () => {
  // The consumer's build holds the two workers and the wasm module as files of its own.
  const assets = readdirSync(join(site, 'assets'));
  expect(assets.filter((f) => f.endsWith('.wasm')).length).toBeGreaterThanOrEqual(1);
  expect(assets.some((f) => /^physics\.worker-.*\.js$/.test(f))).toBe(true);
  expect(assets.some((f) => /^search\.worker-.*\.js$/.test(f))).toBe(true);
  expect(assets.some((f) => f.endsWith('.burstlib'))).toBe(true);

  session = await openBrowser();
  const { page, errors } = session;
  await page.goto(`${origin}/`, { waitUntil: 'load' });
  await page.waitForFunction(() => (window as unknown as { __burst?: unknown }).__burst !== undefined, undefined, { timeout: 90_000 });
  const got = await page.evaluate(() => (window as unknown as { __burst: Record<string, unknown> }).__burst);
  expect(got.error).toBeUndefined();
  expect(got.ok).toBe(true);
  expect(got.isolated).toBe(true);
  expect(got.poseStride).toBe(67);
  expect(got.contact).toBe(true);
  expect(typeof got.clip).toBe('string');
  expect(String(got.clip).length).toBeGreaterThan(0);
  for (const k of ['clipTime', 'distance', 'totalMs'] as const) expect(Number.isFinite(got[k]), k).toBe(true);
  expect(got.finitePoses).toBe(true);
  const segments = got.segments as number[];
  expect(segments.every((n) => n > 0)).toBe(true);
  const q = got.quality as { peakJointSpeed: number; comShift: number[] };
  expect(q.peakJointSpeed).toBeGreaterThan(0);
  expect(q.peakJointSpeed).toBeLessThan(40);
  expect(q.comShift.every(Number.isFinite)).toBe(true);
  // The page fetched the library, and its workers fetched their scripts and the wasm, from the build.
  expect(served.some((p) => p.endsWith('.burstlib'))).toBe(true);
  expect(served.some((p) => /physics\.worker-.*\.js$/.test(p))).toBe(true);
  expect(served.some((p) => /search\.worker-.*\.js$/.test(p))).toBe(true);
  expect(served.some((p) => p.endsWith('.wasm'))).toBe(true);
  expect(missing).toEqual([]);
  expect(errors).toEqual([]);

  // Node, from the same installed package: in-process, reading the wasm next to the bundle.
  const out = execFileSync(process.execPath, ['--input-type=module', '-e', NODE_JS], { cwd: work, encoding: 'utf8' });
  const node = JSON.parse(out) as Record<string, unknown>;
  expect(node.contact).toBe(true);
  expect(node.finitePoses).toBe(true);
  expect(Number.isFinite(node.clipTime)).toBe(true);
  // Same inputs, same outputs: the page (two workers) and Node (in-process) agree.
  // Everything is bit-identical except the search's window distance, which differs between the
  // browser's and Node's engines in its last bits (seen: 9e-16 of 3.99); the clip and time agree.
  for (const k of Object.keys(node)) {
    if (k === 'totalMs') continue;
    if (k === 'distance') expect(Math.abs((got.distance as number) - (node.distance as number))).toBeLessThan(1e-12 * Math.abs(node.distance as number));
    else expect(got[k], k).toEqual(node[k]);
  }
});

test('the installed CLI runs from the package (bundled) and finds the shipped library and the wasm', () => {
  const out = run(join(work, 'node_modules/.bin/burst'), ['library', '--json'], work);
  const names = (JSON.parse(out) as { name: string }[]).map((c) => c.name);
  expect(names).toContain('humanoid3d_kick');
  expect(names).toContain('humanoid3d_walk');
  const r = JSON.parse(run(join(work, 'node_modules/.bin/burst'), ['respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--hold', '--facing', '45', '--json'], work)) as { contact: boolean; match: { clip: string } };
  expect(r.contact).toBe(true);
  expect(typeof r.match.clip).toBe('string');
  // bench/ is not in the package: the command says where the benchmarks are.
  const bench = spawnSync(join(work, 'node_modules/.bin/burst'), ['bench'], { cwd: work, encoding: 'utf8' });
  expect(bench.status).toBe(2);
  expect(bench.stderr).toMatch(/bench\/\) are in a clone of Burst's repository/);
});

test('the installed types check in a strict TypeScript project: the game API, its literal strides and typed errors', () => {
  writeFileSync(join(work, 'consumer.ts'), `import { BurstError, createResponder, POSE_STRIDE, type HandBack, type ResponseResult, type RespondOptions, type Segment, type SpliceQuality, type CostBreakdown, type Track, type SearchOptions } from 'burst';
import { fetchShippedLibrary } from 'burst/shipped-library';
const stride: 67 = POSE_STRIDE;
export async function run(): Promise<HandBack | null> {
  const responder = createResponder({ library: await fetchShippedLibrary() });
  const options: RespondOptions = { mirrored: false, clips: ['humanoid3d_walk'], place: { x: 0, z: 0, yaw: 0 }, signal: new AbortController().signal };
  try {
    const r: ResponseResult = await responder.respond({ attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 0 }, options);
    const s: Segment = r.recipient.segment[0] as Segment;
    const q: SpliceQuality | undefined = r.quality?.spliceIn;
    const c: CostBreakdown | undefined = r.match?.breakdown;
    const t: Track = r.attacker;
    const so: Partial<SearchOptions> = { latest: 1 };
    void [s, q, c, t, so, stride];
    return r.handBack;
  } catch (e) {
    if (e instanceof BurstError && e.code === 'Burst.Respond') return null;
    throw e;
  } finally {
    responder.free();
  }
}
`);
  writeFileSync(join(work, 'tsconfig.json'), JSON.stringify({
    compilerOptions: { target: 'ES2022', module: 'ESNext', moduleResolution: 'Bundler', strict: true, noEmit: true, lib: ['ES2022', 'DOM'], types: [] },
    files: ['consumer.ts'],
  }));
  run(process.execPath, [join(repo, 'node_modules/typescript/bin/tsc'), '-p', join(work, 'tsconfig.json')], work);
});

/** The TypeScript block of the README's "Use it in a game" section. */
function readmeExample(): string {
  const text = readFileSync(join(repo, 'README.md'), 'utf8');
  const at = text.indexOf('## Use it in a game');
  const block = at < 0 ? null : /```ts\n([\s\S]*?)```/.exec(text.slice(at));
  if (!block) throw new Error('package e2e: README.md has no ```ts block under "## Use it in a game"');
  return block[1]!;
}

test('the README example runs verbatim, in Node, from the installed package', () => {
  const example = readmeExample();
  expect(example.split('\n').length).toBeLessThan(40);
  // Verbatim: the example defines everything it uses.
  const before = '';
  const after = `
process.stdout.write('\\nREADME ' + JSON.stringify({
  contact: result.contact, clip: result.match?.clip ?? null, poses: result.recipient.poses.length / result.frameCount,
  transition: result.recipient.segment.filter((s) => s === SEGMENT.Transition).length,
  hitContact: hit.contact, hitClip: hit.match?.clip ?? null, hitFinite: hit.recipient.poses.every(Number.isFinite),
}) + '\\n');
`;
  const out = execFileSync(process.execPath, ['--input-type=module', '-e', before + example + after], { cwd: work, encoding: 'utf8' });
  const line = out.split('\n').find((l) => l.startsWith('README '));
  expect(line, out).toBeDefined();
  const r = JSON.parse(line!.slice('README '.length)) as Record<string, unknown>;
  expect(r.contact).toBe(true);
  expect(typeof r.clip).toBe('string');
  expect(r.poses).toBe(67);
  expect(r.transition).toBeGreaterThan(0);
  expect(r.hitContact).toBe(true);
  expect(typeof r.hitClip).toBe('string');
  expect(r.hitFinite).toBe(true);
});
