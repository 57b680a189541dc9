import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { Command } from '../command.ts';
import { parseArgs } from '../command.ts';

const usage = `usage: burst bench [--only AREA[,AREA]]

Runs the benchmarks in bench/ (the same as \`npm run bench\`) and prints one JSON object on
stdout, one key per area: physics, search, respond. Progress goes to stderr.`;

const command: Command = {
  name: 'bench',
  summary: 'run the benchmarks and print JSON',
  usage,
  async run(args) {
    const { flags } = parseArgs(args, { only: 'string' });
    const runner = fileURLToPath(new URL('../../../bench/run.ts', import.meta.url));
    if (!existsSync(runner)) {
      console.error('burst bench: the benchmarks (bench/) are in a clone of Burst\'s repository, not in the installed package; run `npm run bench` there');
      return 2;
    }
    const extra = typeof flags.only === 'string' ? ['--only', flags.only] : [];
    const r = spawnSync(process.execPath, ['--import', 'tsx', runner, ...extra], { stdio: 'inherit' });
    return r.status ?? 1;
  },
};

export default command;
