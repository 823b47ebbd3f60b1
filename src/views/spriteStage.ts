/**
 * "Drive a sprite" (docs/synthesis.md §10, the thesis's Figure 82): after a camera recording's
 * motion graph is read, its body images — the centred masks — are walked on that graph toward a
 * target on a 2D stage, moved by the recording's centroid track. The walk is
 * src/synthesis/sprite.ts's; this view only draws it (the sprite, its trail x(t) in blue, the
 * target in red) and reads the form and clicks.
 *
 * The section root (`data-testid="sprite-panel"`) carries data-state (idle, walking, done,
 * stopped), data-sprite-x, data-sprite-y (the centroid, pixels from the stage's origin),
 * data-target-x, data-reached, data-paths and data-frame (the recording frame shown).
 */
import { gridSpecFor } from '../camera/grid';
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
  /** Screen height (source pixels) of the stage's floor line y = 0: the recording's mean centroid height. */
  y0: number;
  /** Below the centroid to the feet, source pixels (the lowest mask row of the first body image). */
  feet: number;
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
  let target: number | null = null;
  /** Where the sprite stands (pixels from the origin) and which body image it shows. */
  let at: [number, number] = [0, 0];
  let image = { frame: -1, mirrored: false };
  let trail: number[] = [];
  let raf = 0;

  const setState = (s: string) => { host.dataset.state = s; go.disabled = s === 'walking'; stopBtn.disabled = s !== 'walking'; };
  const half = () => (shown ? (STAGE_WIDTHS * shown.width) / 2 : 0);

  function draw(): void {
    const s = shown;
    if (!s) return;
    const scale = canvas.width / (STAGE_WIDTHS * s.width);
    const X = (x: number) => (x + half()) * scale;
    const Y = (y: number) => (s.y0 + y) * scale;
    ctx.fillStyle = '#f4f2ee';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    // The floor: where the sprite's feet stand at y = 0.
    const floorY = Y(s.feet);
    ctx.fillStyle = '#ddd6c8';
    ctx.fillRect(0, floorY, canvas.width, canvas.height - floorY);
    // The picture the camera saw, outlined: the stage's middle third.
    ctx.strokeStyle = '#bbb';
    ctx.setLineDash([4, 4]);
    ctx.strokeRect(X(-s.width / 2), 0.5, s.width * scale, s.height * scale - 1);
    ctx.setLineDash([]);
    if (target !== null) {
      ctx.strokeStyle = '#d33';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.ellipse(X(target), floorY, 9, 4, 0, 0, 2 * Math.PI);
      ctx.moveTo(X(target), floorY);
      ctx.lineTo(X(target), floorY - 40);
      ctx.stroke();
    }
    if (trail.length >= 4) {
      ctx.strokeStyle = '#2f6fdc';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(X(trail[0]!), Y(trail[1]!));
      for (let k = 2; k < trail.length; k += 2) ctx.lineTo(X(trail[k]!), Y(trail[k + 1]!));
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
      ctx.drawImage(tile, X(at[0]) - side / 2, Y(at[1]) - side / 2, side, side);
    }
    host.dataset.spriteX = at[0].toFixed(2);
    host.dataset.spriteY = at[1].toFixed(2);
    host.dataset.frame = String(image.frame);
    if (target !== null) host.dataset.targetX = String(target); else delete host.dataset.targetX;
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
      for (let i = shownUpTo + 1; i <= k; i++) trail.push(w.xy[2 * i]!, w.xy[2 * i + 1]!);
      shownUpTo = k;
      at = [w.xy[2 * k]!, w.xy[2 * k + 1]!];
      image = { frame: w.frames[k]!, mirrored: w.mirrored[k] === 1 };
      draw();
      if (k < n - 1) {
        const d = target === null ? null : Math.abs(at[0] - target);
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

  function run(x: number | null): void {
    const s = shown;
    if (!s) return;
    if (s.session.length < s.frames) { status.textContent = 'The recording changed since its motion graph was read: read the graph again.'; return; }
    const random = field('random').checked;
    const lengthScale = Number(field('lengthScale').value);
    const seed = Number(field('seed').value);
    for (const n of ['x', 'lengthScale', 'seed']) field(n).removeAttribute('aria-invalid');
    const refuse = (name: string, text: string) => { field(name).setAttribute('aria-invalid', 'true'); field(name).focus(); status.textContent = text; };
    const lim = half();
    if (!random && (x === null || !Number.isFinite(x) || Math.abs(x) > lim)) { refuse('x', `target x expects a number of pixels between ${-lim.toFixed(0)} and ${lim.toFixed(0)}`); return; }
    if (!(lengthScale > 0) || !Number.isFinite(lengthScale)) { refuse('lengthScale', 'β_m length expects a positive number of pixels'); return; }
    if (!Number.isInteger(seed) || seed < 0) { refuse('seed', 'seed expects a whole number ≥ 0'); return; }
    target = random ? null : x;
    const c = createSpriteController(s.model, { seed, lengthScale_px: lengthScale, mode: random ? 'random' : 'target', start: at });
    if (target !== null) c.setTarget(target);
    trail = [at[0], at[1]];
    play(recordSpriteWalk(c, 30), s.model.track.fps);
  }

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    const v = field('x').value.trim();
    run(v === '' ? null : Number(v));
  });
  stopBtn.addEventListener('click', () => {
    const d = target === null ? null : Math.abs(at[0] - target);
    stop(d === null ? 'stopped' : `stopped (distance ${d.toFixed(0)} px)`);
    host.dataset.reached = String(d !== null && shown !== null && d <= defaultSpriteOptions(shown.model.track).reach_px);
  });
  canvas.addEventListener('click', (e) => {
    if (!shown || host.dataset.state === 'walking') return;
    const r = canvas.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * STAGE_WIDTHS * shown.width - half();
    field('x').value = x.toFixed(0);
    field('random').checked = false;
    run(Math.round(x));
  });

  return {
    element: host,
    setRecording(session, graph, picture) {
      stop();
      const n = session.length;
      const cx = new Float64Array(n), cy = new Float64Array(n);
      let sumY = 0, seen = 0, first = -1;
      for (let f = 0; f < n; f++) {
        const info = session.frame(f);
        const ok = info.area > 0 && Number.isFinite(info.cx) && Number.isFinite(info.cy);
        cx[f] = ok ? info.cx : NaN;
        cy[f] = ok ? info.cy : NaN;
        if (ok) { sumY += info.cy; seen++; if (first < 0) first = f; }
      }
      host.hidden = false;
      target = null;
      at = [0, 0];
      trail = [];
      delete host.dataset.reached;
      let model: SpriteModel;
      try {
        model = buildSpriteModel(graph, { cx, cy, fps: session.fps(), width: picture.width });
      } catch (e) {
        shown = null;
        status.textContent = `The sprite cannot be driven: ${e instanceof Error ? e.message : String(e)}`;
        setState('idle');
        go.disabled = true;
        return;
      }
      const spec = gridSpecFor(picture.width, picture.height, session.gridSize);
      const size = session.gridSize;
      tile.width = tile.height = size;
      let feet = picture.height / 3;
      if (first >= 0) {
        const g = session.grid(first);
        for (let j = size - 1; j >= 0; j--) if (g.subarray(j * size, (j + 1) * size).some((v) => v)) { feet = (j + 1 - size / 2) * spec.cell; break; }
      }
      shown = { session, model, width: picture.width, height: picture.height, cell: spec.cell, size, y0: seen ? sumY / seen : picture.height / 2, feet, frames: n };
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
      status.textContent = `Ready: ${model.paths.length} paths${model.pruned ? ` (${model.pruned} left out: the walk could not come back from them)` : ''}. Type a target or click the stage.`;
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
