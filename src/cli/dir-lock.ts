/**
 * A lock on a library directory for `burst import`: DIR/.burst-import.lock, created exclusively
 * and holding the owner's process id, taken around the clip-name check and the write so that two
 * imports into one folder cannot both pass the check and write duplicate clip names. A lock whose
 * process is gone (a crashed import) is taken over.
 */
import { closeSync, openSync, readFileSync, rmSync, writeSync } from 'node:fs';
import { join } from 'node:path';

export const LOCK_FILE = '.burst-import.lock';

const alive = (pid: number): boolean => {
  try {
    process.kill(pid, 0);
    return true;
  } catch (e) {
    return (e as NodeJS.ErrnoException).code === 'EPERM';
  }
};

const sleep = (ms: number) => Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, ms);

/**
 * Runs `fn` holding DIR's lock (DIR must exist), waiting up to `waitMs` milliseconds for another
 * live holder to finish. Throws `DIR/.burst-import.lock: ...` naming the holder when it does not.
 */
export function withDirLock<T>(dir: string, fn: () => T, waitMs = 5000): T {
  const path = join(dir, LOCK_FILE);
  const until = Date.now() + waitMs;
  for (;;) {
    let fd: number;
    try {
      fd = openSync(path, 'wx');
    } catch (e) {
      if ((e as NodeJS.ErrnoException).code !== 'EEXIST') throw new Error(`${path}: cannot create the import lock (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
      let pid = NaN;
      try {
        pid = Number.parseInt(readFileSync(path, 'utf8'), 10);
      } catch {
        // removed meanwhile: try again
      }
      if (Number.isInteger(pid) && pid > 0 && !alive(pid)) {
        rmSync(path, { force: true }); // its import is gone
        continue;
      }
      if (Date.now() >= until) {
        throw new Error(`${path}: another import (process ${Number.isInteger(pid) ? pid : 'unknown'}) is writing into ${dir}; try again when it ends, or remove the lock if no import is running`);
      }
      sleep(50);
      continue;
    }
    try {
      writeSync(fd, String(process.pid));
    } finally {
      closeSync(fd);
    }
    try {
      return fn();
    } finally {
      rmSync(path, { force: true });
    }
  }
}
