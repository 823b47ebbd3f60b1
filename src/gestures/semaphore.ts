/**
 * The flag-semaphore alphabet (docs/gestures.md §7): two straight arms, each in one of eight
 * directions 45° apart. Directions are angles in the image as an observer facing the signaller
 * sees it, degrees counter-clockwise from the observer's right (y up): 270 down, 225 low on the
 * observer's left, 180 out left, 135 high left, 90 up, 45 high right, 0 out right, 315 low right.
 * The signaller's right arm is on the observer's left.
 */

export type SemaphoreSymbol =
  | 'A' | 'B' | 'C' | 'D' | 'E' | 'F' | 'G' | 'H' | 'I' | 'J' | 'K' | 'L' | 'M'
  | 'N' | 'O' | 'P' | 'Q' | 'R' | 'S' | 'T' | 'U' | 'V' | 'W' | 'X' | 'Y' | 'Z'
  | 'numerals' | 'cancel' | 'rest';

/** One symbol: the direction of each arm and whether that arm reaches across the body. */
export interface SemaphorePose {
  symbol: SemaphoreSymbol;
  /** The signaller's right arm (from the shoulder on the observer's left), degrees. */
  right: number;
  /** The signaller's left arm (from the shoulder on the observer's right), degrees. */
  left: number;
}

/**
 * The standard table in "circles": in each circle the right arm holds one direction while the
 * left arm moves (letters A–G use one arm with the other down). An arm pointing to the other
 * side of the body (the left arm at 180 or 135, the right arm at 45 or 315) crosses in front of
 * the chest: H, I, O, W, X, Z.
 */
const TABLE: [SemaphoreSymbol, number, number][] = [
  ['A', 225, 270], ['B', 180, 270], ['C', 135, 270], ['D', 90, 270],
  ['E', 270, 45], ['F', 270, 0], ['G', 270, 315],
  ['H', 225, 180], ['I', 225, 135], ['K', 225, 90], ['L', 225, 45], ['M', 225, 0], ['N', 225, 315],
  ['O', 180, 135], ['P', 180, 90], ['Q', 180, 45], ['R', 180, 0], ['S', 180, 315],
  ['T', 135, 90], ['U', 135, 45], ['Y', 135, 0], ['cancel', 135, 315],
  ['numerals', 90, 45], ['J', 90, 0], ['V', 90, 315],
  ['W', 45, 0], ['X', 45, 315],
  ['Z', 315, 0],
  ['rest', 270, 270],
];

export const SEMAPHORE: readonly SemaphorePose[] = TABLE.map(([symbol, right, left]) => ({ symbol, right, left }));

/** The 28 signalling symbols (A–Z, numerals, cancel), without the rest position. */
export const SEMAPHORE_SIGNS: readonly SemaphoreSymbol[] = SEMAPHORE.filter((p) => p.symbol !== 'rest').map((p) => p.symbol);

export function semaphorePose(symbol: SemaphoreSymbol): SemaphorePose {
  const p = SEMAPHORE.find((q) => q.symbol === symbol);
  if (!p) throw new RangeError(`semaphore: unknown symbol "${symbol}"`);
  return p;
}

/** Does the signaller's right arm point across the body (to the observer's right)? */
export function rightArmCrosses(direction: number): boolean {
  return direction === 45 || direction === 0 || direction === 315;
}

/** Does the signaller's left arm point across the body (to the observer's left)? */
export function leftArmCrosses(direction: number): boolean {
  return direction === 180 || direction === 135 || direction === 225;
}

/** Letter text from a sequence of symbols: numerals switches A–I, K to 1–9, 0 until J; cancel deletes the last character. */
export function spellSemaphore(symbols: readonly SemaphoreSymbol[]): string {
  const DIGITS: Partial<Record<SemaphoreSymbol, string>> = { A: '1', B: '2', C: '3', D: '4', E: '5', F: '6', G: '7', H: '8', I: '9', K: '0' };
  let text = '';
  let numerals = false;
  for (const s of symbols) {
    if (s === 'rest') continue;
    if (s === 'numerals') { numerals = true; continue; }
    if (s === 'cancel') { text = text.slice(0, -1); continue; }
    if (numerals && s === 'J') { numerals = false; continue; }
    text += numerals && DIGITS[s] ? DIGITS[s] : s;
  }
  return text;
}
