/**
 * What the camera shows of the fight, for the test hook: the largest normalised device coordinate
 * (|x| and |y|, 1 at the picture's edge) of any body origin of either character in any frame of
 * the shown response, and the angle (degrees) between the camera's horizontal view direction and
 * the line from the attacker to the recipient (0 or 180: the two stand one behind the other);
 * and the extent of those points in the clear part of the view (0 to 1 across it: inside).
 */
import * as THREE from 'three';
import { BODY_STRIDE } from '../core/character/layout.ts';
import type { ClearRect } from './camera-rig.ts';
import type { Shown } from './shown.ts';

export interface ViewCheck {
  maxX: number;
  maxY: number;
  /** Points behind the camera (never expected). */
  behind: number;
  lineAngleDeg: number;
  /** Smallest and largest position of any point across the clear rectangle (u: left to right, v: top to bottom). */
  clear: { minU: number; maxU: number; minV: number; maxV: number };
}

export function viewCheck(camera: THREE.PerspectiveCamera, shown: Shown, size: { width: number; height: number }, clear: ClearRect): ViewCheck {
  camera.updateMatrixWorld();
  const p = new THREE.Vector3();
  const local = new THREE.Vector3();
  let maxX = 0, maxY = 0, behind = 0;
  const c = { minU: Infinity, maxU: -Infinity, minV: Infinity, maxV: -Infinity };
  for (const track of [shown.recipient, shown.attacker]) {
    for (let o = 0; o + 2 < track.length; o += BODY_STRIDE) {
      p.set(track[o]!, track[o + 1]!, track[o + 2]!);
      local.copy(p).applyMatrix4(camera.matrixWorldInverse);
      if (local.z > -camera.near) behind++;
      p.project(camera);
      maxX = Math.max(maxX, Math.abs(p.x));
      maxY = Math.max(maxY, Math.abs(p.y));
      const u = (((p.x + 1) / 2) * size.width - clear.left) / (clear.right - clear.left);
      const v = (((1 - p.y) / 2) * size.height - clear.top) / (clear.bottom - clear.top);
      c.minU = Math.min(c.minU, u); c.maxU = Math.max(c.maxU, u);
      c.minV = Math.min(c.minV, v); c.maxV = Math.max(c.maxV, v);
    }
  }
  const f = new THREE.Vector3();
  camera.getWorldDirection(f);
  const [lx, lz] = shown.view.line;
  const h = Math.hypot(f.x, f.z) || 1;
  const cos = (f.x * lx + f.z * lz) / h;
  return { maxX, maxY, behind, clear: c, lineAngleDeg: (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI };
}
