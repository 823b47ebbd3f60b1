import { describe, expect, it } from 'vitest';
import { ColourLut, colourValues, contrastLut, legendColour } from '../../src/similarity/colour';
import { betaFromThetaHalf, distanceOfAngle } from '../../src/similarity/sensitivity';

const rgba = (w: number) => [w & 0xff, (w >>> 8) & 0xff, (w >>> 16) & 0xff, w >>> 24];

describe('colour mapping', () => {
  it('maps D to exp(−βD) in a byte, for any β', () => {
    for (const beta of [9.1, 87, 728]) {
      const lut = new ColourLut('distance', beta);
      expect(lut.byte(0)).toBe(255);
      for (let k = 0; k <= 200; k++) {
        const d = (k / 200) * (6 / beta);
        expect(Math.abs(lut.byte(d) - 255 * Math.exp(-beta * d))).toBeLessThanOrEqual(1);
      }
      expect(lut.byte(1)).toBe(0);
    }
  });

  it('shows Z = ½ at the joint angle θ½', () => {
    for (const theta of [5, 15, 30, 45]) {
      const lut = new ColourLut('distance', betaFromThetaHalf(theta));
      expect(Math.abs(lut.byte(distanceOfAngle(theta)) - 127.5)).toBeLessThanOrEqual(1);
      expect(lut.similarity(distanceOfAngle(theta))).toBeCloseTo(0.5, 9);
    }
  });

  it('puts Z in red and Z* in green and blue', () => {
    const lut = new ColourLut('distance', 87);
    const a = Float32Array.from([0, 0, 1, 1, NaN]);
    const b = Float32Array.from([0, 1, 0, 1, 0]);
    const out = new Uint32Array(5);
    colourValues(a, b, 5, lut, 'both', out);
    expect(rgba(out[0]!)).toEqual([255, 255, 255, 255]); // both: white
    expect(rgba(out[1]!)).toEqual([255, 0, 0, 255]); // repetition only: red
    expect(rgba(out[2]!)).toEqual([0, 255, 255, 255]); // mirrored repetition only: cyan
    expect(rgba(out[3]!)).toEqual([0, 0, 0, 255]); // neither: black
    expect(rgba(out[4]!)).toEqual([0, 255, 255, 255]); // a missing D shows no Z
    colourValues(a, b, 5, lut, 'Z', out);
    expect(rgba(out[0]!)).toEqual([255, 0, 0, 255]);
    expect(rgba(out[2]!)).toEqual([0, 0, 0, 255]);
    colourValues(a, b, 5, lut, 'Zstar', out);
    expect(rgba(out[0]!)).toEqual([0, 255, 255, 255]);
    expect(rgba(out[1]!)).toEqual([0, 0, 0, 255]);
  });

  it('changing β recolours without touching D', () => {
    const a = Float32Array.from({ length: 64 }, (_, k) => k / 640);
    const copy = a.slice();
    const out1 = new Uint32Array(64);
    const out2 = new Uint32Array(64);
    colourValues(a, a, 64, new ColourLut('distance', 20), 'both', out1);
    colourValues(a, a, 64, new ColourLut('distance', 200), 'both', out2);
    expect(a).toEqual(copy);
    let darker = 0;
    for (let k = 1; k < 64; k++) if ((out2[k]! & 0xff) < (out1[k]! & 0xff)) darker++;
    expect(darker).toBeGreaterThan(55);
  });

  it('shows similarities as they are', () => {
    const lut = new ColourLut('similarity', 0);
    for (const v of [0, 0.25, 0.5, 0.9, 1]) expect(Math.abs(lut.byte(v) - 255 * v)).toBeLessThanOrEqual(0.5);
    expect(lut.byte(1.5)).toBe(255);
    expect(lut.byte(-0.2)).toBe(0);
    expect(lut.byte(NaN)).toBe(0);
    expect(lut.similarity(0.3)).toBe(0.3);
  });

  it('gives one pair the word colourValues gives it', () => {
    const a = Float32Array.from({ length: 200 }, (_, k) => (k % 20) / 150);
    const b = Float32Array.from({ length: 200 }, (_, k) => Math.floor(k / 20) / 130);
    b[7] = NaN;
    for (const lut of [new ColourLut('distance', 87), new ColourLut('similarity', 0), contrastLut(0.8)]) {
      const out = new Uint32Array(200);
      colourValues(a, b, 200, lut, 'both', out);
      for (let k = 0; k < 200; k++) expect(lut.word(a[k]!, b[k]!)).toBe(out[k]);
    }
  });

  it('has a contrast for similarities: Z½ at half brightness, 1 white, the values untouched', () => {
    for (const zHalf of [0.5, 0.75, 0.9]) {
      const lut = contrastLut(zHalf);
      const beta = Math.LN2 / (1 - zHalf);
      expect(Math.abs(lut.byte(zHalf) - 127.5)).toBeLessThanOrEqual(1);
      expect(lut.byte(1)).toBe(255);
      for (let k = 0; k <= 100; k++) {
        const z = k / 100;
        expect(Math.abs(lut.byte(z) - 255 * Math.exp(-beta * (1 - z)))).toBeLessThanOrEqual(1);
      }
      expect(lut.similarity(0.42)).toBe(0.42);
      expect(lut.byte(NaN)).toBe(0);
    }
    // Without a contrast, Z shows as it is.
    expect(contrastLut(null).table).toEqual(new ColourLut('similarity', 0).table);
    expect(contrastLut(null).byte(0.75)).toBe(191);
  });

  it('colours the legend like the plot', () => {
    expect(legendColour(1, 0, 'both')).toEqual([255, 0, 0]);
    expect(legendColour(0, 1, 'both')).toEqual([0, 255, 255]);
    expect(legendColour(1, 1, 'Z')).toEqual([255, 0, 0]);
    expect(legendColour(1, 1, 'Zstar')).toEqual([0, 255, 255]);
  });
});
