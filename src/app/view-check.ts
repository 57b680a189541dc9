/**
 * What the camera shows of the fight, for the test hook: the largest normalised device coordinate
 * (|x| and |y|, 1 at the picture's edge) of any body origin of either character in any frame of
 * the shown response, and the angle (degrees) between the camera's horizontal view direction and
 * the line from the attacker to the recipient (0 or 180: the two stand one behind the other).
 */
import * as THREE from 'three';
import { BODY_STRIDE } from '../core/character/layout.ts';
import type { Shown } from './shown.ts';

export interface ViewCheck {
  maxX: number;
  maxY: number;
  /** Points behind the camera (never expected). */
  behind: number;
  lineAngleDeg: number;
}

export function viewCheck(camera: THREE.PerspectiveCamera, shown: Shown): ViewCheck {
  camera.updateMatrixWorld();
  const p = new THREE.Vector3();
  const local = new THREE.Vector3();
  let maxX = 0, maxY = 0, behind = 0;
  for (const track of [shown.recipient, shown.attacker]) {
    for (let o = 0; o + 2 < track.length; o += BODY_STRIDE) {
      p.set(track[o]!, track[o + 1]!, track[o + 2]!);
      local.copy(p).applyMatrix4(camera.matrixWorldInverse);
      if (local.z > -camera.near) behind++;
      p.project(camera);
      maxX = Math.max(maxX, Math.abs(p.x));
      maxY = Math.max(maxY, Math.abs(p.y));
    }
  }
  const f = new THREE.Vector3();
  camera.getWorldDirection(f);
  const [lx, lz] = shown.view.line;
  const h = Math.hypot(f.x, f.z) || 1;
  const cos = (f.x * lx + f.z * lz) / h;
  return { maxX, maxY, behind, lineAngleDeg: (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI };
}
