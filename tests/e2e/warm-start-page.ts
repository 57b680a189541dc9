/**
 * The start of the warm-start page's script (main.js for lib-page.ts buildLibPage), shared by the
 * browser test (tests/e2e/ready.e2e.test.ts) and the bench (bench/ready.bench.ts): the packaged
 * library's responder, ready(), then the same scene twice. It leaves in scope `library`,
 * `responder`, the scene `s`, the two results `a` and `b`, and the times `readyMs`, `firstMs` and
 * `secondMs` (ms); the caller's script goes on from there.
 */
export const WARM_START_SCRIPT = `import { createResponder, POSE_STRIDE, VEL_STRIDE } from 'burst';
import { fetchShippedLibrary } from 'burst/shipped-library';
const library = await fetchShippedLibrary();
const responder = createResponder({ library });
const s = { attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 20 };
const t0 = performance.now();
await responder.ready();
const t1 = performance.now();
const a = await responder.respond(s);
const t2 = performance.now();
const b = await responder.respond(s);
const t3 = performance.now();
const readyMs = t1 - t0, firstMs = t2 - t1, secondMs = t3 - t2;
`;
