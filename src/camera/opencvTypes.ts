/**
 * The slice of the opencv.js API this project calls, typed by hand (the package's bundled
 * declarations describe the whole C++ API loosely and do not match what the WebAssembly build
 * exports). Only what code here uses is declared; a module that needs more of opencv.js adds
 * the members it calls, with OpenCV's own names and argument order, so every call is checked.
 *
 * Adding to it: a new class is an interface for its instances plus a constructor interface,
 * both put on `OpenCv` (as Mat/MatConstructor are); a function or constant is a member of
 * `OpenCv`. E.g. a cascade classifier would add `CascadeClassifier: CascadeClassifierConstructor`
 * and a `RectVector`; a histogram back-projection would add `calcBackProject(…)`.
 *
 * Every object opencv.js allocates lives in its WebAssembly heap until `delete()` is called.
 */

/** Something in opencv.js's heap: freed by `delete()`, never by the garbage collector. */
export interface CvObject {
  delete(): void;
}

/**
 * An n-dimensional dense array (here always 2-D, row-major). The typed views alias the
 * WebAssembly heap: read or fill them in place, and copy before the Mat is reused or freed.
 */
export interface Mat extends CvObject {
  readonly rows: number;
  readonly cols: number;
  /** Bytes (CV_8U*). */
  readonly data: Uint8Array;
  /** 32-bit signed integers (CV_32S). */
  readonly data32S: Int32Array;
}

export interface MatConstructor {
  /** An empty Mat, for outputs OpenCV sizes itself. */
  new (): Mat;
  new (rows: number, cols: number, type: number): Mat;
  new (rows: number, cols: number, type: number, fill: Scalar): Mat;
  ones(rows: number, cols: number, type: number): Mat;
}

export interface Point {
  x: number;
  y: number;
}

export interface PointConstructor {
  new (x: number, y: number): Point;
}

export interface Size {
  width: number;
  height: number;
}

export interface SizeConstructor {
  new (width: number, height: number): Size;
}

/** Up to four channel values (opencv.js's Scalar is an array of numbers). */
export type Scalar = readonly number[];

export interface ScalarConstructor {
  new (v0?: number, v1?: number, v2?: number, v3?: number): Scalar;
}

/** The opencv.js module once its runtime has initialised. */
export interface OpenCv {
  readonly Mat: MatConstructor;
  readonly Point: PointConstructor;
  readonly Size: SizeConstructor;
  readonly Scalar: ScalarConstructor;

  // Mat types.
  readonly CV_8U: number;
  readonly CV_8UC1: number;
  readonly CV_8UC4: number;
  readonly CV_32S: number;
  // cvtColor codes.
  readonly COLOR_RGBA2GRAY: number;
  // threshold types (flags: THRESH_BINARY | THRESH_OTSU).
  readonly THRESH_BINARY: number;
  readonly THRESH_OTSU: number;
  // Border types.
  readonly BORDER_CONSTANT: number;

  /** dst = |a − b| per element and channel. */
  absdiff(a: Mat, b: Mat, dst: Mat): void;
  cvtColor(src: Mat, dst: Mat, code: number, dstChannels?: number): void;
  /** Returns the threshold used (Otsu's, when THRESH_OTSU is in `type`). */
  threshold(src: Mat, dst: Mat, thresh: number, maxValue: number, type: number): number;
  dilate(src: Mat, dst: Mat, kernel: Mat, anchor: Point, iterations: number, borderType: number, borderValue: Scalar): void;
  erode(src: Mat, dst: Mat, kernel: Mat, anchor: Point, iterations: number, borderType: number, borderValue: Scalar): void;
  /** The border value that lets morphology ignore pixels outside the image. */
  morphologyDefaultBorderValue(): Scalar;
  /**
   * Labels 8- or 4-connected components; returns their count including the background (label
   * 0). `stats` gets one row of 5 int32 per label: left, top, width, height, area.
   */
  connectedComponentsWithStats(image: Mat, labels: Mat, stats: Mat, centroids: Mat, connectivity: number, labelType: number): number;
}

/** The module object before its runtime has initialised (what the package exports). */
export interface OpenCvLoading {
  onRuntimeInitialized?: () => void;
}
