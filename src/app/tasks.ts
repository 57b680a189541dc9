/**
 * Splitting main-thread work into separate tasks, so that no one task grows long (the page keeps
 * every task on its main thread short, even on a loaded machine where each one takes longer).
 * A MessageChannel message is a fresh task with no timer clamping.
 */
const channel = typeof MessageChannel === 'function' ? new MessageChannel() : null;
const queue: (() => void)[] = [];
if (channel) {
  channel.port1.onmessage = () => {
    const step = queue.shift();
    step?.();
  };
}

/** Runs `step` in a task of its own, after the current one (and after steps queued before it). */
export function nextTask(step: () => void): void {
  if (!channel) {
    setTimeout(step, 0);
    return;
  }
  queue.push(step);
  channel.port2.postMessage(0);
}

/** Runs each step in a task of its own, in order. */
export function inTasks(steps: (() => void)[]): void {
  for (const s of steps) nextTask(s);
}
