/**
 * The library build (`npm run build:lib`): src/index.ts (burst), src/advanced.ts (burst/advanced),
 * src/node.ts, src/shipped-library.ts, src/three/index.ts (burst/three, with three.js left
 * external) and the CLI (src/cli/main.ts, which bin/burst.js runs from an installed package) as ES
 * modules in dist/lib/, with the two Web Workers as entries of their own, the wasm module copied
 * next to them, and .d.ts types (tsc, tsconfig.lib.json).
 *
 * Everything lands flat in dist/lib/ so that every `new URL('./x', import.meta.url)` in the output
 * points at a file in the same folder. Those expressions stay plain string literals: a game's
 * bundler (vite, webpack 5, esbuild with plugins) recognises them, bundles the workers and copies
 * the wasm and the library file; Node resolves them to file: URLs next to the bundle.
 *
 * The build runs as an SSR build so that vite's own client plugins neither inline the workers and
 * the wasm as data URLs (library mode inlines every asset) nor stub out the node: modules that the
 * code imports dynamically, and only under Node. The rewrite plugin below maps each source-relative
 * URL onto its place in dist/lib and fails the build on any URL it does not know.
 */
import { spawnSync } from 'node:child_process';
import { readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { defineConfig, type Plugin } from 'vite';

const root = dirname(fileURLToPath(import.meta.url));
const outDir = join(root, 'dist/lib');
const WASM = join(root, 'wasm/dist/burst_physics.wasm');

/** Source file (absolute) -> URL relative to dist/lib. */
const targets = new Map<string, string>([
  [join(root, 'src/workers/physics.worker.ts'), './physics.worker.js'],
  [join(root, 'src/workers/search.worker.ts'), './search.worker.js'],
  [WASM, './burst_physics.wasm'],
  // The shipped library stays where the package keeps it (public/motions, which the CLI and
  // burst/node read too) rather than a second copy in dist/lib.
  [join(root, 'public/motions/deepmimic.burstlib'), relative(outDir, join(root, 'public/motions/deepmimic.burstlib'))],
  // The CLI (dist/lib/cli.js) reads the package's version, and `burst bench` runs bench/, which
  // only a clone of the repository has (the command says so when it is missing).
  [join(root, 'package.json'), relative(outDir, join(root, 'package.json'))],
  [join(root, 'bench/run.ts'), relative(outDir, join(root, 'bench/run.ts'))],
]);

const URL_RE = /\bnew\s+URL\s*\(\s*(['"])([^'"]+)\1\s*,\s*import\.meta\.url\s*\)/g;

function rewriteUrls(): Plugin {
  return {
    name: 'burst:lib-urls',
    enforce: 'pre',
    transform(code, id) {
      if (!id.startsWith(join(root, 'src')) || !code.includes('import.meta.url')) return null;
      let changed = false;
      const out = code.replace(URL_RE, (whole, quote: string, spec: string) => {
        // Only relative file references; `new URL(source)` and absolute URLs are left alone.
        if (!spec.startsWith('.')) return whole;
        const target = targets.get(resolve(dirname(id), spec));
        if (target === undefined) {
          this.error(`Burst.LibBuild: ${relative(root, id)}: new URL('${spec}', import.meta.url) points at a file the library build does not ship; add it to vite.lib.config.ts`);
        }
        changed = true;
        return `new URL(${quote}${target}${quote}, import.meta.url)`;
      });
      return changed ? { code: out, map: null } : null;
    },
    generateBundle() {
      this.emitFile({ type: 'asset', fileName: 'burst_physics.wasm', source: readFileSync(WASM) });
    },
  };
}

/** Rewrites `from './x.ts'` to `from './x.js'` in emitted declarations (consumers need no TS flags). */
function fixDeclarationSpecifiers(dir: string): void {
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) fixDeclarationSpecifiers(p);
    else if (name.endsWith('.d.ts')) {
      const text = readFileSync(p, 'utf8');
      const fixed = text.replace(/((?:from|import)\s*\(?\s*['"])(\.{1,2}\/[^'"]+)\.ts(['"])/g, '$1$2.js$3');
      if (fixed !== text) writeFileSync(p, fixed);
    }
  }
}

function declarations(): Plugin {
  return {
    name: 'burst:lib-dts',
    apply: 'build',
    closeBundle() {
      const tsc = spawnSync(process.execPath, [join(root, 'node_modules/typescript/bin/tsc'), '-p', join(root, 'tsconfig.lib.json')], { stdio: 'inherit' });
      if (tsc.status !== 0) throw new Error('Burst.LibBuild: tsc -p tsconfig.lib.json failed (see above)');
      fixDeclarationSpecifiers(outDir);
    },
  };
}

export default defineConfig({
  publicDir: false,
  plugins: [rewriteUrls(), declarations()],
  build: {
    outDir,
    emptyOutDir: true,
    target: 'es2022',
    minify: false,
    ssr: true,
    ssrEmitAssets: true,
    lib: {
      entry: {
        burst: 'src/index.ts',
        advanced: 'src/advanced.ts',
        node: 'src/node.ts',
        'shipped-library': 'src/shipped-library.ts',
        three: 'src/three/index.ts',
        cli: 'src/cli/main.ts',
        'physics.worker': 'src/workers/physics.worker.ts',
        'search.worker': 'src/workers/search.worker.ts',
      },
      formats: ['es'],
    },
    rollupOptions: {
      // burst/three's peer dependency: the game's own copy of three.js, never bundled.
      external: [/^three(\/.*)?$/],
      output: {
        entryFileNames: '[name].js',
        chunkFileNames: '[name]-[hash].js',
      },
    },
  },
});
