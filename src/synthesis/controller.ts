/**
 * The synthesis controller (docs/synthesis.md §6): a figure driven on a motion graph toward a
 * target, frame by frame, for a view or the command line. DOM-free: `step()` gives the next
 * frame's pose, and everything a view shows — the current path, P and its current row, the
 * trail, a status line — is read from it.
 *
 *   const c = createSynthesisController(model, { seed: 1 });
 *   c.reset([0, 0], 0);
 *   c.setTarget(0, 3);
 *   const frame = c.step();              // or c.advance(1 / 60) from an animation loop
 *   c.status().text;                     // "reached target in 4.2 s (7 paths)"
 */
import { seededRandom } from './random';
import { DEFAULT_MARKOV, MarkovWalk, transitionMatrix, type DriveMode, type MarkovOptions, type PlannedPath } from './markov';
import type { SynthesisModel } from './model';
import type { SynthesisPath } from './paths';
import { DEFAULT_PLAY, emptyFrame, PathPlayer, type PlayOptions, type SynthesisFrame } from './player';
import type { FloorPose } from './floor';

export interface ControllerOptions extends MarkovOptions, PlayOptions {
  seed: number;
  mode: DriveMode;
}

/** A path as played: which, with what turn, from which frame of the synthesized motion. */
export interface PlayedPath {
  path: SynthesisPath;
  /** Added steering turn, degrees. */
  turnDeg: number;
  /** Frame of the synthesized motion at which it starts (its first frame is the previous path's last). */
  startFrame: number;
  start: FloorPose;
  end: FloorPose;
}

export interface SynthesisStatus {
  reached: boolean;
  /** Seconds from the target being set to the figure coming within reach (null: not yet). */
  timeToTarget_s: number | null;
  /** Paths played (since the target was set) when it was reached, or so far. */
  paths: number;
  /** Distance of the root to the target now, metres (null without a target). */
  distance_m: number | null;
  text: string;
}

export interface SynthesisController {
  readonly model: SynthesisModel;
  readonly options: Readonly<ControllerOptions>;
  /** Starts over at floor point `start` facing `heading` (radians; 0 faces +z), with the seed's random numbers. */
  reset(start?: [number, number], heading?: number, seed?: number): void;
  setTarget(x: number, z: number): void;
  clearTarget(): void;
  readonly target: [number, number] | null;
  setMode(mode: DriveMode): void;
  /** The length scale ℓ of the Markov weights (β_m = 1/ℓ²), metres. */
  setLengthScale(metres: number): void;
  /** The next frame (a view copies what it keeps: the same object is reused). */
  step(): SynthesisFrame;
  /** Plays frames until `dt` seconds have passed; returns the last (null when dt covers no frame). */
  advance(dt: number): SynthesisFrame | null;
  /** Frames played since the reset, and their time. */
  readonly frames: number;
  readonly time_s: number;
  /** The path being played, or null before the first frame. */
  currentPath(): PlayedPath | null;
  played(): readonly PlayedPath[];
  /** Σ |added turn| over the paths played, degrees (0 with the pure controller). */
  addedTurnDeg(): number;
  /** P (n × n, row-major) where the figure will choose next: at the end of the current path. */
  transitionMatrix(): { n: number; P: Float64Array };
  /** Row of P of the current path: the probabilities of what follows it (length n). */
  currentRow(): Float64Array;
  /** x, z of the root at every frame played. */
  trail(): Float64Array;
  status(): SynthesisStatus;
}

/** The status line of a reached target: `reached target in 7.4 s (3 paths)`. */
export function reachedText(seconds: number, paths: number): string {
  return `reached target in ${seconds.toFixed(1)} s (${paths} path${paths === 1 ? '' : 's'})`;
}

export function createSynthesisController(model: SynthesisModel, options: Partial<ControllerOptions> = {}): SynthesisController {
  const opts: ControllerOptions = { seed: 1, mode: 'target', ...DEFAULT_MARKOV, ...DEFAULT_PLAY, ...options };
  const fps = model.source.clip.fps;
  let walk: MarkovWalk;
  let player: PathPlayer;
  let frame = emptyFrame(model);
  let count = 0;
  let history: PlayedPath[] = [];
  let trail = new Float64Array(1024);
  let target: [number, number] | null = null;
  let targetSince = 0;
  let pathsSince = 0;
  let reachedAt: number | null = null;
  let reachedPaths = 0;
  let start: FloorPose = { x: 0, z: 0, heading: 0 };

  const restart = (seed: number) => {
    walk = new MarkovWalk(model, seededRandom(seed), opts);
    walk.mode = opts.mode;
    walk.target = target;
    walk.reset(start);
    player = new PathPlayer(model, opts);
    frame = emptyFrame(model);
    count = 0;
    history = [];
    targetSince = 0;
    pathsSince = 0;
    reachedAt = null;
  };

  const beginNext = () => {
    // Plan from where the figure stands (a foot lock may have moved it off the plan).
    const at = player.placed();
    if (at) walk.pose = { ...walk.pose, x: at.x, z: at.z };
    const plan: PlannedPath = walk.next();
    player.begin(plan);
    history.push({ path: model.paths[plan.path]!, turnDeg: (plan.turn * 180) / Math.PI, startFrame: Math.max(0, count - 1), start: plan.start, end: plan.end });
    pathsSince++;
  };

  const distance = (): number | null => (target && count > 0 ? Math.hypot(frame.root[0]! - target[0], frame.root[2]! - target[1]) : null);

  restart(opts.seed);

  const c: SynthesisController = {
    model,
    options: opts,
    reset(at = [0, 0], heading = 0, seed = opts.seed) {
      start = { x: at[0], z: at[1], heading };
      opts.seed = seed;
      restart(seed);
    },
    setTarget(x, z) {
      if (!Number.isFinite(x) || !Number.isFinite(z)) throw new RangeError(`synthesis: the target must be two finite numbers, got ${x}, ${z}`);
      target = [x, z];
      walk.target = target;
      targetSince = count;
      pathsSince = history.length > 0 ? 1 : 0;
      reachedAt = null;
    },
    clearTarget() {
      target = null;
      walk.target = null;
      reachedAt = null;
    },
    get target() { return target; },
    setMode(mode) { opts.mode = mode; walk.mode = mode; },
    setLengthScale(metres) {
      if (!(metres > 0)) throw new RangeError(`synthesis: the length scale must be positive, got ${metres}`);
      opts.lengthScale_m = metres;
      walk.options = { ...walk.options, lengthScale_m: metres };
    },
    step() {
      if (model.paths.length === 0) throw new RangeError('synthesis: the model has no paths to walk on');
      if (history.length === 0) beginNext();
      while (!player.nextFrame(frame)) beginNext();
      if (count * 2 + 2 > trail.length) { const t = new Float64Array(trail.length * 2); t.set(trail); trail = t; }
      trail[2 * count] = frame.root[0]!;
      trail[2 * count + 1] = frame.root[2]!;
      count++;
      if (target && reachedAt === null) {
        const d = distance()!;
        if (d <= opts.reach_m) { reachedAt = count - 1; reachedPaths = pathsSince; }
      }
      return frame;
    },
    advance(dt) {
      const until = Math.floor((count / fps + dt) * fps + 1e-9);
      let last: SynthesisFrame | null = null;
      while (count < until) last = c.step();
      return last;
    },
    get frames() { return count; },
    get time_s() { return count > 0 ? (count - 1) / fps : 0; },
    currentPath: () => history[history.length - 1] ?? null,
    played: () => history,
    addedTurnDeg: () => history.reduce((s, p) => s + Math.abs(p.turnDeg), 0),
    transitionMatrix() {
      return { n: model.paths.length, P: transitionMatrix(model, walk.situation(), walk.options) };
    },
    currentRow() {
      const row = new Float64Array(model.paths.length);
      const r = walk.row();
      r.paths.forEach((j, k) => { row[j] = r.p[k]!; });
      return row;
    },
    trail: () => trail.slice(0, 2 * count),
    status() {
      const d = distance();
      if (!target) return { reached: false, timeToTarget_s: null, paths: history.length, distance_m: null, text: opts.mode === 'random' ? 'random walk' : 'no target' };
      if (reachedAt !== null) {
        const t = (reachedAt - targetSince) / fps;
        return { reached: true, timeToTarget_s: t, paths: reachedPaths, distance_m: d, text: reachedText(t, reachedPaths) };
      }
      return { reached: false, timeToTarget_s: null, paths: pathsSince, distance_m: d, text: d === null ? 'ready' : `still walking (distance ${d.toFixed(1)} m)` };
    },
  };
  return c;
}
