/**
 * Messages between the page and the physics worker (physics.worker.ts). Every request carries an
 * id; every reply answers one id, with the result or an error message.
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { PassRecord, PassSpec } from '../core/response/passes.ts';

export type PhysicsRequest =
  | { type: 'init'; id: number; character: CharacterDefinition }
  | { type: 'run'; id: number; spec: PassSpec };

export type PhysicsReply =
  | { type: 'ready'; id: number }
  | { type: 'ran'; id: number; record: PassRecord }
  | { type: 'error'; id: number; message: string };
