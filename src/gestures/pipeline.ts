/**
 * The gesture pipeline for one frame (docs/gestures.md §1): face → skin learnt from the face →
 * forearm blobs → particle features → Ψ. Built for the vision worker: one instance per frame
 * size holds its opencv Mats and the face tracker, and process() takes RGBA bytes. The result
 * is plain data (structured-clone friendly) with what the overlays draw: face boxes, the blobs'
 * ellipses, α⃗ and η⃗.
 */
import type { GestureMat, CascadeClassifier, GesturesCv as Cv } from './opencvGestures';
import { BlobFinder, type ArmBlob, type BlobOptions } from './blobs';
import { FaceDetector, type FaceBox, type FaceDetectorOptions } from './faces';
import { gestureState, particleFeatures, scalesFromFace, type GestureScales, type ParticleFeatures } from './particles';
import { faceCentre, SkinSegmenter, type SkinGaussian, type SkinOptions } from './skin';

/** Why a frame has no state, or that it has one. */
export type GestureStatus = 'ok' | 'no-face' | 'no-skin' | 'no-arms';

export interface GestureFrame {
  width: number;
  height: number;
  status: GestureStatus;
  /** One sentence for the panel: what was found, or why the particles wait. */
  message: string;
  /** All faces found (largest first); `face` is the one used. */
  faces: FaceBox[];
  face: FaceBox | null;
  /** True when the face came from tracking rather than a full detection. */
  tracked: boolean;
  /** The forearm blobs (0–2), largest first. */
  blobs: ArmBlob[];
  /** Face centre in the y-up frame. */
  faceCentre: [number, number] | null;
  scales: GestureScales | null;
  features: ParticleFeatures | null;
  /** Ψ (15 numbers) when status is 'ok'. */
  psi: number[] | null;
  skin: SkinGaussian | null;
  /** Milliseconds per stage. */
  timings: { face: number; skin: number; blobs: number; state: number };
}

export interface GesturePipelineOptions {
  face: Partial<FaceDetectorOptions>;
  skin: Partial<SkinOptions>;
  blobs: Partial<BlobOptions>;
  /** Run a full face detection on every frame (stills) instead of tracking between detections (video). */
  detectEveryFrame: boolean;
}

/** Live face-width smoothing: the weight of each new box, and the relative jump that restarts it. */
const FACE_SMOOTHING = 0.15;
const FACE_JUMP = 0.25;

function describeFaces(n: number): string {
  return n > 1 ? `${n} faces: using the larger` : 'face found';
}

export class GesturePipeline {
  readonly width: number;
  readonly height: number;
  private readonly cv: Cv;
  private readonly detector: FaceDetector;
  readonly skin: SkinSegmenter;
  readonly blobFinder: BlobFinder;
  private readonly grey: GestureMat;
  private readonly detectEveryFrame: boolean;
  /** The smoothed face width of the live frames so far (0: none yet). */
  private smoothWidth = 0;

  constructor(cv: Cv, classifier: CascadeClassifier, width: number, height: number, options: Partial<GesturePipelineOptions> = {}) {
    this.cv = cv;
    this.width = width;
    this.height = height;
    this.detector = new FaceDetector(cv, classifier, options.face);
    this.skin = new SkinSegmenter(cv, width, height, options.skin);
    this.blobFinder = new BlobFinder(cv, width, height, options.blobs);
    this.grey = new cv.Mat(height, width, cv.CV_8UC1);
    this.detectEveryFrame = options.detectEveryFrame ?? false;
  }

  /** Forget the tracked face (a new scene or camera). */
  reset(): void {
    this.detector.reset();
    this.smoothWidth = 0;
  }

  /**
   * The face width the scales come from (docs/gestures.md §5). Stills use the box as found.
   * Live, a face's size changes slowly but its box jitters by up to ±8 % between tracked and
   * fully detected frames, which moves c_max by twice that and a held sign's Z below the
   * recogniser's floor: the width is smoothed over frames (a jump of a quarter or more is a
   * new face or a new distance and is taken at once).
   */
  private scaleWidth(width: number): number {
    if (this.detectEveryFrame) return width;
    const prev = this.smoothWidth;
    this.smoothWidth = prev > 0 && Math.abs(width - prev) < FACE_JUMP * prev ? prev + FACE_SMOOTHING * (width - prev) : width;
    return this.smoothWidth;
  }

  /**
   * One frame. With `knownFace` the detector is skipped and that box is used (a caller that
   * tracks faces itself, or tests that need an exact box).
   */
  process(rgba: ArrayLike<number>, knownFace?: FaceBox): GestureFrame {
    const cv = this.cv;
    const t0 = performance.now();
    this.skin.setFrame(rgba);
    let faces: FaceBox[];
    let face: FaceBox | null;
    let tracked = false;
    if (knownFace) {
      faces = [knownFace];
      face = knownFace;
    } else {
      cv.cvtColor(this.skin.rgbMat, this.grey, cv.COLOR_RGB2GRAY);
      const accept = (b: FaceBox) => this.skin.skinLike(faceCentre(b, this.width, this.height));
      const r = this.detectEveryFrame ? this.detector.detect(this.grey, accept) : this.detector.track(this.grey, accept);
      faces = r.faces;
      face = r.face;
      tracked = r.tracked;
    }
    const t1 = performance.now();
    const frame: GestureFrame = {
      width: this.width,
      height: this.height,
      status: 'no-face',
      message: 'no face in view: the particles wait for a face',
      faces,
      face,
      tracked,
      blobs: [],
      faceCentre: null,
      scales: null,
      features: null,
      psi: null,
      skin: null,
      timings: { face: t1 - t0, skin: 0, blobs: 0, state: 0 },
    };
    if (!face) return frame;

    if (!this.skin.fit(faceCentre(face, this.width, this.height))) {
      frame.status = 'no-skin';
      frame.message = `${describeFaces(faces.length)}, but its centre is too dark to learn skin from`;
      frame.timings.skin = performance.now() - t1;
      return frame;
    }
    this.skin.segment();
    frame.skin = this.skin.model;
    const t2 = performance.now();
    frame.timings.skin = t2 - t1;

    frame.blobs = this.blobFinder.find(this.skin.mask, face, faces.filter((f) => f !== face));
    const t3 = performance.now();
    frame.timings.blobs = t3 - t2;
    const fc: [number, number] = [face.x + face.width / 2, this.height - (face.y + face.height / 2)];
    frame.faceCentre = fc;
    if (frame.blobs.length < 2) {
      frame.status = 'no-arms';
      frame.message = `${describeFaces(faces.length)}; ${frame.blobs.length === 0 ? 'no forearm' : 'one forearm'} found, two needed`;
      return frame;
    }
    const scales = scalesFromFace(this.scaleWidth(face.width));
    const features = particleFeatures(frame.blobs[0]!.moments, frame.blobs[1]!.moments, fc[0], fc[1]);
    frame.scales = scales;
    frame.features = features;
    frame.psi = Array.from(gestureState(features, scales));
    frame.status = 'ok';
    frame.message = `${describeFaces(faces.length)}; two forearms`;
    frame.timings.state = performance.now() - t3;
    return frame;
  }

  delete(): void {
    this.detector.delete();
    this.skin.delete();
    this.blobFinder.delete();
    this.grey.delete();
  }
}
