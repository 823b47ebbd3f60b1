/**
 * A fast, allocation-free scanner for whitespace-separated decimal numbers in a string.
 * Motion files hold millions of numbers; `Number(substring)` per token would allocate a
 * string each and run several times slower. Mantissas up to 15 digits are exact and a
 * single division by an exact power of ten keeps the result correctly rounded for the
 * number shapes CMU files use (`-1.43125e-014`).
 */
const POW10: number[] = [];
for (let k = 0, p = 1; k <= 22; k++, p *= 10) POW10.push(p);

export interface ScanResult {
  /** Numbers written to `out` (may exceed `max`: then only `max` were stored). */
  count: number;
  /** Offset in the text of a bad token, or -1. */
  badAt: number;
}

function isSpace(c: number): boolean {
  return c === 32 || c === 9 || c === 13 || c === 11 || c === 12;
}

/** Scans numbers in text[start, end) into out[offset …]. */
export function scanNumbers(
  text: string, start: number, end: number, out: Float64Array, offset: number, max: number, result: ScanResult,
): void {
  let i = start;
  let count = 0;
  result.badAt = -1;
  while (true) {
    while (i < end && isSpace(text.charCodeAt(i))) i++;
    if (i >= end) break;
    const tokStart = i;
    let c = text.charCodeAt(i);
    let neg = false;
    if (c === 45 /* - */ || c === 43 /* + */) { neg = c === 45; i++; c = text.charCodeAt(i); }
    let mant = 0;
    let digits = 0;
    let exp10 = 0;
    while (c >= 48 && c <= 57) {
      if (digits < 17) { mant = mant * 10 + (c - 48); digits++; } else exp10++;
      i++; c = text.charCodeAt(i);
    }
    let any = digits > 0;
    if (c === 46 /* . */) {
      i++; c = text.charCodeAt(i);
      while (c >= 48 && c <= 57) {
        if (digits < 17) { mant = mant * 10 + (c - 48); digits++; exp10--; }
        any = true;
        i++; c = text.charCodeAt(i);
      }
    }
    if (any && (c === 101 || c === 69) /* e E */) {
      i++; c = text.charCodeAt(i);
      let eneg = false;
      if (c === 45 || c === 43) { eneg = c === 45; i++; c = text.charCodeAt(i); }
      let e = 0;
      let edigits = 0;
      while (c >= 48 && c <= 57) { e = e * 10 + (c - 48); edigits++; i++; c = text.charCodeAt(i); }
      if (edigits === 0) any = false;
      exp10 += eneg ? -e : e;
    }
    if (!any || (i < end && !isSpace(c))) {
      result.badAt = tokStart;
      result.count = count;
      return;
    }
    let v: number;
    if (mant === 0) v = 0;
    else if (exp10 === 0) v = mant;
    else if (exp10 > 0) v = exp10 <= 22 ? mant * POW10[exp10]! : mant * Math.pow(10, exp10);
    else v = -exp10 <= 22 ? mant / POW10[-exp10]! : mant / Math.pow(10, -exp10);
    if (digits >= 16 || !Number.isFinite(v)) v = Number(text.slice(neg || text.charCodeAt(tokStart) === 43 ? tokStart + 1 : tokStart, i));
    if (!Number.isFinite(v)) { result.badAt = tokStart; result.count = count; return; }
    if (count < max) out[offset + count] = neg ? -v : v;
    count++;
  }
  result.count = count;
}

/** The token at `at` (up to the next white space), for error messages. */
export function tokenAt(text: string, at: number): string {
  let e = at;
  while (e < text.length && !isSpace(text.charCodeAt(e)) && text.charCodeAt(e) !== 10) e++;
  return text.slice(at, Math.min(e, at + 40));
}
