/**
 * Shared shapes of the mocap pipeline: file → Skeleton/Motion → Clip → Ψ.
 * Everything here is plain data (typed arrays, no classes), so it crosses worker
 * boundaries by structured clone or transfer without adaptation.
 */

/** Which side of the body a joint belongs to; `axial` joints lie on the sagittal plane. */
export type Side = 'left' | 'right' | 'axial';

/** One joint of a clip's kinematic tree, in the world-aligned rest frame. */
export interface Joint {
  /** Name as written in the file (ASF bone or BVH joint). */
  name: string;
  /** The thesis-model name this joint maps onto (`lfemur`, `thorax`, …), or null. */
  canonical: string | null;
  /** Index of the parent joint, -1 for the root. */
  parent: number;
  /**
   * Rest-pose segment vector in file length units. ASF: `length · direction`, rotated by the
   * joint's own global rotation (it ends the bone). BVH: the joint's OFFSET, rotated by the
   * parent's global rotation (it places the joint). See `Clip.segmentConvention`.
   */
  segment: [number, number, number];
  side: Side;
  /** Index of the left/right twin (itself for axial joints). */
  twin: number;
}

/**
 * A motion clip reduced to what the analysis needs: per frame and joint the rotation of the
 * joint relative to its parent expressed in the world-aligned rest frame (`L = C·M·C⁻¹` for
 * ASF/AMC, `L = R` for BVH; docs/conventions.md §1.2–1.3), plus the root position.
 */
export interface Clip {
  name: string;
  source: 'amc' | 'bvh';
  fps: number;
  nFrames: number;
  joints: Joint[];
  /** nFrames × joints × 4 quaternions (w, x, y, z), unit length. */
  rotations: Float64Array;
  /** nFrames × 3 root positions in file length units (y up). */
  rootPosition: Float64Array;
  /** Multiply file lengths by this to get metres. */
  metresPerUnit: number;
  /** 'self': ASF bones (segment rotated by own rotation); 'parent': BVH offsets. */
  segmentConvention: 'self' | 'parent';
  /** The file's own frame number (AMC) or 1-based MOTION row (BVH) of each kept frame. */
  frameNumbers: Int32Array;
}

/** Progress callback for long work: fraction in [0, 1]. */
export type Progress = (fraction: number) => void;
