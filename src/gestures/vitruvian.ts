/**
 * A 2D Vitruvian model of the upper body for flag semaphore (docs/gestures.md §7): a face the
 * Haar cascade finds, a neck, shoulders, a clothed torso and upper arms, and bare forearms as
 * prolate ellipses. Lengths are in head heights (the Vitruvian unit: shoulders two heads wide,
 * elbow to fingertip two heads, so that the arm span equals eight heads); the model is placed
 * in the image by its shoulder-line centre and a head height in pixels.
 */
import { Raster, type Rgb } from './paint';
import { leftArmCrosses, rightArmCrosses } from './semaphore';

export interface VitruvianModel {
  /** Half the distance between the shoulder joints. */
  shoulderHalfWidth: number;
  /** Shoulder joint to elbow. */
  upperArm: number;
  upperArmWidth: number;
  /** Elbow to fingertip: the forearm-and-hand ellipse's length. */
  forearm: number;
  forearmWidth: number;
  /**
   * How far the sleeve reaches, as a fraction of the upper arm: 1 ends at the elbow, less
   * leaves bare skin above it, more covers the start of the forearm.
   */
  sleeve: number;
  /** Where the elbow of an arm that crosses the body sits: across the midline and below the shoulder line. */
  crossElbow: readonly [number, number];
  torsoLength: number;
  waistHalfWidth: number;
  neckWidth: number;
  neckLength: number;
  /** Width and height of the head. */
  headWidth: number;
  headHeight: number;
  colours: {
    face: Rgb;
    forearm: Rgb;
    hair: Rgb;
    shirt: Rgb;
    sleeve: Rgb;
  };
}

/** The template model: Vitruvian proportions, one skin tone, a plain blue shirt. */
export const VITRUVIAN: VitruvianModel = {
  shoulderHalfWidth: 1,
  upperArm: 1.25,
  upperArmWidth: 0.36,
  forearm: 1.75,
  forearmWidth: 0.3,
  sleeve: 1,
  crossElbow: [0.3, -0.45],
  torsoLength: 2.7,
  waistHalfWidth: 0.8,
  neckWidth: 0.32,
  neckLength: 0.4,
  headWidth: 0.74,
  headHeight: 1,
  colours: {
    face: [222, 170, 135],
    forearm: [222, 170, 135],
    hair: [45, 32, 24],
    shirt: [40, 70, 140],
    sleeve: [40, 70, 140],
  },
};

/** Where the model stands in the image and how its arms point (degrees, docs/gestures.md §7). */
export interface VitruvianPlacement {
  /** Shoulder-line centre, pixels (rows down). */
  x: number;
  y: number;
  /** Head height in pixels. */
  head: number;
  /** The signaller's right arm (observer's left) and left arm, degrees counter-clockwise from the observer's right. */
  right: number;
  left: number;
  /**
   * Whether each arm reaches across the body; by default from the semaphore table's
   * directions (an arm pointing to the other side crosses).
   */
  rightCrosses?: boolean;
  leftCrosses?: boolean;
}

/** Labels of the ground-truth mask kept by a labelled raster. */
export const LABEL_FACE = 1;
export const LABEL_RIGHT_FOREARM = 2;
export const LABEL_LEFT_FOREARM = 3;
/** Other bare skin (neck, bare upper arm). */
export const LABEL_OTHER_SKIN = 4;

function shade(c: Rgb, k: number): Rgb {
  return [c[0] * k, c[1] * k, c[2] * k];
}

function bump(u: number, v: number, cu: number, cv: number, su: number, sv: number): number {
  const a = (u - cu) / su;
  const b = (v - cv) / sv;
  return Math.exp(-0.5 * (a * a + b * b));
}

/**
 * Brightness of the face at (u, v) in head half-widths and half-heights from its centre (v up):
 * darker towards the sides and under the chin, dark brows, sockets, eyes, the shadow under
 * the nose and the mouth, a light bridge and cheeks. Negative above the hairline (hair).
 */
function faceShading(u: number, v: number): number {
  if (v > 0.72 - 0.25 * u * u) return -1;
  const eyes = 0.12;
  let k = 1 - 0.3 * Math.abs(u) ** 3 - 0.25 * Math.max(0, -v - 0.55);
  k -= 0.6 * (bump(u, v, -0.4, eyes, 0.22, 0.13) + bump(u, v, 0.4, eyes, 0.22, 0.13));
  k -= 0.9 * (bump(u, v, -0.4, eyes, 0.12, 0.05) + bump(u, v, 0.4, eyes, 0.12, 0.05));
  k -= 0.8 * (bump(u, v, -0.42, eyes + 0.24, 0.22, 0.045) + bump(u, v, 0.42, eyes + 0.24, 0.22, 0.045));
  k += 0.12 * bump(u, v, 0, -0.1, 0.08, 0.25);
  k += 0.08 * (bump(u, v, -0.45, -0.25, 0.18, 0.15) + bump(u, v, 0.45, -0.25, 0.18, 0.15));
  k -= 0.4 * bump(u, v, 0, -0.42, 0.16, 0.05);
  k -= 0.55 * bump(u, v, 0, -0.63, 0.3, 0.045);
  k -= 0.2 * bump(u, v, 0, -0.75, 0.2, 0.05);
  return Math.max(0.08, k);
}

/** Paints the model over whatever the raster holds (the background). */
export function renderBody(raster: Raster, model: VitruvianModel, at: VitruvianPlacement): void {
  const h = at.head;
  // Model (heads, y up, origin at the shoulder-line centre) to pixels.
  const X = (x: number) => at.x + x * h;
  const Y = (y: number) => at.y - y * h;
  const col = model.colours;
  const sx = model.shoulderHalfWidth;

  // Torso and shoulders.
  raster.polygon([[X(-sx - 0.08), Y(0.05)], [X(sx + 0.08), Y(0.05)], [X(model.waistHalfWidth), Y(-model.torsoLength)], [X(-model.waistHalfWidth), Y(-model.torsoLength)]], col.shirt);
  raster.capsule(X(-sx), Y(0), X(sx), Y(0), model.upperArmWidth * 0.5 * h, col.shirt);

  // Neck, then a collar so that the neck meets the shirt.
  const nw = model.neckWidth / 2;
  raster.polygon([[X(-nw), Y(0.1)], [X(nw), Y(0.1)], [X(nw), Y(model.neckLength)], [X(-nw), Y(model.neckLength)]], shade(col.face, 0.88), LABEL_OTHER_SKIN);
  raster.polygon([[X(-nw - 0.12), Y(0.12)], [X(0), Y(-0.12)], [X(nw + 0.12), Y(0.12)], [X(nw + 0.2), Y(-0.02)], [X(-nw - 0.2), Y(-0.02)]], col.shirt);

  // Head: hair behind, then the face, shaded as a lit surface with the dark brows and eye
  // sockets over lighter cheeks and the light nose bridge that a frontal-face detector looks
  // for. Shading scales R, G and B alike, so hue and saturation stay the skin's.
  const hc = model.neckLength + model.headHeight * 0.45;
  const hw = (model.headWidth / 2) * h;
  const hh = (model.headHeight / 2) * h;
  const fx = X(0);
  const fy = Y(hc);
  raster.ellipse(fx, fy - 0.06 * hh, hw + 0.05 * h, hh + 0.05 * h, 0, col.hair);
  raster.ellipse(fx, fy - 0.05 * hh, hw, 0.95 * hh, 0, (x, y) => {
    const k = faceShading((x - fx) / hw, (fy - y) / hh);
    return k < 0 ? col.hair : shade(col.face, k);
  }, LABEL_FACE);

  // Arms: a crossing arm is drawn last, in front of the chest and the other arm.
  const rightCrosses = at.rightCrosses ?? rightArmCrosses(at.right);
  const leftCrosses = at.leftCrosses ?? leftArmCrosses(at.left);
  const arms = [
    { side: -1, angle: at.right, crosses: rightCrosses, label: LABEL_RIGHT_FOREARM },
    { side: 1, angle: at.left, crosses: leftCrosses, label: LABEL_LEFT_FOREARM },
  ].sort((a, b) => Number(a.crosses) - Number(b.crosses));
  for (const arm of arms) {
    const t = (arm.angle * Math.PI) / 180;
    const dx = Math.cos(t);
    const dy = Math.sin(t);
    const shoulder: [number, number] = [arm.side * sx, 0];
    const elbow: [number, number] = arm.crosses
      ? [-arm.side * model.crossElbow[0], model.crossElbow[1]]
      : [shoulder[0] + dx * model.upperArm, shoulder[1] + dy * model.upperArm];
    const fl = model.forearm;
    const wrist: [number, number] = [elbow[0] + dx * fl, elbow[1] + dy * fl];
    const fc: [number, number] = [(elbow[0] + wrist[0]) / 2, (elbow[1] + wrist[1]) / 2];
    const ur = model.upperArmWidth * 0.5 * h;
    // Sleeve end along shoulder → elbow (beyond the elbow it runs along the forearm).
    const sl = model.sleeve;
    const along = (k: number): [number, number] => [shoulder[0] + (elbow[0] - shoulder[0]) * k, shoulder[1] + (elbow[1] - shoulder[1]) * k];
    if (sl < 1) {
      const [s0x, s0y] = along(sl);
      raster.capsule(X(s0x), Y(s0y), X(elbow[0]), Y(elbow[1]), ur * 0.85, col.forearm, LABEL_OTHER_SKIN);
    }
    raster.ellipse(X(fc[0]), Y(fc[1]), (fl / 2) * h, (model.forearmWidth / 2) * h, -t, col.forearm, arm.label);
    const [sEx, sEy] = sl <= 1 ? along(sl) : [elbow[0] + dx * (sl - 1) * model.upperArm, elbow[1] + dy * (sl - 1) * model.upperArm];
    raster.capsule(X(shoulder[0]), Y(shoulder[1]), X(sl <= 1 ? sEx : elbow[0]), Y(sl <= 1 ? sEy : elbow[1]), ur, col.sleeve);
    if (sl > 1) raster.capsule(X(elbow[0]), Y(elbow[1]), X(sEx), Y(sEy), ur * 0.95, col.sleeve);
  }
}

/**
 * The image box a model's head occupies (pixels, rows down): what a face detector should
 * find, for tests and for sizing scenes.
 */
export function headBox(model: VitruvianModel, at: VitruvianPlacement): { x: number; y: number; width: number; height: number } {
  const hc = model.neckLength + model.headHeight * 0.45;
  const w = model.headWidth * at.head;
  const hgt = model.headHeight * at.head;
  return { x: at.x - w / 2, y: at.y - hc * at.head - hgt / 2, width: w, height: hgt };
}

/** Height above and below the shoulder line and half-width the model may reach, in heads. */
export function bodyExtent(model: VitruvianModel): { up: number; down: number; half: number } {
  const reach = model.upperArm + model.forearm;
  return {
    up: Math.max(reach, model.neckLength + model.headHeight) + 0.1,
    down: Math.max(reach, model.torsoLength) + 0.1,
    half: model.shoulderHalfWidth + reach + 0.1,
  };
}
