/**
 * What the gesture pipeline calls of opencv.js beyond the camera's slice
 * (src/camera/opencvTypes.ts): the face cascade, regions of interest, resizing, blurring,
 * morphology by structuring element and the hue–saturation histogram with its
 * back-projection (docs/gestures.md). Declared with OpenCV's own names and argument order.
 */
import type { CvObject, Mat, OpenCv, Size } from '../camera/opencvTypes';

export interface CvRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface GestureMat extends Mat {
  /** 64-bit floats (CV_64F: the centroids of connectedComponentsWithStats). */
  readonly data64F: Float64Array;
  /** A view of the rectangle (shares the pixels; free it with delete()). */
  roi(rect: CvRect): GestureMat;
  copyTo(dst: Mat): void;
}

export interface MatVector extends CvObject {
  push_back(m: Mat): void;
}

export interface RectVector extends CvObject {
  size(): number;
  get(i: number): CvRect;
}

export interface CascadeClassifier extends CvObject {
  /** Reads the cascade from opencv.js's in-memory file system; false when it cannot. */
  load(path: string): boolean;
  detectMultiScale(image: Mat, objects: RectVector, scaleFactor: number, minNeighbors: number, flags: number, minSize: Size, maxSize: Size): void;
}

/** The module with the gesture pipeline's members. */
export interface GesturesCv extends Omit<OpenCv, 'Mat'> {
  readonly Mat: {
    new (): GestureMat;
    new (rows: number, cols: number, type: number): GestureMat;
    new (rows: number, cols: number, type: number, fill: readonly number[]): GestureMat;
  };
  readonly MatVector: new () => MatVector;
  readonly RectVector: new () => RectVector;
  readonly Rect: new (x: number, y: number, width: number, height: number) => CvRect;
  readonly CascadeClassifier: new () => CascadeClassifier;
  readonly FS: { analyzePath(path: string): { exists: boolean }; unlink(path: string): void };
  FS_createDataFile(parent: string, name: string, data: Uint8Array, canRead: boolean, canWrite: boolean, canOwn: boolean): void;

  readonly CV_8UC3: number;
  readonly COLOR_RGB2GRAY: number;
  readonly COLOR_RGBA2RGB: number;
  readonly COLOR_RGB2HSV_FULL: number;
  readonly MORPH_RECT: number;
  readonly MORPH_OPEN: number;
  readonly MORPH_CLOSE: number;
  readonly INTER_AREA: number;
  readonly NORM_MINMAX: number;
  readonly BORDER_REPLICATE: number;
  readonly BORDER_REFLECT_101: number;

  resize(src: Mat, dst: Mat, size: Size, fx: number, fy: number, interpolation: number): void;
  GaussianBlur(src: Mat, dst: Mat, size: Size, sigmaX: number, sigmaY: number, borderType: number): void;
  normalize(src: Mat, dst: Mat, alpha: number, beta: number, normType: number): void;
  getStructuringElement(shape: number, size: Size): Mat;
  morphologyEx(src: Mat, dst: Mat, op: number, kernel: Mat, anchor: { x: number; y: number }, iterations: number, borderType: number, borderValue: readonly number[]): void;
  calcHist(images: MatVector, channels: number[], mask: Mat, hist: Mat, histSize: number[], ranges: number[], accumulate: boolean): void;
  calcBackProject(images: MatVector, channels: number[], hist: Mat, dst: Mat, ranges: number[], scale: number): void;
}
