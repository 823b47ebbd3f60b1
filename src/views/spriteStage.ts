/**
 * "Drive a sprite" (docs/synthesis.md §10, the thesis's Figure 82): after a camera recording's
 * motion graph is read, its body images — the centred masks — are walked on that graph toward a
 * target on a 2D floor, moved by the recording's track: the centroid's column across, the feet's
 * row in depth. The walk is src/synthesis/sprite.ts's; this view only draws it (the stage is the
 * floor as the camera saw it, three pictures wide: the sprite stands with its feet on its floor
 * point, its trail x(t) in blue, the target in red) and reads the form and clicks.
 *
 * The section root (`data-testid="sprite-panel"`) carries data-state (idle, walking, done,
 * stopped), data-sprite-x, data-sprite-z (where it stands on the floor, pixels from the start:
 * right, away from the camera), data-sprite-y (−z: its feet's row, pixels down from the start's),
 * data-target-x, data-target-z, data-depth (whether the recording moves in depth), data-reached,
 * data-paths and data-frame (the recording frame shown).
 */
import { feetBelowCentroid, gridSpecFor } from '../camera/grid';
import type { MaskSession } from '../camera/session';
import type { MotionGraph } from '../graph/types';
import {
  buildSpriteModel, createSpriteController, defaultSpriteOptions, recordSpriteWalk,
  type SpriteModel, type SpriteWalk,
} from '../synthesis/sprite';

export interface SpriteStage {
  readonly element: HTMLElement;
  /** The recording and its motion graph (graph frame f is recording frame f − 1), on a picture of this size. */
  setRecording(session: MaskSession, graph: MotionGraph, picture: { width: number; height: number }): void;
  /** The recording is gone (a new source or background): the section is hidden until a graph is read again. */
  clear(): void;
  destroy(): void;
}

/** The stage spans this many picture widths, centred on the origin. */
const STAGE_WIDTHS = 3;
const CANVAS_WIDTH = 720;

interface Shown {
  session: MaskSession;
  model: SpriteModel;
  width: number;
  height: number;
  /** Source pixels per grid cell, and cells per side. */
  cell: number;
  size: number;
  /** The picture row (source pixels) of the start's floor point z = 0: the recording's mean feet row. */
  foot0: number;
  /** Per recorded frame, how far below its centroid the body image's feet are (source pixels). */
  below: Float64Array;
  frames: number;
}

export function mountSpriteStage(host: HTMLElement): SpriteStage {
  host.dataset.testid = 'sprite-panel';
  host.classList.add('sprite-panel');
  host.hidden = true;
  host.innerHTML = `
    <h3 class="sprite-title" id="sprite-title">Drive a sprite <span class="muted">(the body images walked on the motion graph)</span></h3>
    <form class="drive-form" data-testid="sprite-target" aria-labelledby="sprite-title" novalidate>
      <label title="Pixels of the camera picture, right (+) or left (−) of where the sprite starts">target x (px) <input name="x" inputmode="decimal" size="6" data-testid="sprite-x"></label>
      <label title="Depth in pixels of the picture: how far the feet go up (+, away from the camera) or down (−, nearer) from where the sprite starts">z (px, + away) <input name="z" inputmode="decimal" size="5" value="0" data-testid="sprite-z"></label>
      <label title="Length scale ℓ of the Markov weights, β_m = 1/ℓ²">β_m length (px) <input name="lengthScale" inputmode="decimal" size="5" data-testid="sprite-beta"></label>
      <label>seed <input name="seed" inputmode="numeric" size="4" value="1" data-testid="sprite-seed"></label>
      <label class="check"><input type="checkbox" name="random" data-testid="sprite-random"> random walk</label>
      <label title="How fast the walk is played: 1× is the recording's own rate">speed
        <select name="speed" data-testid="sprite-speed"><option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option><option value="8">8×</option></select></label>
      <button type="submit" class="primary" data-testid="sprite-go">Go</button>
      <button type="button" data-testid="sprite-stop" disabled>Stop</button>
    </form>
    <p class="drive-status" data-testid="sprite-status" role="status" aria-live="polite"></p>
    <canvas class="sprite-canvas" data-testid="sprite-canvas" width="${CANVAS_WIDTH}" height="180"
      aria-label="The stage: click it to send the sprite there" title="Click the stage to send the sprite there"></canvas>`;
  const form = host.querySelector<HTMLFormElement>('form')!;
  const field = (name: string) => form.elements.namedItem(name) as HTMLInputElement;
  const status = host.querySelector<HTMLParagraphElement>('[data-testid="sprite-status"]')!;
  const go = host.querySelector<HTMLButtonElement>('[data-testid="sprite-go"]')!;
  const stopBtn = host.querySelector<HTMLButtonElement>('[data-testid="sprite-stop"]')!;
  const canvas = host.querySelector<HTMLCanvasElement>('canvas')!;
  const ctx = canvas.getContext('2d')!;
  const tile = document.createElement('canvas');
  const tileCtx = tile.getContext('2d')!;

  let shown: Shown | null = null;
  let target: [number, number] | null = null;
  /** Where the sprite stands on the floor (x, z; pixels from the origin) and which body image it shows. */
  let at: [number, number] = [0, 0];
  let image = { frame: -1, mirrored: false };
  let trail: number[] = [];
  let raf = 0;

  const setState = (s: string) => { host.dataset.state = s; go.disabled = s === 'walking'; stopBtn.disabled = s !== 'walking'; };
  const half = () => (shown ? (STAGE_WIDTHS * shown.width) / 2 : 0);
  /** The depths a target may have: the feet's row anywhere in the picture (none without depth motion). */
  const depths = (): [number, number] => (shown && shown.model.depth ? [shown.foot0 - shown.height, shown.foot0] : [0, 0]);
  const distance = (): number | null => (target === null ? null : Math.hypot(at[0] - target[0], at[1] - target[1]));

  function draw(): void {
    const s = shown;
    if (!s) return;
    const scale = canvas.width / (STAGE_WIDTHS * s.width);
    const X = (x: number) => (x + half()) * scale;
    /** Screen row of the floor point at depth z (up the picture is away from the camera). */
    const Z = (z: number) => (s.foot0 - z) * scale;
    ctx.fillStyle = '#f4f2ee';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    // The floor: with depth motion all of the picture's rows (the sprite's feet may stand on any),
    // with faint lines of equal depth; without, the line under the start's feet and below it.
    const floorTop = s.model.depth ? 0 : Z(0);
    ctx.fillStyle = '#ddd6c8';
    ctx.fillRect(0, floorTop, canvas.width, canvas.height - floorTop);
    if (s.model.depth) {
      ctx.strokeStyle = '#cfc6b4';
      ctx.lineWidth = 1;
      for (let r = 1; r < 8; r++) { ctx.beginPath(); ctx.moveTo(0, (r * canvas.height) / 8); ctx.lineTo(canvas.width, (r * canvas.height) / 8); ctx.stroke(); }
    }
    // The picture the camera saw, outlined: the stage's middle third.
    ctx.strokeStyle = '#bbb';
    ctx.setLineDash([4, 4]);
    ctx.strokeRect(X(-s.width / 2), 0.5, s.width * scale, s.height * scale - 1);
    ctx.setLineDash([]);
    if (target !== null) {
      ctx.strokeStyle = '#d33';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.ellipse(X(target[0]), Z(target[1]), 9, 4, 0, 0, 2 * Math.PI);
      ctx.moveTo(X(target[0]), Z(target[1]));
      ctx.lineTo(X(target[0]), Z(target[1]) - 40);
      ctx.stroke();
    }
    // The trail of where it stood: its floor points.
    if (trail.length >= 4) {
      ctx.strokeStyle = '#2f6fdc';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(X(trail[0]!), Z(trail[1]!));
      for (let k = 2; k < trail.length; k += 2) ctx.lineTo(X(trail[k]!), Z(trail[k + 1]!));
      ctx.stroke();
    }
    if (image.frame >= 0 && image.frame < s.session.length) {
      const g = s.session.grid(image.frame);
      const n = s.size;
      const img = tileCtx.createImageData(n, n);
      for (let j = 0; j < n; j++) {
        for (let i = 0; i < n; i++) {
          // A mirrored body image is the mask flipped about its centroid (the grid's middle).
          if (!g[j * n + (image.mirrored ? n - 1 - i : i)]) continue;
          const q = (j * n + i) * 4;
          img.data[q] = 40; img.data[q + 1] = 48; img.data[q + 2] = 70; img.data[q + 3] = 255;
        }
      }
      tileCtx.putImageData(img, 0, 0);
      const side = n * s.cell * scale;
      ctx.imageSmoothingEnabled = false;
      // The body image's centroid stands above its feet, which stand on the floor point.
      const below = s.below[image.frame]!;
      ctx.drawImage(tile, X(at[0]) - side / 2, Z(at[1]) - (Number.isFinite(below) ? below : 0) * scale - side / 2, side, side);
    }
    host.dataset.spriteX = at[0].toFixed(2);
    host.dataset.spriteZ = at[1].toFixed(2);
    host.dataset.spriteY = (at[1] === 0 ? 0 : -at[1]).toFixed(2);
    host.dataset.frame = String(image.frame);
    if (target !== null) { host.dataset.targetX = String(target[0]); host.dataset.targetZ = String(target[1]); } else { delete host.dataset.targetX; delete host.dataset.targetZ; }
  }

  function stop(text?: string): void {
    if (raf) cancelAnimationFrame(raf);
    raf = 0;
    if (text !== undefined) { status.textContent = text; setState('stopped'); }
  }

  /** Plays a recorded walk at the recording's rate; the status and data-reached at its end. */
  function play(w: SpriteWalk, fps: number): void {
    stop();
    setState('walking');
    delete host.dataset.reached;
    const t0 = performance.now();
    // The walk is computed whole before it plays: the speed only changes how fast it is shown.
    const speed = Number((form.elements.namedItem('speed') as HTMLSelectElement).value) || 1;
    let shownUpTo = -1;
    const n = w.frames.length;
    const tick = () => {
      const k = Math.min(n - 1, Math.floor(((performance.now() - t0) / 1000) * fps * speed));
      for (let i = shownUpTo + 1; i <= k; i++) trail.push(w.xz[2 * i]!, w.xz[2 * i + 1]!);
      shownUpTo = k;
      at = [w.xz[2 * k]!, w.xz[2 * k + 1]!];
      image = { frame: w.frames[k]!, mirrored: w.mirrored[k] === 1 };
      draw();
      if (k < n - 1) {
        const d = distance();
        status.textContent = d === null ? 'walking at random…' : `walking… (distance ${d.toFixed(0)} px)`;
        raf = requestAnimationFrame(tick);
        return;
      }
      raf = 0;
      status.textContent = w.status.text;
      host.dataset.reached = String(w.status.reached);
      host.dataset.paths = String(w.played.length);
      setState('done');
    };
    raf = requestAnimationFrame(tick);
  }

  function run(x: number | null, z: number): void {
    const s = shown;
    if (!s) return;
    if (s.session.length < s.frames) { status.textContent = 'The recording changed since its motion graph was read: read the graph again.'; return; }
    const random = field('random').checked;
    const lengthScale = Number(field('lengthScale').value);
    const seed = Number(field('seed').value);
    for (const n of ['x', 'z', 'lengthScale', 'seed']) field(n).removeAttribute('aria-invalid');
    const refuse = (name: string, text: string) => { field(name).setAttribute('aria-invalid', 'true'); field(name).focus(); status.textContent = text; };
    const lim = half();
    if (!random && (x === null || !Number.isFinite(x) || Math.abs(x) > lim)) { refuse('x', `target x expects a number of pixels between ${-lim.toFixed(0)} and ${lim.toFixed(0)}`); return; }
    const [near, far] = depths();
    if (!random && !s.model.depth && z !== 0) { refuse('z', 'this recording never moves toward or away from the camera: the sprite can only move along x (z = 0)'); return; }
    if (!random && (!Number.isFinite(z) || z < near || z > far)) { refuse('z', `z expects a number of pixels between ${near.toFixed(0)} and ${far.toFixed(0)}`); return; }
    if (!(lengthScale > 0) || !Number.isFinite(lengthScale)) { refuse('lengthScale', 'β_m length expects a positive number of pixels'); return; }
    if (!Number.isInteger(seed) || seed < 0) { refuse('seed', 'seed expects a whole number ≥ 0'); return; }
    target = random ? null : [x!, z];
    const c = createSpriteController(s.model, { seed, lengthScale_px: lengthScale, mode: random ? 'random' : 'target', start: at });
    if (target !== null) c.setTarget(target[0], target[1]);
    trail = [at[0], at[1]];
    play(recordSpriteWalk(c, 30), s.model.track.fps);
  }

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    const v = field('x').value.trim();
    const z = field('z').value.trim();
    run(v === '' ? null : Number(v), z === '' ? 0 : Number(z));
  });
  stopBtn.addEventListener('click', () => {
    const d = distance();
    stop(d === null ? 'stopped' : `stopped (distance ${d.toFixed(0)} px)`);
    host.dataset.reached = String(d !== null && shown !== null && d <= defaultSpriteOptions(shown.model.track).reach_px);
  });
  canvas.addEventListener('click', (e) => {
    if (!shown || host.dataset.state === 'walking') return;
    const r = canvas.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * STAGE_WIDTHS * shown.width - half();
    // The clicked row is a floor point's depth; without depth motion only x counts.
    const [near, far] = depths();
    const z = Math.min(far, Math.max(near, Math.round(shown.foot0 - ((e.clientY - r.top) / r.height) * shown.height)));
    field('x').value = x.toFixed(0);
    field('z').value = String(z);
    field('random').checked = false;
    run(Math.round(x), z);
  });

  return {
    element: host,
    setRecording(session, graph, picture) {
      stop();
      const n = session.length;
      const spec = gridSpecFor(picture.width, picture.height, session.gridSize);
      const cx = new Float64Array(n), cy = new Float64Array(n), foot = new Float64Array(n), below = new Float64Array(n);
      let sumFoot = 0, seen = 0, first = -1;
      for (let f = 0; f < n; f++) {
        const info = session.frame(f);
        below[f] = info.area > 0 ? feetBelowCentroid(session.grid(f), spec) : NaN;
        const ok = info.area > 0 && Number.isFinite(info.cx) && Number.isFinite(info.cy) && Number.isFinite(below[f]!);
        cx[f] = ok ? info.cx : NaN;
        cy[f] = ok ? info.cy : NaN;
        // Where the feet meet the floor in the picture: the depth coordinate (docs/synthesis.md §10).
        foot[f] = ok ? info.cy + below[f]! : NaN;
        if (ok) { sumFoot += foot[f]!; seen++; if (first < 0) first = f; }
      }
      host.hidden = false;
      target = null;
      at = [0, 0];
      trail = [];
      delete host.dataset.reached;
      let model: SpriteModel;
      try {
        model = buildSpriteModel(graph, { cx, cy, foot, fps: session.fps(), width: picture.width });
      } catch (e) {
        shown = null;
        status.textContent = `The sprite cannot be driven: ${e instanceof Error ? e.message : String(e)}`;
        setState('idle');
        go.disabled = true;
        return;
      }
      const size = session.gridSize;
      tile.width = tile.height = size;
      shown = { session, model, width: picture.width, height: picture.height, cell: spec.cell, size, foot0: seen ? sumFoot / seen : (5 * picture.height) / 6, below, frames: n };
      host.dataset.depth = String(model.depth);
      field('z').disabled = !model.depth;
      field('z').value = '0';
      canvas.height = Math.round((CANVAS_WIDTH * picture.height) / (STAGE_WIDTHS * picture.width));
      const d = defaultSpriteOptions(model.track);
      if (!field('lengthScale').value) field('lengthScale').value = d.lengthScale_px.toFixed(0);
      if (!field('x').value) field('x').value = String(Math.round(picture.width / 2));
      image = { frame: model.paths[0]?.frames[0] ?? first, mirrored: false };
      draw();
      setState('idle');
      if (model.paths.length === 0) {
        go.disabled = true;
        status.textContent = 'The sprite cannot be driven: no path of this graph can follow another in a cycle (record a movement repeated a few times).';
        return;
      }
      status.textContent = `Ready: ${model.paths.length} paths${model.pruned ? ` (${model.pruned} left out: the walk could not come back from them)` : ''}. Type a target or click the stage.`
        + (model.depth ? '' : ' This recording never moves toward or away from the camera: the sprite can only move along x.');
    },
    clear() {
      stop();
      shown = null;
      host.hidden = true;
      setState('idle');
    },
    destroy() {
      stop();
      host.innerHTML = '';
    },
  };
}
