import { HUMANOID } from '../../core/character/humanoid.ts';
import type { MotionLibrary } from '../../core/motion/clip.ts';
import { mergeLibraries } from '../../core/motion/library-file.ts';
import { loadShippedLibrary, readLibraryDir } from '../../core/motion/node-library.ts';
import { createLocalResponder } from '../../core/response/local.ts';
import { summarizeResult } from '../../core/response/summary.ts';
import { writeResultBvh } from '../../core/response/export.ts';
import type { Command } from '../command.ts';
import { checkOutFile, CliError, numberFlag, parseArgs, shownArg, writeFileAtomic } from '../command.ts';

const usage = `usage: burst respond --attacker CLIP --recipient CLIP [--facing DEG] [--delay S]
                     [--friction MU] [--distance M] [--strength X] [--hold] [--library DIR [--only]]
                     [--attacker-time T] [--recipient-time T] [--json] [--out FILE.json|FILE.bvh]

Computes the dynamic response to a strike: the attacker plays CLIP, the recipient plays its
clip facing the attacker at DEG degrees (0 faces it, 180 back turned, 90 its left side); at the
first contact both are simulated, the search finds the clip to return to, the active response
starts after the reaction delay (seconds, 0 to 0.5; default 0.15), on ground friction MU
(default 0.5), and the final blend lands on the found clip.

  --distance M   root-to-root distance at the strike (default: where it lands on the trunk)
  --strength X   the blow's strength, 0.25 to 4: a factor on the striking limb's mass, the
                 attacker's clip played as captured (default 1)
  --hold         the recipient holds its clip's frame at --recipient-time (a standing recipient)
  --attacker-time T, --recipient-time T
                 where each clip starts, seconds into it (default 0)
  --library DIR  a library folder whose clips are added after the shipped library's (a clip name
                 in both is refused)
  --only         with --library: DIR's clips only, without the shipped library
  --json         print the result summary as JSON (scenario, match, transition, timings, quality)
  --out FILE     also write the result: .json (summary with both characters' frames) or .bvh (both characters)`;

const command: Command = {
  name: 'respond',
  summary: 'compute the dynamic response to a strike',
  usage,
  async run(args) {
    const { flags, positional } = parseArgs(args, {
      attacker: 'string', recipient: 'string', facing: 'string', delay: 'string', friction: 'string',
      distance: 'string', strength: 'string', library: 'string', json: 'boolean', out: 'string', hold: 'boolean',
      only: 'boolean', 'attacker-time': 'string', 'recipient-time': 'string',
    });
    if (positional.length) throw new CliError(`unexpected argument "${positional[0]}"`);
    if (typeof flags.attacker !== 'string') throw new CliError('--attacker CLIP is required');
    if (typeof flags.recipient !== 'string') throw new CliError('--recipient CLIP is required');
    const out = typeof flags.out === 'string' ? flags.out : undefined;
    if (out !== undefined && !/\.(json|bvh)$/i.test(out)) throw new CliError(`--out: expected a .json or .bvh file, got "${shownArg(out)}"`);
    // The target is checked before anything is computed (a bad path must not cost a response).
    if (out !== undefined) checkOutFile(out);
    // Numbers first: a bad flag is refused before the library and the physics load.
    const facingDeg = numberFlag(flags, 'facing', 0);
    const delay = numberFlag(flags, 'delay', 0.15);
    const friction = numberFlag(flags, 'friction', 0.5);
    const distance = flags.distance === undefined ? undefined : numberFlag(flags, 'distance', 0);
    const strength = numberFlag(flags, 'strength', 1);
    const attackerStart = numberFlag(flags, 'attacker-time', 0);
    const recipientStart = numberFlag(flags, 'recipient-time', 0);
    for (const [flag, v] of [['attacker-time', attackerStart], ['recipient-time', recipientStart]] as const) {
      if (v < 0) throw new CliError(`--${flag}: expected seconds into the clip, 0 or more, got ${shownArg(String(flags[flag]))}`);
    }
    if (flags.only === true && typeof flags.library !== 'string') throw new CliError('--only needs --library DIR');
    let library: MotionLibrary;
    if (typeof flags.library !== 'string') library = await loadShippedLibrary();
    else if (flags.only === true) library = readLibraryDir(flags.library);
    else library = mergeLibraries([await loadShippedLibrary(), readLibraryDir(flags.library)], ['the shipped library', flags.library]);
    const responder = createLocalResponder({ library, character: HUMANOID });
    try {
      const result = await responder.respond({
        attackerClip: flags.attacker,
        recipientClip: flags.recipient,
        facingDeg,
        delay,
        friction,
        distance,
        strength,
        attackerStart,
        recipientStart,
        recipientHold: flags.hold === true,
      });
      const summary = summarizeResult(result);
      if (out?.toLowerCase().endsWith('.json')) {
        writeFileAtomic(out, JSON.stringify({ ...summary, frames: framesOf(result) }, null, 1));
      } else if (out) {
        writeFileAtomic(out, writeResultBvh(result, HUMANOID));
      }
      if (flags.json) {
        console.log(JSON.stringify(summary, null, 2));
      } else if (!result.contact) {
        console.log(`no contact: the strike does not reach the recipient at ${summary.scenario.distance.toFixed(2)} m; the clips play through`);
      } else {
        const m = result.match!;
        const q = result.quality!;
        console.log(`impact at ${result.impactTime.toFixed(3)} s; returns to "${m.clip}" at ${m.clipTime.toFixed(2)} s after a ${m.handoverTime.toFixed(2)} s transition (distance ${m.distance.toFixed(3)})`);
        const f = (v: number | null | undefined, digits: number) => (v === null || v === undefined || !Number.isFinite(v) ? 'n/a' : v.toFixed(digits));
        console.log(`centre of mass moved [${q.comShift.map((v) => v.toFixed(3)).join(', ')}] m; fell: ${q.fell}; the controller acted for ${f(q.activeTime, 2)} s after the delay`);
        console.log(`seams: in ${f(q.spliceIn.poseDeg, 1)} deg, root ${f(q.spliceIn.rootVelocityJump, 2)} m/s, joints ${f(q.spliceIn.jointSpeedJump, 1)} rad/s; out ${f(q.spliceOut.poseDeg, 1)} deg, root ${f(q.spliceOut.rootVelocityJump, 2)} m/s, joints ${f(q.spliceOut.jointSpeedJump, 1)} rad/s`);
        console.log(`fastest in the transition: a joint at ${f(q.peakJointSpeed, 1)} rad/s, the root at ${f(q.peakRootSpeed, 2)} m/s; into the attacker ${f(q.characterPenetrationCm, 1)} cm, into the ground ${f(q.groundPenetrationCm, 1)} cm; foot skate ${f(q.footSkateCm, 1)} cm`);
        for (const h of result.laterHits) {
          console.log(`another hit at ${h.impactTime.toFixed(3)} s; returns to "${h.match.clip}" at ${h.match.clipTime.toFixed(2)} s after ${h.match.handoverTime.toFixed(2)} s`);
        }
        for (const w of result.warnings) console.log(`warning: ${w}`);
        console.log(`timings: ${Object.entries(result.timings).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(', ')}`);
      }
      return 0;
    } finally {
      responder.free();
    }
  },
};

function framesOf(r: Awaited<ReturnType<ReturnType<typeof createLocalResponder>['respond']>>) {
  return {
    fps: r.fps,
    count: r.frameCount,
    layout: 'POSE_STRIDE = 67 numbers a frame: root position (3), root rotation (x y z w), 15 joint rotations (x y z w)',
    recipient: Array.from(r.recipient.poses, (v) => +v.toFixed(6)),
    recipientSegment: Array.from(r.recipient.segment),
    attacker: Array.from(r.attacker.poses, (v) => +v.toFixed(6)),
  };
}

export default command;
