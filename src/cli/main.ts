/**
 * The `burst` command's dispatcher: `burst COMMAND [ARGS]`. Each command lives in commands/NAME.ts.
 */
import { readFileSync } from 'node:fs';
import type { Command } from './command.ts';
import { CliError } from './command.ts';

/** Commands, loaded lazily so that `burst --help` starts fast and one broken command spares the rest. */
const COMMANDS: Record<string, { summary: string }> = {
  import: { summary: 'convert BVH files into a Burst motion library' },
  library: { summary: 'list the clips of a motion library' },
  search: { summary: 'find where a moved, noisy window of a clip matches the library' },
  respond: { summary: 'compute the dynamic response to a strike' },
  bench: { summary: 'run the benchmarks and print JSON' },
};

async function loadCommand(name: string): Promise<Command> {
  const mod = (await import(`./commands/${name}.ts`)) as { default: Command };
  return mod.default;
}

function version(): string {
  const pkg = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')) as { version: string };
  return pkg.version;
}

function help(): string {
  const lines = [
    'burst: physically based hit reactions for motion-capture characters',
    '',
    'usage: burst COMMAND [ARGS]    (burst COMMAND --help for its flags)',
    '',
    'commands:',
    ...Object.entries(COMMANDS).map(([name, c]) => `  ${name.padEnd(10)} ${c.summary}`),
    '',
    'flags:',
    '  --help     show this help',
    '  --version  print the version',
  ];
  return lines.join('\n');
}

/**
 * An error message as printed: at most MESSAGE_LIMIT characters, so that no input echoed by any
 * command's message (a 100 KB clip name, a 10 MB argument) floods the terminal.
 */
const MESSAGE_LIMIT = 1000;
const capped = (m: string) => (m.length <= MESSAGE_LIMIT ? m : `${m.slice(0, MESSAGE_LIMIT)}... (${m.length} characters)`);

/** Runs the CLI; resolves to the process exit code. */
export async function main(argv: string[]): Promise<number> {
  const [first, ...rest] = argv;
  if (first === undefined || first === '--help' || first === '-h' || first === 'help') {
    console.log(help());
    return first === undefined ? 2 : 0;
  }
  if (first === '--version' || first === '-v') {
    console.log(version());
    return 0;
  }
  if (first.startsWith('-')) {
    console.error(`burst: unknown flag ${capped(first)}\n\n${help()}`);
    return 2;
  }
  const entry = COMMANDS[first];
  if (entry === undefined) {
    console.error(`burst: unknown command "${capped(first)}" (commands: ${Object.keys(COMMANDS).join(', ')})`);
    return 2;
  }
  let command: Command;
  try {
    command = await loadCommand(first);
  } catch (err) {
    console.error(`burst ${first}: this command is not available in this build (${(err as Error).message})`);
    return 2;
  }
  if (rest.includes('--help') || rest.includes('-h')) {
    console.log(command.usage);
    return 0;
  }
  try {
    return await command.run(rest);
  } catch (err) {
    if (err instanceof CliError) {
      console.error(`burst ${first}: ${capped(err.message)}\n\n${command.usage}`);
      return 2;
    }
    console.error(`burst ${first}: ${capped(String((err as Error)?.message ?? err))}`);
    return 1;
  }
}
