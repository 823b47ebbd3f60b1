/**
 * The body-frame description of one frame, which every motion family writes and the encoder
 * reads: heading removed, origin on the floor; root position and pelvis angles, spine angles,
 * per arm the upper-arm direction, where the forearm bends and the elbow angle, per leg an
 * ankle target, the foot's pitch and where the knee points. The body reflection W and blends
 * on descriptions, and the standing blocks the motions start from. Pure module.
 */
import { qaxis, qmul, qrotate, type Vec3 } from '../quat';
import { DEG } from '../../lib/constants';
import { lerp, lerp3, mirrorV, rotX, sub, unit } from './math';
import { FOOT, STAND_HEIGHT } from './skeleton';

/** One arm, body frame. */
export interface ArmPose {
  /** Upper-arm direction. */
  u: Vec3;
  /** Direction the forearm bends toward (sets the humerus twist). */
  bend: Vec3;
  /** Elbow flexion, degrees (radius rx). */
  elbow: number;
  /** Clavicle ry, rz (degrees). */
  clav: [number, number];
  wrist: number;
  hand: [number, number];
  fingers: number;
  thumb: [number, number];
}

/** One leg, body frame (metres, y above the floor). */
export interface LegPose {
  ankle: Vec3;
  /** Foot pitch about x, degrees, + = toes down (used when follow = 0). */
  pitch: number;
  /** Foot rotation about +y, degrees. */
  yaw: number;
  /** 0: foot oriented by pitch/yaw in the body frame; 1: foot at rest on the shank. */
  follow: number;
  /**
   * The root is kept low enough for this leg to reach its ankle target within `slack` metres:
   * 0 for a planted foot, growing smoothly when it lifts, Infinity for a free leg. Smooth slack
   * keeps the root from jumping when a foot lands.
   */
  slack: number;
  /**
   * The foot pivots on the ball (heel rising): the encoder may pitch it further, keeping the
   * ball where it is, until the leg reaches it. That is what a trailing foot does at push-off.
   */
  pivotBall: boolean;
  /** Where the knee points. */
  pole: Vec3;
  toes: number;
}

export interface BodyFrame {
  originX: number;
  originZ: number;
  /** Heading about +y, radians. */
  heading: number;
  /** Root position in the body frame: x, height, z (metres). y is the wanted height; the encoder may lower it. */
  root: Vec3;
  /** Pelvis Euler angles (degrees, XYZ) in the body frame. */
  pelvis: Vec3;
  /** lowerback, upperback, thorax, lowerneck, upperneck, head (degrees, XYZ). */
  spine: Vec3[];
  armL: ArmPose;
  armR: ArmPose;
  legL: LegPose;
  legR: LegPose;
}

export const mirrorE = (e: Vec3): Vec3 => [e[0], -e[1], -e[2]];

export function mirrorArm(a: ArmPose): ArmPose {
  return {
    u: mirrorV(a.u), bend: mirrorV(a.bend), elbow: a.elbow, clav: [-a.clav[0], -a.clav[1]],
    wrist: -a.wrist, hand: [a.hand[0], -a.hand[1]], fingers: a.fingers, thumb: [a.thumb[0], -a.thumb[1]],
  };
}

export function mirrorLeg(l: LegPose): LegPose {
  return { ...l, ankle: mirrorV(l.ankle), yaw: -l.yaw, pole: mirrorV(l.pole) };
}

/** The body reflection W on a frame description (heading and origin stay). */
export function mirrorFrame(f: BodyFrame): BodyFrame {
  return {
    ...f,
    root: mirrorV(f.root),
    pelvis: mirrorE(f.pelvis),
    spine: f.spine.map(mirrorE),
    armL: mirrorArm(f.armR), armR: mirrorArm(f.armL),
    legL: mirrorLeg(f.legR), legR: mirrorLeg(f.legL),
  };
}

export function blendArm(a: ArmPose, b: ArmPose, s: number): ArmPose {
  return {
    u: unit(lerp3(a.u, b.u, s)), bend: unit(lerp3(a.bend, b.bend, s)), elbow: lerp(a.elbow, b.elbow, s),
    clav: [lerp(a.clav[0], b.clav[0], s), lerp(a.clav[1], b.clav[1], s)], wrist: lerp(a.wrist, b.wrist, s),
    hand: [lerp(a.hand[0], b.hand[0], s), lerp(a.hand[1], b.hand[1], s)], fingers: lerp(a.fingers, b.fingers, s),
    thumb: [lerp(a.thumb[0], b.thumb[0], s), lerp(a.thumb[1], b.thumb[1], s)],
  };
}

export function blendLeg(a: LegPose, b: LegPose, s: number): LegPose {
  return {
    ankle: lerp3(a.ankle, b.ankle, s), pitch: lerp(a.pitch, b.pitch, s), yaw: lerp(a.yaw, b.yaw, s),
    follow: lerp(a.follow, b.follow, s), slack: Math.min(a.slack, b.slack), pivotBall: a.pivotBall && b.pivotBall,
    pole: unit(lerp3(a.pole, b.pole, s)),
    toes: lerp(a.toes, b.toes, s),
  };
}

/** Linear blend of two descriptions; blend(a, b, s) = blend(b, a, 1 − s), so it commutes with W. */
export function blendFrames(a: BodyFrame, b: BodyFrame, s: number): BodyFrame {
  return {
    originX: lerp(a.originX, b.originX, s), originZ: lerp(a.originZ, b.originZ, s), heading: lerp(a.heading, b.heading, s),
    root: lerp3(a.root, b.root, s), pelvis: lerp3(a.pelvis, b.pelvis, s),
    spine: a.spine.map((e, k) => lerp3(e, b.spine[k]!, s)),
    armL: blendArm(a.armL, b.armL, s), armR: blendArm(a.armR, b.armR, s),
    legL: blendLeg(a.legL, b.legL, s), legR: blendLeg(a.legR, b.legR, s),
  };
}

export const RELAXED_HAND = { wrist: 0, hand: [-6, 0] as [number, number], fingers: 12, thumb: [8, 0] as [number, number] };

/** Left arm hanging, swung forward by `swing` degrees about the shoulder's x axis. */
export function hangingArm(swing: number, abduct: number, elbow: number): ArmPose {
  const down: Vec3 = [Math.sin(abduct * DEG), -Math.cos(abduct * DEG), 0];
  return {
    u: rotX(down, -swing), bend: rotX(unit([-0.25, 0, 1]), -swing), elbow,
    clav: [0, 0], ...RELAXED_HAND,
  };
}

/** Ankle when the left foot, pitched by `pitch`, pivots on floor contact `contact` (foot vector `local`). */
export function ankleOnPivot(contact: Vec3, local: Vec3, pitch: number, yaw = 0): Vec3 {
  return sub(contact, qrotate(qmul(qaxis(1, yaw * DEG), qaxis(0, pitch * DEG)), local));
}

/** Left leg standing flat with the ball of the foot at floor point (x, z). */
export function plantedLeg(x: number, z: number, pole: Vec3 = [0.1, 0, 1], yaw = 0): LegPose {
  return { ankle: ankleOnPivot([x, 0, z], FOOT.ball, 0, yaw), pitch: 0, yaw, follow: 0, slack: 0, pivotBall: false, pole: unit(pole), toes: 0 };
}

/** The neutral standing frame (symmetric), body frame at the origin. */
export function standingFrame(): BodyFrame {
  const arm = hangingArm(3, 7, 12);
  const leg = plantedLeg(0.1, 0.17);
  return {
    originX: 0, originZ: 0, heading: 0,
    root: [0, STAND_HEIGHT + 0.01, 0], pelvis: [2, 0, 0],
    spine: [[3, 0, 0], [1, 0, 0], [0, 0, 0], [-5, 0, 0], [3, 0, 0], [3, 0, 0]],
    armL: arm, armR: mirrorArm(arm), legL: leg, legR: mirrorLeg(leg),
  };
}
