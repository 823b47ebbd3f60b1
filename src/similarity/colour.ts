/**
 * The colours of the Z/Z* plot (docs/conventions.md §5; docs/triangle-plot.md §3),
 * pure: the page's plot, the camera's live window and the command line's PNG all colour
 * through one table. D → Z = exp(−βD) → byte at draw time: β changes only the table, never D.
 * Red = Z, green = blue = Z*: white = both, red = repetition only, cyan = mirrored repetition
 * only, black = neither.
 */

export type Channels = 'Z' | 'Zstar' | 'both';

/**
 * What the tile values mean. 'distance': D and D* in [0, 1], shown as exp(−βD).
 * 'similarity': Z and Z* already in [0, 1] (e.g. body images, chapter 4), shown as they are.
 */
export type SourceKind = 'distance' | 'similarity';

const LUT_SIZE = 4096;
/** Beyond this D the colour is black to the byte (exp(−βD) < 1/1024). */
const CUTOFF = Math.log(1024);

/** A byte per value: 4096 bins over the range where the colour is visible. */
export class ColourLut {
  /** One extra entry, 0, for NaN (a pair never computed shows black). */
  readonly table = new Uint8Array(LUT_SIZE + 1);
  /** bins per unit of the tile value */
  readonly scale: number;
  /**
   * 'distance': β is the sensitivity, D shows as exp(−βD). 'similarity': Z shows as it is
   * when β = 0; a β > 0 is a contrast, Z shown as exp(−β(1 − Z)) (see contrastLut).
   */
  constructor(readonly kind: SourceKind, readonly beta: number) {
    if (kind === 'distance') {
      const dMax = CUTOFF / Math.max(beta, 1e-9);
      this.scale = (LUT_SIZE - 1) / dMax;
      for (let b = 0; b < LUT_SIZE; b++) this.table[b] = Math.round(255 * Math.exp(-beta * (b / this.scale)));
    } else {
      this.scale = LUT_SIZE - 1;
      for (let b = 0; b < LUT_SIZE; b++) {
        this.table[b] = beta > 0
          ? Math.round(255 * Math.exp(-beta * (1 - b / (LUT_SIZE - 1))))
          : Math.round((255 * b) / (LUT_SIZE - 1));
      }
    }
  }

  /** The byte for one value (bins are rounded, so exact 0 → 255 for distances). */
  byte(v: number): number {
    return this.table[bin(v, this.scale)]!;
  }

  /** The opaque RGBA word of one pair's values a (D or Z) and b (D* or Z*), both channels. */
  word(a: number, b: number): number {
    return rgbaWord(this.table[bin(a, this.scale)]!, this.table[bin(b, this.scale)]!);
  }

  /** The value of Z for a tile value (exact, for read-outs). */
  similarity(v: number): number {
    return this.kind === 'distance' ? Math.exp(-this.beta * v) : Math.min(1, Math.max(0, v));
  }
}

/**
 * The table for similarities under a contrast control: `zHalf` null shows Z as it is (the
 * thesis's figures); a number shows Z = zHalf at half brightness, through exp(−β(1 − Z)) with
 * β = ln 2 / (1 − zHalf). The stored Z never changes.
 */
export function contrastLut(zHalf: number | null): ColourLut {
  if (zHalf === null) return new ColourLut('similarity', 0);
  return new ColourLut('similarity', Math.LN2 / Math.max(1e-6, 1 - Math.min(0.999, Math.max(0, zHalf))));
}

/** Red r and green = blue g as one opaque RGBA word (little-endian: R is the low byte). */
function rgbaWord(r: number, g: number): number {
  return (0xff000000 | (g << 16) | (g << 8) | r) >>> 0;
}

/**
 * Colours `count` values into RGBA words (little-endian: R is the low byte), alpha opaque.
 * `a` holds D (or Z), `b` holds D* (or Z*).
 */
export function colourValues(a: Float32Array, b: Float32Array, count: number, lut: ColourLut, channels: Channels, out: Uint32Array): void {
  const table = lut.table;
  const scale = lut.scale;
  const red = channels !== 'Zstar';
  const cyan = channels !== 'Z';
  for (let k = 0; k < count; k++) {
    out[k] = rgbaWord(red ? table[bin(a[k]!, scale)]! : 0, cyan ? table[bin(b[k]!, scale)]! : 0);
  }
}

/** LUT bin of a value, rounded and clamped; NaN → the extra black entry. */
function bin(v: number, scale: number): number {
  const x = v * scale + 0.5;
  if (x >= LUT_SIZE - 1) return LUT_SIZE - 1;
  if (x >= 0) return x | 0;
  return v < 0 ? 0 : LUT_SIZE;
}

/** RGB of a legend point (Z, Z*) under the channel choice. */
export function legendColour(z: number, zStar: number, channels: Channels): [number, number, number] {
  const r = channels === 'Zstar' ? 0 : Math.round(255 * z);
  const g = channels === 'Z' ? 0 : Math.round(255 * zStar);
  return [r, g, g];
}
