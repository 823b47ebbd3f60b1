/**
 * The catalogue: every synthetic motion with its gallery text (title, the motif of thesis
 * §3.4 / §3.5 it shows, how to read its Z/Z* picture) and the family that builds it. A new
 * motion registers with one entry here (a SynthMotionDefinition written in its own file, or
 * inline); its name joins SynthMotionName. Pure module.
 */
import type { SynthPlan, SynthPlanParams } from './plan';
import { still } from './still';
import { jumpingJacks } from './jumpingJacks';
import { walking, walkingInPlace } from './walking';
import { joggingInPlace } from './joggingInPlace';
import { limping } from './limping';
import { sideKicks } from './sideKicks';
import { butterfly } from './butterfly';
import { armWave } from './armWave';
import { walkingTurns } from './walkingTurns';

/** A motion of the catalogue: its gallery text and the plan that builds it. */
export interface SynthMotionDefinition {
  name: string;
  title: string;
  /** The motif of thesis §3.4 / §3.5 it shows, in the thesis's terms. */
  motif: string;
  /** How to read its Z/Z* picture (docs/conventions.md §5), one sentence for the gallery. */
  reading: string;
  /** What `period` means for this motion, and the defaults. */
  periodMeaning: string;
  defaultPeriod: number;
  defaultDuration: number;
  /** Builds the motion from its checked parameters (may throw when they cannot make it). */
  plan(params: SynthPlanParams): SynthPlan;
}

const CATALOGUE = [
  {
    name: 'still', title: 'Standing still', motif: 'stillness (symmetric path)',
    reading: 'A wide white band along the identity axis: the pose hardly changes (stillness) and is its own mirror image (symmetric), so Z and Z* are both near 1 far from the axis.',
    periodMeaning: 'breathing period', defaultPeriod: 4, defaultDuration: 4, plan: still,
  },
  {
    name: 'jumping-jacks', title: 'Jumping jacks', motif: 'symmetric palindromic motion',
    reading: 'White identity axis (every pose symmetric) crossed by a grey cross-hatch: lines parallel to the axis one period apart (a cycle) and lines perpendicular to it at the top and bottom of each jack (turning points: the path is retraced).',
    periodMeaning: 'one jack (out and back)', defaultPeriod: 1, defaultDuration: 6, plan: jumpingJacks,
  },
  {
    name: 'walking', title: 'Walking', motif: 'anti-phase motion',
    reading: 'Red identity axis (asymmetric poses) with red stripes parallel to it one gait period apart and cyan stripes halfway between: each step is the mirror image of the one before (anti-phase).',
    periodMeaning: 'gait cycle (two steps)', defaultPeriod: 1.1, defaultDuration: 6, plan: walking,
  },
  {
    name: 'walking-in-place', title: 'Walking in place (marching)', motif: 'anti-phase motion',
    reading: 'As for walking: red axis, red stripes one period apart, cyan stripes at half the period; each foot loops back, up and forward, so no lines run across the axis.',
    periodMeaning: 'cycle (two steps)', defaultPeriod: 1.1, defaultDuration: 6, plan: walkingInPlace,
  },
  {
    name: 'jogging-in-place', title: 'Jogging in place', motif: 'anti-palindromic motion',
    reading: 'Two cross-hatches half a period out of phase: red lines across the axis at each knee lift (palindromes) and cyan ones at each change of legs (the mirrored path reversed), which cross the axis in white patches where both feet are down (symmetric pose).',
    periodMeaning: 'cycle (two steps)', defaultPeriod: 0.7, defaultDuration: 6, plan: joggingInPlace,
  },
  {
    name: 'limping', title: 'Limping', motif: 'asymmetric motion cycle',
    reading: 'Red identity axis and red stripes parallel to it one period apart, but no cyan stripes: the cycle repeats but is never its own mirror image (asymmetric cycle).',
    periodMeaning: 'gait cycle', defaultPeriod: 1.3, defaultDuration: 6, plan: limping,
  },
  {
    name: 'side-kicks', title: 'Side kicks, turn, side kicks', motif: 'path repetition and reflected path repetition joined by anti-palindromic motion',
    reading: 'Red stripes where the left-leg kicks repeat, again where the right-leg kicks repeat, cyan between the two blocks (the right kicks are the left ones mirrored) and a short cyan line across the axis at the jump turn (an anti-palindrome through a symmetric pose).',
    periodMeaning: 'one kick', defaultPeriod: 1.4, defaultDuration: 11, plan: sideKicks,
  },
  {
    name: 'butterfly', title: 'Butterfly arms', motif: 'symmetric motion cycle',
    reading: 'White identity axis (symmetric poses) with grey lines parallel to it one stroke apart and none across it: a symmetric cycle that never retraces its path.',
    periodMeaning: 'one stroke', defaultPeriod: 1.5, defaultDuration: 6, plan: butterfly,
  },
  {
    name: 'arm-wave', title: 'Waving one arm', motif: 'asymmetric palindromic motion',
    reading: 'Red identity axis (one arm raised: asymmetric) with red lines perpendicular to it at every turning point of the wave (the hand retraces its path: a palindrome), and the whole clip mirrored in time about its middle.',
    periodMeaning: 'one wave (out and back)', defaultPeriod: 0.8, defaultDuration: 5, plan: armWave,
  },
  {
    name: 'walking-turns', title: 'Walking with turns', motif: 'anti-phase motion',
    reading: 'The picture of walking (red axis, red stripes one gait period apart, cyan stripes halfway between): turning changes only the heading, which the body state leaves out, so every step is still the mirror image of the one before; the turns show in the root track, not in the plot.',
    periodMeaning: 'gait cycle (two steps)', defaultPeriod: 1.1, defaultDuration: 16, plan: walkingTurns,
  },
] as const satisfies readonly SynthMotionDefinition[];

export type SynthMotionName = (typeof CATALOGUE)[number]['name'];

/** A motion's gallery text (what the page and the tests read; no code). */
export interface SynthMotionInfo extends Omit<SynthMotionDefinition, 'name' | 'plan'> {
  name: SynthMotionName;
}

/** Every motion's gallery text, in gallery order. */
export const SYNTH_MOTIONS: readonly SynthMotionInfo[] = CATALOGUE.map((m) => ({
  name: m.name, title: m.title, motif: m.motif, reading: m.reading,
  periodMeaning: m.periodMeaning, defaultPeriod: m.defaultPeriod, defaultDuration: m.defaultDuration,
}));

export const SYNTH_MOTION_NAMES: readonly SynthMotionName[] = SYNTH_MOTIONS.map((m) => m.name);

/** The definition of a motion by name, or undefined. */
export function synthMotion(name: string): (typeof CATALOGUE)[number] | undefined {
  return CATALOGUE.find((m) => m.name === name);
}
