/**
 * A word spelled in flag semaphore as a timed sequence of arm positions (docs/gestures.md §13):
 * each symbol is held, the arms swing between symbols, and a rest (both flags down) separates
 * them, as a signaller does (it also lets the same letter come twice). Pure: what to render at
 * time t; the caller paints the frame (src/gestures/vitruvian.ts) and feeds it to the camera or
 * the pipeline. Used to make live test footage from the project's own model.
 */
import { leftArmCrosses, rightArmCrosses, semaphorePose, type SemaphoreSymbol } from './semaphore';

export interface SpellingTiming {
  /** How long each symbol is held, ms. */
  holdMs: number;
  /** The rest between symbols, ms. */
  restMs: number;
  /** The swing from one position to the next, ms. */
  swingMs: number;
}

export const SPELLING_DEFAULTS: SpellingTiming = { holdMs: 900, restMs: 500, swingMs: 200 };

/** Where the arms are at one moment (docs/gestures.md §7's directions) and what is being shown. */
export interface ArmPosition {
  right: number;
  left: number;
  rightCrosses: boolean;
  leftCrosses: boolean;
  /** The symbol held at this moment, null while the arms swing. */
  symbol: SemaphoreSymbol | null;
}

interface Key {
  symbol: SemaphoreSymbol;
  start: number;
  end: number;
}

/** The symbols of a word: its letters (A–Z only), each followed by the rest position. */
export function wordSymbols(word: string): SemaphoreSymbol[] {
  const out: SemaphoreSymbol[] = ['rest'];
  for (const ch of word.toUpperCase()) {
    if (!/^[A-Z]$/.test(ch)) throw new RangeError(`spelling: "${ch}" is not a letter A–Z`);
    out.push(ch as SemaphoreSymbol, 'rest');
  }
  return out;
}

export class SpelledWord {
  readonly symbols: readonly SemaphoreSymbol[];
  readonly timing: SpellingTiming;
  /** Total length, ms. */
  readonly durationMs: number;
  private readonly keys: Key[] = [];

  constructor(word: string, timing: Partial<SpellingTiming> = {}) {
    this.timing = { ...SPELLING_DEFAULTS, ...timing };
    this.symbols = wordSymbols(word);
    let t = 0;
    for (const symbol of this.symbols) {
      const hold = symbol === 'rest' ? this.timing.restMs : this.timing.holdMs;
      this.keys.push({ symbol, start: t, end: t + hold });
      t += hold + this.timing.swingMs;
    }
    this.durationMs = t - this.timing.swingMs;
  }

  /** The arm position at time t (ms from the start; clamped to the sequence). */
  at(t: number): ArmPosition {
    const keys = this.keys;
    for (let k = 0; k < keys.length; k++) {
      const key = keys[k]!;
      if (t <= key.end || k === keys.length - 1) return position(key.symbol, key.symbol);
      const next = keys[k + 1]!;
      if (t < next.start) {
        // Swinging: each arm turns the short way round, crossing as the next symbol does.
        const u = (t - key.end) / (next.start - key.end);
        const a = semaphorePose(key.symbol);
        const b = semaphorePose(next.symbol);
        const turn = (from: number, to: number) => from + ((((to - from) % 360) + 540) % 360 - 180) * u;
        return {
          right: turn(a.right, b.right),
          left: turn(a.left, b.left),
          rightCrosses: rightArmCrosses(b.right),
          leftCrosses: leftArmCrosses(b.left),
          symbol: null,
        };
      }
    }
    return position('rest', 'rest');
  }
}

function position(symbol: SemaphoreSymbol, shown: SemaphoreSymbol | null): ArmPosition {
  const p = semaphorePose(symbol);
  return { right: p.right, left: p.left, rightCrosses: rightArmCrosses(p.right), leftCrosses: leftArmCrosses(p.left), symbol: shown };
}
