/**
 * Runs every bench/NAME.bench.ts (default export: async () => object) and prints one JSON object:
 * { machine, NAME: figures, ... }. Progress and errors go to stderr; a failing area is reported as
 * { error } under its key and makes the exit code 1, but the others still run.
 */
import { readdirSync } from 'node:fs';
import { cpus } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';

const dir = fileURLToPath(new URL('.', import.meta.url));
const onlyIdx = process.argv.indexOf('--only');
const only = onlyIdx >= 0 ? new Set((process.argv[onlyIdx + 1] ?? '').split(',')) : null;

const out: Record<string, unknown> = {
  machine: { cpus: cpus().length, cpu: cpus()[0]?.model ?? 'unknown', node: process.version },
};
let failed = false;
for (const file of readdirSync(dir).filter((f) => f.endsWith('.bench.ts')).sort()) {
  const name = file.replace(/\.bench\.ts$/, '');
  if (only && !only.has(name)) continue;
  process.stderr.write(`bench: ${name}...\n`);
  try {
    const mod = (await import(pathToFileURL(dir + file).href)) as { default: () => Promise<unknown> };
    out[name] = await mod.default();
  } catch (err) {
    failed = true;
    out[name] = { error: (err as Error).message };
    process.stderr.write(`bench: ${name} failed: ${(err as Error).stack}\n`);
  }
}
process.stdout.write(JSON.stringify(out, null, 2) + '\n');
process.exitCode = failed ? 1 : 0;
