/**
 * Moment particles and the label-invariant pose state Ψ of two forearms relative to the face
 * (docs/gestures.md §4–§6). Pure functions on numbers: no opencv, no DOM. Coordinates are the
 * image's with y pointing up (the caller flips the pixel rows), in pixels.
 */

/** Raw sums of one blob, as accumulated over its pixels (mass ρ = 1 per pixel). */
export interface BlobSums {
  /** Σρ: the area for a binary blob. */
  m00: number;
  /** Σρx, Σρy. */
  m10: number;
  m01: number;
  /** Σρx², Σρxy, Σρy². */
  m20: number;
  m11: number;
  m02: number;
}

/** One particle: mass, centroid and the second moments with what follows from them. */
export interface BlobMoments {
  m00: number;
  /** Centroid r = (x, y), y up. */
  cx: number;
  cy: number;
  /** Normalised central moments a = μ20/m00, b = μ11/m00, c = μ02/m00. */
  mu20: number;
  mu11: number;
  mu02: number;
  /** Orientation of the major axis, ½ atan2(2b, a − c), in (−π/2, π/2]. */
  theta: number;
  /** Eigenvalues of the covariance, λ₊ ≥ λ₋ ≥ 0. */
  lambdaPlus: number;
  lambdaMinus: number;
  /** Traceless part c⃗ = ((a − c)/2, b) = (Δλ/2)(cos 2θ, sin 2θ). */
  cx2: number;
  cy2: number;
}

type Vec2 = readonly [number, number];
type Vec3 = readonly [number, number, number];

/**
 * Sums whose coordinates were measured from an offset origin (ox, oy) moved to the true
 * origin: accumulating near the blob keeps the sums small and exact in doubles.
 */
export function shiftSums(s: BlobSums, ox: number, oy: number): BlobSums {
  return {
    m00: s.m00,
    m10: s.m10 + ox * s.m00,
    m01: s.m01 + oy * s.m00,
    m20: s.m20 + 2 * ox * s.m10 + ox * ox * s.m00,
    m11: s.m11 + ox * s.m01 + oy * s.m10 + ox * oy * s.m00,
    m02: s.m02 + 2 * oy * s.m01 + oy * oy * s.m00,
  };
}

/** Centroid, normalised central moments, θ, λ± and c⃗ of a blob (m00 > 0). */
export function blobMoments(s: BlobSums): BlobMoments {
  if (!(s.m00 > 0)) throw new RangeError(`particles: a blob needs a positive mass, got ${s.m00}`);
  const cx = s.m10 / s.m00;
  const cy = s.m01 / s.m00;
  const a = Math.max(0, s.m20 / s.m00 - cx * cx);
  const b = s.m11 / s.m00 - cx * cy;
  const c = Math.max(0, s.m02 / s.m00 - cy * cy);
  return momentsFromCovariance(s.m00, cx, cy, a, b, c);
}

/** The particle of a mass with centroid (cx, cy) and normalised covariance [[a, b], [b, c]]. */
export function momentsFromCovariance(m00: number, cx: number, cy: number, a: number, b: number, c: number): BlobMoments {
  const half = 0.5 * Math.sqrt(4 * b * b + (a - c) * (a - c));
  return {
    m00,
    cx,
    cy,
    mu20: a,
    mu11: b,
    mu02: c,
    theta: 0.5 * Math.atan2(2 * b, a - c),
    lambdaPlus: (a + c) / 2 + half,
    lambdaMinus: Math.max(0, (a + c) / 2 - half),
    cx2: (a - c) / 2,
    cy2: b,
  };
}

/**
 * The normalisation lengths of docs/gestures.md §5, all proportional to the face's size so that
 * the state does not change with the distance to the camera.
 */
export interface GestureScales {
  /** Upper bound of |c⃗| (pixels²). */
  cMax: number;
  /** Upper bound of |α⃗| (pixels). */
  alphaMax: number;
  /** Upper bound of |η⃗| (pixels). */
  etaMax: number;
}

/**
 * Scales per unit of face-box width, measured on the Vitruvian model (docs/gestures.md §5):
 * c_max is 0.6 of a model forearm's |c⃗|, so a longer or shorter forearm saturates rather than
 * changing the state; α_max and η_max just exceed the largest |α⃗| and |η⃗| of the alphabet.
 */
export const SCALES_PER_FACE = { cMax: 0.068, alphaMax: 4.05, etaMax: 3.9 } as const;

export function scalesFromFace(faceWidth: number): GestureScales {
  if (!(faceWidth > 0)) throw new RangeError(`particles: the face width must be positive, got ${faceWidth}`);
  return {
    cMax: SCALES_PER_FACE.cMax * faceWidth * faceWidth,
    alphaMax: SCALES_PER_FACE.alphaMax * faceWidth,
    etaMax: SCALES_PER_FACE.etaMax * faceWidth,
  };
}

/**
 * A plane vector lifted onto the unit sphere: (sqrt(1 − s²), v⃗/max) with s = |v⃗|/max clamped
 * to 1 (a longer v⃗ keeps its direction). Used for ζ̂ (v⃗ = c⃗) and û (v⃗ = η⃗).
 */
export function liftToSphere(vx: number, vy: number, max: number): Vec3 {
  const n = Math.hypot(vx, vy) / max;
  const k = n > 1 ? 1 / (n * max) : 1 / max;
  const s = Math.min(1, n);
  return [Math.sqrt(1 - s * s), vx * k, vy * k];
}

/** The raw in-plane features of a two-arm pose: what the mirror acts on (docs/gestures.md §6). */
export interface ParticleFeatures {
  /** c⃗ of each blob (pixels²). */
  c1: Vec2;
  c2: Vec2;
  /** α⃗ = (r₁ − r₂)/2 (pixels). */
  alpha: Vec2;
  /** η⃗ = (r₁ + r₂)/2 − r_face (pixels). */
  eta: Vec2;
}

/** The features of two blobs and the face centre (x, y up). */
export function particleFeatures(b1: BlobMoments, b2: BlobMoments, faceX: number, faceY: number): ParticleFeatures {
  return {
    c1: [b1.cx2, b1.cy2],
    c2: [b2.cx2, b2.cy2],
    alpha: [(b1.cx - b2.cx) / 2, (b1.cy - b2.cy) / 2],
    eta: [(b1.cx + b2.cx) / 2 - faceX, (b1.cy + b2.cy) / 2 - faceY],
  };
}

/** Mirror x → −x: every x component of the raw features negated (μ11, hence c⃗'s y, flips). */
export function mirrorFeatures(f: ParticleFeatures): ParticleFeatures {
  return {
    c1: [f.c1[0], -f.c1[1]],
    c2: [f.c2[0], -f.c2[1]],
    alpha: [-f.alpha[0], f.alpha[1]],
    eta: [-f.eta[0], f.eta[1]],
  };
}

/** The same features with the blob labels exchanged. */
export function swapBlobLabels(f: ParticleFeatures): ParticleFeatures {
  return { c1: f.c2, c2: f.c1, alpha: [-f.alpha[0], -f.alpha[1]], eta: f.eta };
}

/** Length of Ψ: û (3), ν̃ (3), ζ₊ (3), T (3 × 2). */
export const GESTURE_STATE_LENGTH = 15;

/**
 * Ψ = [û, ν̃, ζ₊, T] (docs/gestures.md §6). ν̃ = (cos β, sin β cos 2φ, sin β sin 2φ) uses the
 * doubled angle of α⃗, computed from its components ((x² − y²)/|α⃗|, 2xy/|α⃗|) so that α⃗ → −α⃗
 * gives bit-identical numbers; T = (ζ̂₁ − ζ̂₂) ⊗ a⃗, row-major (three rows of (a_x, a_y)).
 */
export function gestureState(f: ParticleFeatures, scales: GestureScales, out = new Float64Array(GESTURE_STATE_LENGTH)): Float64Array {
  const u = liftToSphere(f.eta[0], f.eta[1], scales.etaMax);
  const z1 = liftToSphere(f.c1[0], f.c1[1], scales.cMax);
  const z2 = liftToSphere(f.c2[0], f.c2[1], scales.cMax);
  // a⃗ = α⃗/α_max, clamped to the unit disc; |a⃗| = sin β.
  let ax = f.alpha[0] / scales.alphaMax;
  let ay = f.alpha[1] / scales.alphaMax;
  const sinBeta2 = ax * ax + ay * ay;
  if (sinBeta2 > 1) {
    const k = 1 / Math.sqrt(sinBeta2);
    ax *= k;
    ay *= k;
  }
  const s2 = Math.min(1, sinBeta2);
  const sinBeta = Math.sqrt(s2);
  out[0] = u[0];
  out[1] = u[1];
  out[2] = u[2];
  out[3] = Math.sqrt(1 - s2);
  // sin β cos 2φ = (a_x² − a_y²)/|a⃗|, sin β sin 2φ = 2 a_x a_y/|a⃗|.
  out[4] = sinBeta > 0 ? (ax * ax - ay * ay) / sinBeta : 0;
  out[5] = sinBeta > 0 ? (2 * ax * ay) / sinBeta : 0;
  for (let i = 0; i < 3; i++) {
    out[6 + i] = z1[i]! + z2[i]!;
    const d = z1[i]! - z2[i]!;
    out[9 + 2 * i] = d * ax;
    out[10 + 2 * i] = d * ay;
  }
  return out;
}

/**
 * Signs by which the mirror acts on Ψ's components: û's x, ν̃'s sin 2φ, ζ₊'s c_y; in T, the
 * rows of ζ̂₋ (ζ₀, c_x, c_y → +, +, −) times the columns of a⃗ (a_x, a_y → −, +).
 */
const MIRROR_SIGNS = [1, -1, 1, 1, 1, -1, 1, 1, -1, -1, 1, -1, 1, 1, -1] as const;

/** Ψ* of a state: the state of the mirrored features, without recomputing them. */
export function mirrorGestureState(psi: ArrayLike<number>, out = new Float64Array(GESTURE_STATE_LENGTH)): Float64Array {
  for (let i = 0; i < GESTURE_STATE_LENGTH; i++) out[i] = psi[i]! * MIRROR_SIGNS[i]!;
  return out;
}

/** Z_AB = Ψ_A·Ψ_B / (|Ψ_A| |Ψ_B|), in [−1, 1]; 0 when either state is zero. */
export function gestureSimilarity(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let ab = 0;
  let aa = 0;
  let bb = 0;
  for (let i = 0; i < GESTURE_STATE_LENGTH; i++) {
    ab += a[i]! * b[i]!;
    aa += a[i]! * a[i]!;
    bb += b[i]! * b[i]!;
  }
  return aa > 0 && bb > 0 ? ab / Math.sqrt(aa * bb) : 0;
}

/** Z*_AB = cos(Ψ_A, Ψ_B*). */
export function gestureAntiSimilarity(a: ArrayLike<number>, b: ArrayLike<number>): number {
  return gestureSimilarity(a, mirrorGestureState(b));
}

/**
 * The ellipse of a uniform blob with these moments: semi-axes 2√λ± (a filled ellipse of
 * semi-axes A, B has λ = A²/4, B²/4), major axis at θ. In the math frame (y up).
 */
export function blobEllipse(b: BlobMoments): { cx: number; cy: number; major: number; minor: number; theta: number } {
  return { cx: b.cx, cy: b.cy, major: 2 * Math.sqrt(b.lambdaPlus), minor: 2 * Math.sqrt(b.lambdaMinus), theta: b.theta };
}
