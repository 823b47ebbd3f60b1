/**
 * Small constants the whole project shares, defined once. Bottom layer: imports nothing.
 */

/** Radians per degree. */
export const DEG = Math.PI / 180;
/** Degrees per radian (the writers of AMC and BVH, whose angles are degrees). */
export const DEGREES_PER_RADIAN = 180 / Math.PI;

/**
 * U+0305 COMBINING OVERLINE: the bar over a symmetric state's or path's letters in the
 * thesis's notation (docs/conventions.md §8), X̅ = 'X' + OVERLINE.
 */
export const OVERLINE = '\u0305';

/** Rounds a byte offset up to a multiple of 64 (a cache line; every SIMD load stays aligned). */
export const align64 = (n: number): number => Math.ceil(n / 64) * 64;
