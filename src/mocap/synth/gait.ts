/**
 * Gait blocks: one foot through stance (heel strike or ball landing, flat, heel rise) and a
 * jerk-free swing, and a gait plan that puts a body and two feet on a cycle. Used by the
 * walking and limping families. Pure module.
 */
import type { Vec3 } from '../quat';
import { add, ease, scale, sub, wrap, TAU } from './math';
import { FOOT } from './skeleton';
import { ankleOnPivot, mirrorLeg, type BodyFrame, type LegPose } from './body';

/** Parameters of one foot in a gait cycle, left-foot convention. */
export interface GaitFoot {
  /** Phase of this foot's initial contact. */
  offset: number;
  /** Stance fraction of the cycle. */
  stance: number;
  /** Phase since contact at which the foot is flat. */
  flatAt: number;
  /** Phase since contact at which the heel rises. */
  heelOff: number;
  /** Foot pitch at contact, degrees: < 0 heel first (rolls on the heel), > 0 ball first. */
  contactPitch: number;
  /** Foot pitch at toe-off, degrees. */
  offPitch: number;
  /** Swing clearance, metres. */
  lift: number;
  /** Swing path goes back then forward by about this (marching), metres. */
  loop: number;
  /** x of the ball contact, metres. */
  width: number;
  /** Outward swing (circumduction), metres. */
  circum: number;
  /** z of the ball contact at mid-stance relative to the body, metres. */
  zMid: number;
  pole: Vec3;
  /** Scale of the slack a lifting foot gives the root (the motion's amplitude: no lift, no slack). */
  slackScale: number;
}

/** Stance part of a gait foot: ankle, pitch and toes at phase ψ since contact. */
export function gaitStance(p: GaitFoot, stride: number, psi: number): { ankle: Vec3; pitch: number; toes: number; onBall: boolean; slack: number } {
  const ball: Vec3 = [p.width, 0, p.zMid + stride * (p.stance / 2 - psi)];
  if (psi < p.flatAt && p.contactPitch !== 0) {
    const pitch = p.contactPitch * (1 - ease(psi / p.flatAt));
    if (p.contactPitch < 0) {
      const heel = add(sub(ball, FOOT.ball), FOOT.heel);
      return { ankle: ankleOnPivot(heel, FOOT.heel, pitch), pitch, toes: 0, onBall: false, slack: 0 };
    }
    return { ankle: ankleOnPivot(ball, FOOT.ball, pitch), pitch, toes: -pitch, onBall: false, slack: 0 };
  }
  if (psi < p.heelOff) return { ankle: sub(ball, FOOT.ball), pitch: 0, toes: 0, onBall: false, slack: 0 };
  // The heel rises ever faster until the toes leave: the swing takes over that speed.
  const u = (psi - p.heelOff) / (p.stance - p.heelOff);
  const pitch = p.offPitch * u * u;
  // Once the heel is up the leg no longer holds the body's height: its slack grows.
  return { ankle: ankleOnPivot(ball, FOOT.ball, pitch), pitch, toes: -pitch, onBall: p.offPitch > 0, slack: p.slackScale * TOE_OFF_SLACK * ease(u) };
}

/** Slack of a leg at toe-off (metres); it grows through the swing and returns to 0 at contact. */
export const TOE_OFF_SLACK = 0.08;

export function hermite(p0: number, m0: number, p1: number, m1: number, s: number): number {
  const s2 = s * s;
  const s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

/** s²(1 − s)^3.7 peaks at s = 2/5.7 (early swing); this scales its peak to 1. */
export const RISE_NORM = 1 / ((2 / 5.7) ** 2 * (3.7 / 5.7) ** 3.7);

/** One gait foot (left convention) at cycle phase φ. */
export function gaitLeg(p: GaitFoot, stride: number, phi: number): LegPose {
  const psi = wrap(phi - p.offset);
  if (psi < p.stance) {
    const st = gaitStance(p, stride, psi);
    return { ankle: st.ankle, pitch: st.pitch, yaw: 0, follow: 0, slack: st.slack, pivotBall: st.onBall, pole: p.pole, toes: st.toes };
  }
  // Swing: a Hermite curve leaving toe-off and arriving at the next contact with the stance
  // velocities, so the foot moves without jerks, plus clearance and optional loop/circumduction.
  const dPsi = 1e-4;
  const swing = 1 - p.stance;
  const a0 = gaitStance(p, stride, p.stance).ankle;
  const v0 = scale(sub(a0, gaitStance(p, stride, p.stance - dPsi).ankle), swing / dPsi);
  const a1 = gaitStance(p, stride, 0).ankle;
  const v1 = scale(sub(gaitStance(p, stride, dPsi).ankle, a1), swing / dPsi);
  const s = (psi - p.stance) / swing;
  const hump = Math.sin(Math.PI * s) ** 2;
  // The foot rises early in the swing (knee flexing) and comes down slowly to its contact.
  const rise = RISE_NORM * s * s * (1 - s) ** 3.7;
  const ankle: Vec3 = [
    hermite(a0[0], v0[0], a1[0], v1[0], s) + p.circum * hump,
    hermite(a0[1], v0[1], a1[1], v1[1], s) + p.lift * rise,
    hermite(a0[2], v0[2], a1[2], v1[2], s) - p.loop * Math.sin(TAU * s) * Math.sin(Math.PI * s),
  ];
  const pitchRate = (2 * p.offPitch / (p.stance - p.heelOff)) * swing;
  const pitch = s < 0.8 ? hermite(p.offPitch, pitchRate, p.contactPitch, 0, s / 0.8) : p.contactPitch;
  const toes = -p.offPitch * (1 - ease(s / 0.4));
  const slack = p.slackScale * (TOE_OFF_SLACK * (1 - s) ** 2 + 4 * (s * (1 - s)) ** 2);
  return { ankle, pitch, yaw: 0, follow: 0, slack, pivotBall: false, pole: p.pole, toes };
}

export interface GaitStyle {
  left: GaitFoot;
  right: GaitFoot; // left convention; mirrored onto the right foot
  /** Metres per cycle. */
  stride: number;
  body(phi: number): Pick<BodyFrame, 'root' | 'pelvis' | 'spine' | 'armL' | 'armR'>;
}

export function gaitPlan(style: GaitStyle, P: number, forward: boolean): (t: number) => BodyFrame {
  const v = forward ? style.stride / P : 0;
  return (t) => {
    const phi = t / P;
    return {
      originX: 0, originZ: v * t, heading: 0,
      ...style.body(phi),
      legL: gaitLeg(style.left, style.stride, phi),
      legR: mirrorLeg(gaitLeg(style.right, style.stride, phi)),
    };
  };
}

