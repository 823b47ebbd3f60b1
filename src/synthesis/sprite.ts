/**
 * A camera recording's body images driven on its motion graph (docs/synthesis.md §10, the
 * thesis's Figure 82): a sprite — the centred mask of each frame — moved on a 2D floor by the
 * recording's track, toward a target, by the same Markov controller as a figure.
 *
 * The material is a body-image graph (src/camera/graph.ts; graph frame f is recording frame
 * f − 1) and, per recorded frame, where the body stands on the floor: x, its centroid's column,
 * and z, its depth, read off the feet's row in the picture (a body walking away from the camera
 * has its feet higher up the picture, toward the horizon), both in source pixels. Paths are its
 * traversals, backward plays of reversible edges, dwells and the mirror images of all (a
 * mirrored body image is the mask flipped about its centroid, its track x → −x), kept to the
 * largest strongly connected component. The path feature is the displacement over the path,
 * Δx_j = (Δx right, Δz away); the workspace feature is x_target − x(t) on the same floor. A body
 * image has no heading: paths are only translated, never turned, and their first frame lands
 * where the last path ended. A recording that never moves in depth can only be driven along x.
 * DOM-free: the view (src/views/spriteStage.ts) draws what it returns.
 *
 *   const model = buildSpriteModel(graph, { cx, cy, foot, fps, width });
 *   const c = createSpriteController(model, { seed: 1 });
 *   c.setTarget(300, 40);                    // pixels right of the start, and away from the camera
 *   const walk = recordSpriteWalk(c, 30);    // frames to draw, status
 */
import { racemise } from '../graph/index';
import type { MotionGraph } from '../graph/types';
import { largestComponent } from './components';
import { edgeTraversals, graphStates, playedVariants, type PlayedVariant, type SynthesisState, type Traversal } from './paths';
import { normaliseLogWeights } from './markov';
import { drawIndex, seededRandom, type Random } from './random';
import { reachedText } from './controller';

/** The recording a sprite is made of: its centroid track, its feet's row, and rate. */
export interface SpriteTrack {
  /** Centroid per recorded frame, source pixels (NaN where no body was seen). */
  cx: ArrayLike<number>;
  cy: ArrayLike<number>;
  /**
   * Per recorded frame, the picture row (source pixels, down) where the body image's feet meet
   * the floor (NaN where no body was seen); absent: the recording is taken to stay at one
   * distance from the camera.
   */
  foot?: ArrayLike<number>;
  /** Recorded frames per second. */
  fps: number;
  /** Width of the source picture, pixels: sets the default length scale and reach. */
  width: number;
}

export interface SpritePath extends PlayedVariant {
  /** Recording frames it is made of, first ≤ last (0-based). */
  span: [number, number];
  /** Δx_j: the displacement on the floor over the path as played, [x right, z away from the camera], pixels. */
  move: [number, number];
  /** Per frame, where the body stands relative to the path's first frame (x, z pairs, pixels, x mirrored when played mirrored). */
  track: Float64Array;
}

export interface SpriteModel {
  track: SpriteTrack;
  graph: MotionGraph;
  states: SynthesisState[];
  paths: SpritePath[];
  /** Paths left out: outside the largest strongly connected component. */
  pruned: number;
  /** Paths dropped because a frame along them shows no body (no centroid to place it by). */
  unseen: number;
  /** For each path, the paths that may follow it (they start where it ends). */
  next: Int32Array[];
  /** The largest depth any kept path moves (|Δz|, pixels). */
  depthSpan_px: number;
  /** Whether the sprite can be steered in depth: some kept path moves at least the reach (a 24th of the width) toward or away from the camera. */
  depth: boolean;
}

function spritePath(track: SpriteTrack, index: number, t: Traversal, backward: boolean, mirrored: boolean): SpritePath {
  const n = t.b - t.a + 1;
  const frames = new Int32Array(n);
  for (let k = 0; k < n; k++) frames[k] = backward ? t.b - k : t.a + k;
  const f0 = frames[0]!;
  const sign = mirrored ? -1 : 1;
  const tr = new Float64Array(2 * n);
  for (let k = 0; k < n; k++) {
    const f = frames[k]!;
    tr[2 * k] = sign * (track.cx[f]! - track.cx[f0]!);
    // Up the picture is away from the camera.
    tr[2 * k + 1] = track.foot ? track.foot[f0]! - track.foot[f]! : 0;
  }
  return {
    index, edge: t.edge?.name ?? null, from: t.from, to: t.to, span: [t.a, t.b], backward, mirrored,
    still: t.edge === null, frames, duration_s: (n - 1) / track.fps,
    move: [tr[2 * n - 2]!, tr[2 * n - 1]!], track: tr,
  };
}

export function buildSpriteModel(graph: MotionGraph, track: SpriteTrack): SpriteModel {
  const n = track.cx.length;
  if (track.cy.length !== n) throw new RangeError(`sprite: the centroid track has ${n} x values and ${track.cy.length} y values`);
  if (track.foot && track.foot.length !== n) throw new RangeError(`sprite: the track has ${n} centroids and ${track.foot.length} feet rows`);
  if (!(track.fps > 0) || !(track.width > 0)) throw new RangeError('sprite: the recording needs a positive frame rate and picture width');
  const g = racemise(graph);
  const states = graphStates(g);
  const seen = (a: number, b: number) => {
    for (let f = a; f <= b; f++) {
      if (!Number.isFinite(track.cx[f]!) || !Number.isFinite(track.cy[f]!) || (track.foot && !Number.isFinite(track.foot[f]!))) return false;
    }
    return true;
  };
  const all = edgeTraversals(g, track.fps, (f) => {
    if (!(f >= 1 && f <= n)) throw new RangeError(`sprite: frame ${f} of the motion graph is not in the recording (${n} frames)`);
    return f - 1;
  });
  const traversals = all.filter((t) => seen(t.a, t.b));
  const played = playedVariants(traversals, states, g, (i, t, b, m) => spritePath(track, i, t, b, m));
  const keep = largestComponent(played.map((p) => p.from), played.map((p) => p.to), played.map((p) => p.duration_s));
  const paths = keep.map((i, k) => ({ ...played[i]!, index: k }));
  const starting = new Map<string, number[]>();
  for (const p of paths) starting.set(p.from, [...(starting.get(p.from) ?? []), p.index]);
  const next = paths.map((p) => Int32Array.from(starting.get(p.to) ?? []));
  const depthSpan = paths.reduce((m, p) => Math.max(m, Math.abs(p.move[1])), 0);
  return {
    track, graph: g, states, paths, pruned: played.length - paths.length, unseen: all.length - traversals.length, next,
    depthSpan_px: depthSpan, depth: depthSpan >= defaultSpriteOptions(track).reach_px,
  };
}

export type SpriteMode = 'target' | 'random';

export interface SpriteOptions {
  seed: number;
  mode: SpriteMode;
  /** ℓ, pixels: β_m = 1/ℓ² (default: a twelfth of the picture's width). */
  lengthScale_px: number;
  /** Within this distance of the target on the floor (pixels) it is reached (default: a 24th of the width). */
  reach_px: number;
  /** Where the walk starts on the floor, pixels (x right, z away from the camera) from the stage's origin. */
  start: [number, number];
}

export function defaultSpriteOptions(track: SpriteTrack): SpriteOptions {
  return { seed: 1, mode: 'target', lengthScale_px: track.width / 12, reach_px: track.width / 24, start: [0, 0] };
}

/** One frame of the sprite: which body image, mirrored or not, and where it stands on the floor (pixels from the stage's origin). */
export interface SpriteFrame {
  frame: number;
  mirrored: boolean;
  /** Centroid column, right +. */
  x: number;
  /** Depth, away from the camera + (the feet's row risen since the start). */
  z: number;
  /** The path played and the frame within it. */
  path: number;
  pathFrame: number;
}

export interface SpriteStatus {
  reached: boolean;
  timeToTarget_s: number | null;
  paths: number;
  /** Distance to the target on the floor, pixels (null without one): now, or where a recorded walk ended. */
  distance_px: number | null;
  text: string;
}

export interface SpriteController {
  readonly model: SpriteModel;
  readonly options: Readonly<SpriteOptions>;
  /** Starts over at `options.start` with the seed's random numbers. */
  reset(seed?: number): void;
  /** The target on the floor, pixels from the stage's origin (x right, z away); z must be 0 when the model cannot move in depth. */
  setTarget(x: number, z?: number): void;
  readonly target: [number, number] | null;
  step(): SpriteFrame;
  readonly frames: number;
  /** Paths played so far, in order (indices into model.paths). */
  played(): readonly number[];
  /** Row of P of the current path (length n): what may follow it from where the sprite will stand. */
  currentRow(): Float64Array;
  status(): SpriteStatus;
}

/**
 * Row i of P: P_ij = E(j) δ(m_i, n_j) / Σ_k E(k) δ(m_i, n_k), E(j) = exp(−β |Δx_j − f(t)|²) with
 * f(t) = x_target − x(t) on the floor (x, z). Without depth motion the target lies at z = 0, so the
 * weights also keep the sprite from drifting in depth. Normalised from the largest ln E so a
 * far target cannot underflow every weight.
 */
export function spriteRow(model: SpriteModel, current: number | null, at: [number, number], target: [number, number] | null, o: SpriteOptions): { paths: Int32Array; p: Float64Array } {
  const paths = current === null ? Int32Array.from(model.paths, (p) => p.index) : model.next[current]!;
  const logE = new Float64Array(paths.length);
  if (o.mode === 'target' && target !== null) {
    const beta = 1 / (o.lengthScale_px * o.lengthScale_px);
    const fx = target[0] - at[0], fy = target[1] - at[1];
    paths.forEach((j, k) => {
      const m = model.paths[j]!.move;
      logE[k] = -beta * ((m[0] - fx) ** 2 + (m[1] - fy) ** 2);
    });
  }
  return { paths, p: normaliseLogWeights(logE) };
}

export function createSpriteController(model: SpriteModel, options: Partial<SpriteOptions> = {}): SpriteController {
  const o: SpriteOptions = { ...defaultSpriteOptions(model.track), ...options };
  if (!(o.lengthScale_px > 0) || !(o.reach_px > 0)) throw new RangeError('sprite: the length scale and the reach must be positive');
  const fps = model.track.fps;
  let random: Random;
  let history: number[] = [];
  let current: number | null = null;
  let k = 0;
  let origin: [number, number] = [0, 0];
  const frame: SpriteFrame = { frame: 0, mirrored: false, x: 0, z: 0, path: 0, pathFrame: 0 };
  let count = 0;
  let target: [number, number] | null = null;
  let targetSince = 0;
  let pathsSince = 0;
  let reachedAt: number | null = null;
  let reachedPaths = 0;

  const restart = (seed: number) => {
    random = seededRandom(seed);
    history = [];
    current = null;
    k = 0;
    origin = [o.start[0], o.start[1]];
    count = 0;
    targetSince = 0;
    pathsSince = 0;
    reachedAt = null;
  };
  const where = (): [number, number] => {
    if (current === null) return [o.start[0], o.start[1]];
    const t = model.paths[current]!.track;
    return [origin[0] + t[t.length - 2]!, origin[1] + t[t.length - 1]!];
  };
  const beginNext = () => {
    const at = where();
    const row = spriteRow(model, current, at, target, o);
    current = row.paths[drawIndex(row.p, random)]!;
    origin = at;
    history.push(current);
    pathsSince++;
    // The first frame of a following path is the last one's end pose (the same state): skip it.
    k = history.length === 1 ? 0 : 1;
  };
  const distance = () => (target !== null && count > 0 ? Math.hypot(frame.x - target[0], frame.z - target[1]) : null);
  restart(o.seed);

  const c: SpriteController = {
    model,
    options: o,
    reset(seed = o.seed) { o.seed = seed; restart(seed); },
    setTarget(x, z = 0) {
      if (!Number.isFinite(x) || !Number.isFinite(z)) throw new RangeError(`sprite: the target must be finite numbers, got ${x}, ${z}`);
      if (z !== 0 && !model.depth) throw new RangeError('sprite: this recording never moves toward or away from the camera, so the sprite can only move along x (give z = 0)');
      target = [x, z];
      targetSince = count;
      pathsSince = history.length > 0 ? 1 : 0;
      reachedAt = null;
    },
    get target() { return target; },
    step() {
      if (model.paths.length === 0) throw new RangeError('sprite: the recording has no paths to walk on');
      if (current === null || k >= model.paths[current]!.frames.length) beginNext();
      const p = model.paths[current!]!;
      frame.frame = p.frames[k]!;
      frame.mirrored = p.mirrored;
      frame.x = origin[0] + p.track[2 * k]!;
      frame.z = origin[1] + p.track[2 * k + 1]!;
      frame.path = p.index;
      frame.pathFrame = k;
      k++;
      count++;
      if (target !== null && reachedAt === null && distance()! <= o.reach_px) { reachedAt = count - 1; reachedPaths = pathsSince; }
      return frame;
    },
    get frames() { return count; },
    played: () => history,
    currentRow() {
      const row = new Float64Array(model.paths.length);
      const r = spriteRow(model, current, where(), target, o);
      r.paths.forEach((j, i) => { row[j] = r.p[i]!; });
      return row;
    },
    status() {
      const d = distance();
      if (target === null) return { reached: false, timeToTarget_s: null, paths: history.length, distance_px: null, text: o.mode === 'random' ? 'random walk' : 'no target' };
      if (reachedAt !== null) {
        const t = (reachedAt - targetSince) / fps;
        return { reached: true, timeToTarget_s: t, paths: reachedPaths, distance_px: d, text: reachedText(t, reachedPaths) };
      }
      return { reached: false, timeToTarget_s: null, paths: pathsSince, distance_px: d, text: d === null ? 'ready' : `still walking (distance ${d.toFixed(0)} px)` };
    },
  };
  return c;
}

/** A walk recorded for drawing: every frame (recording frame, mirrored, x, z) and how it ended. */
export interface SpriteWalk {
  /** Recording frame index per played frame. */
  frames: Int32Array;
  mirrored: Uint8Array;
  /** x, z per played frame on the floor, pixels from the stage's origin. */
  xz: Float64Array;
  /** Path index per played frame. */
  path: Int32Array;
  played: number[];
  status: SpriteStatus;
}

/**
 * Steps the controller for at most `seconds`, or until the target is reached: the walk then ends
 * on the frame of the path under way that comes closest to the target (a body image has no
 * pose to come to rest in, so it stops where it arrives).
 */
export function recordSpriteWalk(c: SpriteController, seconds = 30): SpriteWalk {
  const max = Math.max(1, Math.floor(seconds * c.model.track.fps) + 1);
  const frames = new Int32Array(max), mirrored = new Uint8Array(max), path = new Int32Array(max);
  const xz = new Float64Array(2 * max);
  const off = (i: number) => Math.hypot(xz[2 * i]! - c.target![0], xz[2 * i + 1]! - c.target![1]);
  let n = 0;
  let best = -1;
  let status = c.status();
  let played = 0;
  while (n < max) {
    const f = c.step();
    frames[n] = f.frame; mirrored[n] = f.mirrored ? 1 : 0; path[n] = f.path;
    xz[2 * n] = f.x; xz[2 * n + 1] = f.z;
    n++;
    const s = c.status();
    if (s.reached) {
      if (best < 0) { status = s; played = c.played().length; }
      if (best < 0 || off(n - 1) < off(best)) best = n - 1;
      if (f.pathFrame === c.model.paths[f.path]!.frames.length - 1) break;
    }
  }
  if (best < 0) { status = c.status(); played = c.played().length; }
  const end = best < 0 ? n : best + 1;
  const d = c.target === null ? null : off(end - 1);
  return {
    frames: frames.slice(0, end), mirrored: mirrored.slice(0, end), xz: xz.slice(0, 2 * end), path: path.slice(0, end),
    played: [...c.played()].slice(0, played), status: { ...status, distance_px: d },
  };
}
