/**
 * Reading semaphore from gesture states (docs/gestures.md §8): the nearest template by Z, or,
 * when the mirror image of a template is clearly nearer (Z* above every Z), that symbol read
 * as mirrored. Live, a symbol counts once it has been held for a hold time; a held symbol is
 * kept while its Z stays within a hysteresis margin of the best, so noise near the boundary
 * between two letters does not flicker. The same symbol twice needs the rest position (or any
 * other symbol) in between, as in signalling.
 */
import { gestureSimilarity } from './particles';
import type { SemaphoreSymbol } from './semaphore';
import type { SemaphoreTemplate } from './templates';

export interface SemaphoreReading {
  symbol: SemaphoreSymbol;
  /** Z to that template (Z* when mirrored). */
  z: number;
  /** True when the state is nearest to the symbol's mirror image. */
  mirrored: boolean;
  /** The best other symbol and its similarity, for a confidence margin. */
  runnerUp: SemaphoreSymbol;
  runnerUpZ: number;
}

/** A mirrored reading needs Z* to beat the best Z by this much (mirror pairs of letters tie exactly otherwise). */
export const MIRROR_MARGIN = 0.02;

/** The nearest template by Z, or by Z* when that is clearly nearer. */
export function readSemaphore(psi: ArrayLike<number>, templates: readonly SemaphoreTemplate[], mirrorMargin = MIRROR_MARGIN): SemaphoreReading {
  if (templates.length < 2) throw new RangeError('recogniser: needs at least two templates');
  let best = -Infinity, second = -Infinity, bi = 0, si = 0;
  let bestStar = -Infinity, bsi = 0;
  templates.forEach((t, i) => {
    const z = gestureSimilarity(psi, t.psi);
    if (z > best) { second = best; si = bi; best = z; bi = i; } else if (z > second) { second = z; si = i; }
    const zs = gestureSimilarity(psi, t.mirrored);
    if (zs > bestStar) { bestStar = zs; bsi = i; }
  });
  if (bestStar > best + mirrorMargin) {
    return { symbol: templates[bsi]!.symbol, z: bestStar, mirrored: true, runnerUp: templates[bi]!.symbol, runnerUpZ: best };
  }
  return { symbol: templates[bi]!.symbol, z: best, mirrored: false, runnerUp: templates[si]!.symbol, runnerUpZ: second };
}

export interface RecogniserOptions {
  /** How long a symbol must be held to count, ms. */
  holdMs: number;
  /** A held symbol stays while its Z is within this of the best reading's. */
  hysteresis: number;
  /** Below this Z a state reads as no symbol. */
  minZ: number;
  mirrorMargin: number;
}

export const RECOGNISER_DEFAULTS: RecogniserOptions = { holdMs: 400, hysteresis: 0.03, minZ: 0.9, mirrorMargin: MIRROR_MARGIN };

/** A symbol that was held long enough. */
export interface SemaphoreEvent {
  symbol: SemaphoreSymbol;
  mirrored: boolean;
  z: number;
  /** Time of the frame that completed the hold, ms. */
  time: number;
}

export interface RecogniserUpdate {
  /** This frame's reading (null without a state, or below minZ). */
  reading: SemaphoreReading | null;
  /** The symbol being held and for how long (0–1 of the hold time). */
  holding: { symbol: SemaphoreSymbol; mirrored: boolean; progress: number } | null;
  /** Set on the frame a symbol completes its hold. */
  event: SemaphoreEvent | null;
}

export class SemaphoreRecogniser {
  readonly options: RecogniserOptions;
  private readonly templates: readonly SemaphoreTemplate[];
  private held: { symbol: SemaphoreSymbol; mirrored: boolean; since: number } | null = null;
  private last: { symbol: SemaphoreSymbol; mirrored: boolean } | null = null;
  readonly events: SemaphoreEvent[] = [];

  constructor(templates: readonly SemaphoreTemplate[], options: Partial<RecogniserOptions> = {}) {
    this.templates = templates;
    this.options = { ...RECOGNISER_DEFAULTS, ...options };
  }

  reset(): void {
    this.held = null;
    this.last = null;
    this.events.length = 0;
  }

  /** One frame's state (null when the pipeline had none) at a time in ms. */
  update(psi: ArrayLike<number> | null, time: number): RecogniserUpdate {
    const o = this.options;
    let reading = psi ? readSemaphore(psi, this.templates, o.mirrorMargin) : null;
    if (reading && reading.z < o.minZ) reading = null;
    if (!reading || !psi) {
      this.held = null;
      return { reading, holding: null, event: null };
    }
    let symbol = reading.symbol;
    let mirrored = reading.mirrored;
    let z = reading.z;
    const h = this.held;
    if (h && (h.symbol !== symbol || h.mirrored !== mirrored)) {
      // Hysteresis: keep the held symbol while it is nearly as good as the new best.
      const t = this.templates.find((x) => x.symbol === h.symbol)!;
      const zHeld = gestureSimilarity(psi, h.mirrored ? t.mirrored : t.psi);
      if (zHeld >= reading.z - o.hysteresis) {
        symbol = h.symbol;
        mirrored = h.mirrored;
        z = zHeld;
      }
    }
    if (!h || h.symbol !== symbol || h.mirrored !== mirrored) this.held = { symbol, mirrored, since: time };
    const held = this.held!;
    const progress = o.holdMs > 0 ? Math.min(1, (time - held.since) / o.holdMs) : 1;
    let event: SemaphoreEvent | null = null;
    const repeated = this.last && this.last.symbol === symbol && this.last.mirrored === mirrored;
    if (progress >= 1 && !repeated) {
      this.last = { symbol, mirrored };
      if (symbol !== 'rest') {
        event = { symbol, mirrored, z, time };
        this.events.push(event);
      }
    }
    return { reading, holding: { symbol, mirrored, progress }, event };
  }
}
