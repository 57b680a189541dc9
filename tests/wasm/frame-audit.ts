/**
 * The frame audit of response results, for the grid tests: computed from result.recipient.poses and
 * result.attacker.poses alone (never from result.quality). It lives in bench/quality-audit.ts so
 * the quality benchmark, which must not import from tests/, runs the very same checks.
 */
export {
  assertBeforeMatches,
  auditGrid,
  auditResponse,
  beforeMatches,
  counterfactual,
  describeScenario,
  GRID_FACINGS,
  GRID_STRIKES,
  MAX_GROUND_LIFT,
  median,
  ruleFailures,
  RULES,
  strengthFailure,
  strikeGrid,
  variantDifferenceCm,
  variantsAlike,
  type FrameAudit,
} from '../../bench/quality-audit.ts';
