/**
 * Motion synthesiser: ASF + AMC text for named motions that each show one motif of the
 * thesis's chapter 3.4 on a CMU-like skeleton. Pure modules, no DOM.
 *
 * How a frame is made: each motion family (one file each) describes the body in its own body
 * frame (body.ts: heading removed, origin on the floor) at every time; the encoder
 * (encoder.ts: leg IK, root height, bone rotations → Euler angles) turns that into CMU
 * channels; smooth seeded noise (noise.ts) is added and the channels are written as AMC text on
 * the synthetic skeleton's ASF (skeleton.ts, synthesize.ts). The catalogue (catalogue.ts)
 * holds every motion's gallery text and the family that builds it.
 *
 * Ground truth by construction (docs/conventions.md §3): every step of the encoder commutes
 * with the body reflection W, so a motion built as "the right side does what the left did half
 * a period ago, mirrored" is exactly anti-phase, one built from even functions of time is
 * exactly palindromic, and so on. Only the added noise breaks them.
 */
// Public API: the catalogue, synthesis, a synthesised motion as a clip.
export { SYNTH_MOTIONS, SYNTH_MOTION_NAMES, synthMotion, type SynthMotionDefinition, type SynthMotionInfo, type SynthMotionName } from './catalogue';
export type { SynthExpected, SynthParams, SynthResult } from './types';
export { synthesize } from './synthesize';
export { clipFromSynth } from './clip';
export { eulerXYZ } from './encoder';

// Building blocks for motion families (a new motion imports these, exports a
// SynthMotionDefinition `as const satisfies SynthMotionDefinition` and adds it to the catalogue).
export * from './math';
export { FOOT, SHANK, STAND_HEIGHT, THIGH, UNITS_PER_METRE } from './skeleton';
export * from './body';
export { hipOffset } from './encoder';
export * from './gait';
export * from './plan';
export { walkingStyle } from './walking';
