/**
 * The render worker: draws the page's three.js scene into the OffscreenCanvas it is given, so the
 * page's main thread never waits for the picture. Messages: protocol.ts.
 */
import type { FromRender, ToRender } from './protocol.ts';
import { RenderScene } from './render-scene.ts';

const scene = new RenderScene((m: FromRender) => postMessage(m));
addEventListener('message', (e: MessageEvent<ToRender>) => scene.handle(e.data));
addEventListener('error', (e) => postMessage({ type: 'error', message: `Burst.Render: ${e.message}` } satisfies FromRender));
