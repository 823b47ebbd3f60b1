/**
 * The Z/Z* triangle (docs/conventions.md §5): d3 axes over a canvas, rotated 45°
 * with the identity axis at the bottom and time to the right. Generic over where the values
 * come from:
 *
 *   const view = mountTriangle(container, { title: 'Z/Z* plot' });
 *   view.setSource({
 *     n: 1316, fps: 120, kind: 'distance', label: '135_04',
 *     tile: (req, signal) => pool.compute(req, { signal }).then((r) => ({ a: r.D, b: r.Dstar, rows: r.rows, cols: r.cols })),
 *   });
 *   view.on('hover', (h) => …);     // { i, j, z, zStar, a, b } | null
 *   view.on('pick', ({ i, j }) => …);  // a click on a cell
 *   view.setCursor(frame);
 *
 * kind 'distance': a = D, b = D* in [0, 1]; shown as Z = exp(−βD) with β from the θ½ control
 * (auto by default), applied at draw time: changing it never asks the source again.
 * kind 'similarity': a = Z, b = Z* already in [0, 1] (body images, chapter 4); no β.
 *
 * Only what is visible is computed, at screen resolution: an overview of the whole triangle
 * first, then, when zoomed, the visible window tile by tile (nearest the middle first) down to
 * single frames. Requests that leave the screen are cancelled. The tile scheduler decides
 * what to fetch and keep (docs/triangle-plot.md §2); this view draws and handles input.
 */
import { axisBottom, axisLeft, axisTop, scaleLinear, select } from 'd3';
import type { TileRequest } from '../similarity/tile';
import { encodeNpy } from '../similarity/npy';
import { autoSensitivity, autoThetaRequest, betaFromThetaHalf } from '../similarity/sensitivity';
import { ColourLut, colourValues, legendColour, type Channels } from '../similarity/colour';
import type { TriangleSource } from '../similarity/source';
import {
  cellAt, cellCentre, clampViewport, fitViewport, pairTransform, panBy, resizeViewport, spanCorners, toScreen,
  visibleFrames, visibleRange, zoomAt, type Viewport,
} from '../similarity/triangleGeometry';
import { screenOverviewStep, targetStep } from '../similarity/tilePyramid';
import { TileScheduler, type CachedTile } from '../similarity/tileScheduler';
import { downloadBlob } from './download';
import { PLOT_MARGIN, spanPath, visiblePolyline } from './plotOverlay';

export interface TriangleOptions {
  /** Heading shown over the toolbar (omit for none). */
  title?: string;
  /** Show the colour legend (default true). */
  legend?: boolean;
  /** Plot height as a fraction of its width (default ½, the triangle's own shape). */
  aspect?: number;
  /**
   * Cap on the plot height in CSS pixels (default none). A capped plot narrows to the
   * triangle's own shape, so at fit view its axis spans the clip and nothing else.
   */
  maxHeight?: number;
  /** What the read-out says before anything is hovered (default: the figure takes both poses). */
  hoverHint?: string;
}

export interface HoverInfo {
  i: number;
  j: number;
  /** Raw values at (i, j): D and D* (or Z and Z*). NaN until known. */
  a: number;
  b: number;
  z: number;
  zStar: number;
}

export interface TriangleEvents {
  hover: HoverInfo | null;
  pick: { i: number; j: number };
  /** The time window on screen, frames [from, to), and the viewport. */
  view: { from: number; to: number; viewport: Viewport };
  /** The whole triangle has been computed at screen resolution. */
  ready: { ms: number; n: number };
  /** Fraction of the overview computed. */
  progress: number;
  /** θ½ in use (degrees) and whether it came from the auto rule. */
  theta: { degrees: number; auto: boolean };
  error: Error;
}

export interface TriangleView {
  readonly element: HTMLElement;
  setSource(source: TriangleSource | null): void;
  /** The time cursor (a frame), drawn as the V of the cells that involve it. */
  setCursor(frame: number | null): void;
  /** A highlighted span [from, to): its own sub-triangle is outlined. */
  setSelection(sel: { from: number; to: number } | null): void;
  /** An externally hovered pair (e.g. from another view), or null. */
  setHover(cell: { i: number; j: number } | null): void;
  setChannels(c: Channels): void;
  /** θ½ in degrees, or 'auto' (the median rule of src/similarity/sensitivity.ts). */
  setThetaHalf(t: number | 'auto'): void;
  zoomBy(factor: number): void;
  resetZoom(): void;
  /** Shows frames [from, to) across the plot. */
  showRange(from: number, to: number): void;
  exportPng(): Promise<void>;
  /** D and D* of the visible range as .npy: subsampled like the view, or at every frame. */
  exportNpy(full?: boolean): Promise<void>;
  on<K extends keyof TriangleEvents>(event: K, fn: (e: TriangleEvents[K]) => void): () => void;
  destroy(): void;
}

const MARGIN = PLOT_MARGIN;
/** Cells per exported array at most (~64 MB of float32). */
const NPY_MAX_CELLS = 16e6;

/** A cached tile's bitmap, coloured under one colour version. */
interface TileBitmap { canvas: HTMLCanvasElement; colourVersion: number }

let uid = 0;

export function mountTriangle(container: HTMLElement, options: TriangleOptions = {}): TriangleView {
  const id = `tri${++uid}`;
  const aspect = options.aspect ?? 0.5;
  const root = document.createElement('div');
  root.className = 'tri';
  root.innerHTML = `
    ${options.title ? `<h2 class="panel-title">${options.title}</h2>` : ''}
    <div class="tri-toolbar" role="toolbar" aria-label="Plot controls">
      <div class="seg" role="radiogroup" aria-label="Channels">
        <label><input type="radio" name="${id}-ch" value="Z" data-testid="channel-z"><span>Z</span></label>
        <label><input type="radio" name="${id}-ch" value="Zstar" data-testid="channel-zstar"><span>Z*</span></label>
        <label><input type="radio" name="${id}-ch" value="both" data-testid="channel-both" checked><span>both</span></label>
      </div>
      <div class="theta">
        <label for="${id}-theta" title="The joint-angle difference at which Z = ½">θ½</label>
        <input id="${id}-theta" type="range" min="1" max="60" step="0.5" value="15" data-testid="theta">
        <output for="${id}-theta" data-testid="theta-value">15°</output>
        <label class="check"><input type="checkbox" data-testid="theta-auto" checked> auto</label>
      </div>
      <div class="zoom" role="group" aria-label="Zoom">
        <button type="button" data-act="in" data-testid="zoom-in" aria-label="Zoom in" title="Zoom in (+)">+</button>
        <button type="button" data-act="out" data-testid="zoom-out" aria-label="Zoom out" title="Zoom out (−)">−</button>
        <button type="button" data-act="reset" data-testid="zoom-reset" title="Whole clip (0)">fit</button>
      </div>
      <div class="export" role="group" aria-label="Export">
        <button type="button" data-act="png" data-testid="export-png" title="The plot as shown, as PNG">PNG</button>
        <button type="button" data-act="npy" data-testid="export-npy" title="D and D* of the visible range, as NumPy .npy">NPY</button>
        <button type="button" data-act="npy-full" data-testid="export-npy-full" title="D and D* of the visible range at every frame" hidden>NPY, every frame</button>
        <span class="npy-note muted" data-testid="npy-note" hidden></span>
      </div>
    </div>
    <div class="tri-body">
      <div class="tri-plot" tabindex="0" role="img" data-testid="triangle" aria-roledescription="similarity plot">
        <canvas class="tri-canvas" data-testid="triangle-canvas"></canvas>
        <svg class="tri-overlay" aria-hidden="true"></svg>
        <svg class="tri-overlay tri-marks" aria-hidden="true"></svg>
      </div>
      <div class="tri-side">
        <div class="tri-readout" data-testid="hover-readout" aria-live="polite"></div>
        <figure class="tri-legend" aria-label="Colour legend">
          <canvas width="96" height="96"></canvas>
          <figcaption>→ Z (red) &nbsp; ↑ Z* (cyan)</figcaption>
          <ul class="lg-keys">
            <li><i style="background:#fff"></i>both: repeated and mirrored</li>
            <li><i style="background:#f00"></i>Z: a pose repeated</li>
            <li><i style="background:#0ff"></i>Z*: a mirrored pose</li>
            <li><i style="background:#000"></i>neither</li>
          </ul>
        </figure>
      </div>
    </div>`;
  container.appendChild(root);

  const plot = root.querySelector<HTMLDivElement>('.tri-plot')!;
  const canvas = root.querySelector<HTMLCanvasElement>('.tri-canvas')!;
  const ctx = canvas.getContext('2d', { alpha: false })!;
  // Axes and the marks that move every frame (cursor, hover) are separate layers, so playback
  // repaints a few lines, not the axes.
  const svg = select(root.querySelector<SVGSVGElement>('.tri-overlay')!);
  const marksSvg = select(root.querySelector<SVGSVGElement>('.tri-marks')!);
  const readout = root.querySelector<HTMLDivElement>('.tri-readout')!;
  const thetaInput = root.querySelector<HTMLInputElement>('[data-testid="theta"]')!;
  const thetaOut = root.querySelector<HTMLOutputElement>('[data-testid="theta-value"]')!;
  const thetaAuto = root.querySelector<HTMLInputElement>('[data-testid="theta-auto"]')!;
  const legendCanvas = root.querySelector<HTMLCanvasElement>('.tri-legend canvas')!;
  const npyNote = root.querySelector<HTMLElement>('[data-testid="npy-note"]')!;
  const npyFull = root.querySelector<HTMLButtonElement>('[data-testid="export-npy-full"]')!;
  if (options.legend === false) root.querySelector<HTMLElement>('.tri-legend')!.hidden = true;

  const gAxisTop = svg.append('g').attr('class', 'axis axis-frames');
  const gAxisBottom = svg.append('g').attr('class', 'axis axis-seconds');
  const gAxisLeft = svg.append('g').attr('class', 'axis axis-lag');
  const labels = svg.append('g').attr('class', 'axis-labels');
  labels.append('text').attr('class', 'lbl-bottom').text('time (s)');
  labels.append('text').attr('class', 'lbl-top').text('frame');
  labels.append('text').attr('class', 'lbl-left').text('lag (s)');
  const clipRect = marksSvg.append('defs').append('clipPath').attr('id', `${id}-clip`).append('rect');
  // The outline lives in the overlay so the canvas holds plot values only (read back by tests).
  const outline = svg.append('g').attr('class', 'marks').attr('clip-path', `url(#${id}-clip)`).append('path').attr('class', 'outline');
  const marks = marksSvg.append('g').attr('class', 'marks').attr('clip-path', `url(#${id}-clip)`);
  const selectionPath = marks.append('path').attr('class', 'selection');
  const cursorPath = marks.append('path').attr('class', 'cursor');
  const cursorHead = marksSvg.append('g').attr('class', 'marks').append('path').attr('class', 'cursor-head');
  const hoverPath = marks.append('path').attr('class', 'hover');
  const hoverDot = marks.append('circle').attr('class', 'hover-dot').attr('r', 3.5);

  // ---- state
  let source: TriangleSource | null = null;
  let generation = 0;
  let vp: Viewport = { width: 100, height: 50, x0: 0, y0: 0, k: 1 };
  let dpr = Math.max(1, Math.min(3, window.devicePixelRatio || 1));
  let channels: Channels = 'both';
  let thetaMode: number | 'auto' = 'auto';
  let thetaAutoValue: number | null = null;
  let lut = new ColourLut('distance', betaFromThetaHalf(15));
  let colourVersion = 0;
  let cursor: number | null = null;
  let selection: { from: number; to: number } | null = null;
  let hover: { i: number; j: number } | null = null;
  let hoverValues: { a: number; b: number; exact: boolean } | null = null;
  let hoverAbort: AbortController | null = null;
  let probing = false;
  let probeAbort: AbortController | null = null;
  let overviewStart = 0;
  let drawQueued = false;
  const tiles = new TileScheduler({
    onTiles: () => { requestDraw(); schedule(); },
    onProgress: (f) => emit('progress', f),
    onReady: () => {
      requestDraw();
      const n = source?.n ?? 0;
      // The first complete picture is painted in the coming frame.
      requestAnimationFrame(() => emit('ready', { ms: performance.now() - overviewStart, n }));
    },
    onError: (err) => emit('error', err),
  });
  /** Bitmaps of the cached tiles, dropped with them. */
  const bitmaps = new WeakMap<CachedTile, TileBitmap>();
  const listeners: { [K in keyof TriangleEvents]?: Set<(e: TriangleEvents[K]) => void> } = {};

  function emit<K extends keyof TriangleEvents>(event: K, e: TriangleEvents[K]): void {
    for (const fn of listeners[event] ?? []) (fn as (e: TriangleEvents[K]) => void)(e);
  }

  // ---- colour
  function currentTheta(): number {
    return thetaMode === 'auto' ? (thetaAutoValue ?? 15) : thetaMode;
  }
  function rebuildLut(): void {
    const kind = source?.kind ?? 'distance';
    lut = new ColourLut(kind, kind === 'distance' ? betaFromThetaHalf(currentTheta()) : 0);
    colourVersion++;
    const t = currentTheta();
    thetaInput.value = String(t);
    thetaOut.textContent = `${t.toFixed(1)}°`;
    const isDistance = kind === 'distance';
    thetaInput.disabled = !isDistance || thetaMode === 'auto';
    thetaAuto.disabled = !isDistance;
    root.classList.toggle('is-similarity', !isDistance);
    drawLegend();
    requestDraw();
    updateReadout();
  }

  function drawLegend(): void {
    const g = legendCanvas.getContext('2d');
    if (!g) return;
    const size = legendCanvas.width;
    const img = g.createImageData(size, size);
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++) {
        const [r, gg, b] = legendColour(x / (size - 1), 1 - y / (size - 1), channels);
        const o = (y * size + x) * 4;
        img.data[o] = r; img.data[o + 1] = gg; img.data[o + 2] = b; img.data[o + 3] = 255;
      }
    }
    g.putImageData(img, 0, 0);
  }

  function tileCanvas(t: CachedTile): HTMLCanvasElement {
    let bm = bitmaps.get(t);
    if (!bm) {
      const canvas = document.createElement('canvas');
      canvas.width = Math.max(1, t.cols);
      canvas.height = Math.max(1, t.rows);
      bm = { canvas, colourVersion: -1 };
      bitmaps.set(t, bm);
    }
    if (bm.colourVersion !== colourVersion) {
      const g = bm.canvas.getContext('2d')!;
      const img = g.createImageData(t.cols, t.rows);
      colourValues(t.a, t.b, t.rows * t.cols, lut, channels, new Uint32Array(img.data.buffer));
      g.putImageData(img, 0, 0);
      bm.colourVersion = colourVersion;
    }
    return bm.canvas;
  }

  /** The NPY export's step for the view shown (1: every frame), and the full-resolution step. */
  function npyStep(full: boolean): { step: number; v: ReturnType<typeof visibleRange> } {
    const v = visibleRange(vp, source!.n);
    let step = full ? 1 : targetStep(vp, dpr, tiles.overviewStep);
    // Keep each array under ~64 MB.
    if (!full) while (Math.ceil((v.i1 - v.i0) / step) * Math.ceil((v.j1 - v.j0) / step) > NPY_MAX_CELLS) step *= 2;
    return { step, v };
  }

  /** Says in the toolbar when NPY is subsampled, and offers every frame where that fits. */
  function updateNpyNote(): void {
    if (!source) { npyNote.hidden = true; npyFull.hidden = true; return; }
    const { step, v } = npyStep(false);
    const fullCells = (v.i1 - v.i0) * (v.j1 - v.j0);
    npyNote.hidden = npyFull.hidden = step === 1;
    npyNote.textContent = step > 1 ? `NPY at this zoom: 1 frame in ${step}` : '';
    npyFull.disabled = fullCells > NPY_MAX_CELLS;
    npyFull.title = npyFull.disabled
      ? `Every frame of ${v.j1 - v.i0} frames is too large; zoom in to about ${Math.floor(Math.sqrt(NPY_MAX_CELLS))} frames`
      : `D and D* of frames ${v.i0}–${v.j1 - 1} at every frame (${((fullCells * 4) / 1e6).toFixed(0)} MB each)`;
  }

  /** Tells the views aligned with the plot's time axis (speed track, motif band, highlights). */
  function emitView(): void {
    if (!source) return;
    updateNpyNote();
    emit('view', { ...visibleFrames(vp, source.n), viewport: vp });
  }

  // ---- layout
  function layout(): void {
    const box = plot.getBoundingClientRect();
    const outer = Math.max(120, Math.floor(box.width));
    let w = Math.max(60, outer - MARGIN.left - MARGIN.right);
    let h = Math.round(w * aspect);
    if (options.maxHeight && h > options.maxHeight) {
      h = options.maxHeight;
      w = Math.round(h / aspect);
    }
    h = Math.max(40, h);
    dpr = Math.max(1, Math.min(3, window.devicePixelRatio || 1));
    plot.style.height = `${h + MARGIN.top + MARGIN.bottom}px`;
    canvas.style.left = `${MARGIN.left}px`;
    canvas.style.top = `${MARGIN.top}px`;
    canvas.style.width = `${w}px`;
    canvas.style.height = `${h}px`;
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
    const full = w + MARGIN.left + MARGIN.right;
    svg.attr('width', full).attr('height', h + MARGIN.top + MARGIN.bottom);
    marksSvg.attr('width', full).attr('height', h + MARGIN.top + MARGIN.bottom);
    clipRect.attr('x', MARGIN.left).attr('y', MARGIN.top).attr('width', w).attr('height', h);
    if (source) {
      vp = resizeViewport(vp, w, h, source.n);
      const s = screenOverviewStep(source.n, w, h, dpr);
      if (s !== tiles.overviewStep) tiles.setOverview(s);
      emitView();
    } else {
      vp = { ...vp, width: w, height: h };
    }
    requestDraw();
    schedule();
  }

  // ---- computing
  async function probeTheta(src: TriangleSource, gen: number): Promise<void> {
    // The same grid of pairs and the same rule as the command line (src/similarity/sensitivity.ts).
    const ctl = new AbortController();
    probeAbort = ctl;
    probing = true;
    try {
      const r = await src.tile(autoThetaRequest(src.n), ctl.signal);
      if (gen !== generation) return;
      thetaAutoValue = autoSensitivity(r.a, r.rows).thetaHalf;
      plot.dataset.thetaAuto = String(thetaAutoValue);
      emit('theta', { degrees: currentTheta(), auto: thetaMode === 'auto' });
      rebuildLut();
    } catch (err) {
      if (gen === generation && !ctl.signal.aborted) emit('error', err as Error);
      thetaAutoValue = 15;
    } finally {
      if (probeAbort === ctl) { probing = false; probeAbort = null; }
    }
  }

  function schedule(): void {
    const src = source;
    // Distances wait for automatic θ½: the first tiles are coloured with it.
    if (!src || (src.kind === 'distance' && thetaAutoValue === null && probing)) return;
    const st = tiles.schedule(vp, dpr);
    plot.dataset.pending = String(st.pending);
    plot.dataset.step = String(st.step);
    plot.dataset.complete = String(st.complete);
  }

  // ---- drawing
  function requestDraw(): void {
    if (drawQueued) return;
    drawQueued = true;
    requestAnimationFrame(() => { drawQueued = false; draw(); });
  }

  function trianglePath(g: CanvasRenderingContext2D, n: number): void {
    g.beginPath();
    spanCorners(0, n - 1).forEach((p, k) => {
      const s = toScreen(vp, p.x, p.h);
      if (k === 0) g.moveTo(s.px * dpr, s.py * dpr);
      else g.lineTo(s.px * dpr, s.py * dpr);
    });
    g.closePath();
  }

  function draw(): void {
    const t0 = performance.now();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#15171c';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (source) {
      const n = source.n;
      ctx.save();
      trianglePath(ctx, n);
      ctx.fillStyle = '#2a2d35';
      ctx.fill();
      ctx.clip();
      ctx.imageSmoothingEnabled = false;
      ctx.setTransform(...pairTransform(vp, dpr));
      // Each tile is drawn about a device pixel larger than it is: edges of rotated images are
      // antialiased, and without the overlap the seams between tiles show as faint lines.
      const bleed = 1.2 / (vp.k * dpr);
      for (const t of tiles.drawList(vp, dpr, visibleAll())) {
        const r = t.req;
        const step = t.key.step;
        ctx.drawImage(tileCanvas(t), r.j0 - 0.5 - bleed / 2, r.i0 - 0.5 - bleed / 2, t.cols * step + bleed, t.rows * step + bleed);
      }
      ctx.restore();
    }
    drawAxes();
    if (source) outline.attr('d', spanPath(vp, 0, source.n - 1)).attr('visibility', 'visible');
    else outline.attr('visibility', 'hidden');
    drawMarks();
    const ms = performance.now() - t0;
    plot.dataset.drawMs = ms.toFixed(2);
  }

  /** Whether the view shows the whole triangle (then every overview tile is drawn). */
  function visibleAll(): boolean {
    return !!source && vp.x0 <= -0.5 && vp.x0 + vp.width / vp.k >= source.n - 0.5;
  }

  function drawAxes(): void {
    const fps = source?.fps ?? 120;
    const x1 = vp.x0 + vp.width / vp.k;
    const seconds = scaleLinear().domain([vp.x0 / fps, x1 / fps]).range([0, vp.width]);
    const frames = scaleLinear().domain([vp.x0, x1]).range([0, vp.width]);
    const lag = scaleLinear().domain([(2 * vp.y0) / fps, (2 * (vp.y0 + vp.height / vp.k)) / fps]).range([vp.height, 0]);
    const ticks = Math.max(2, Math.floor(vp.width / 90));
    gAxisBottom.attr('transform', `translate(${MARGIN.left},${MARGIN.top + vp.height})`)
      .call(axisBottom(seconds).ticks(ticks).tickSizeOuter(0));
    gAxisTop.attr('transform', `translate(${MARGIN.left},${MARGIN.top})`)
      .call(axisTop(frames).ticks(ticks).tickFormat((d) => Number.isInteger(+d) ? String(d) : '').tickSizeOuter(0));
    gAxisLeft.attr('transform', `translate(${MARGIN.left},${MARGIN.top})`)
      .call(axisLeft(lag).ticks(Math.max(2, Math.floor(vp.height / 60))).tickSizeOuter(0));
    // Axis titles sit outside the tick labels: left of the frame and time axes, along the lag axis.
    labels.select('.lbl-bottom').attr('x', MARGIN.left + vp.width).attr('y', MARGIN.top + vp.height + 32).attr('text-anchor', 'end');
    labels.select('.lbl-top').attr('x', MARGIN.left - 8).attr('y', MARGIN.top - 9).attr('text-anchor', 'end');
    labels.select('.lbl-left').attr('transform', `translate(11,${MARGIN.top + vp.height / 2}) rotate(-90)`).attr('text-anchor', 'middle');
  }


  function drawMarks(): void {
    const n = source?.n ?? 0;
    if (source && cursor !== null && cursor >= 0 && cursor < n) {
      const c = cursor;
      // Every cell that involves frame c: (c, j) up to the right, (i, c) up to the left.
      const d = visiblePolyline(vp, [{ x: c / 2, h: c / 2 }, { x: c, h: 0 }, { x: (c + n - 1) / 2, h: (n - 1 - c) / 2 }]);
      cursorPath.attr('d', d || null).attr('visibility', d ? 'visible' : 'hidden');
      const base = toScreen(vp, c, 0);
      const bx = base.px + MARGIN.left;
      const by = base.py + MARGIN.top;
      cursorHead.attr('d', `M${bx},${by}l-6,9h12z`).attr('visibility', bx >= MARGIN.left && bx <= MARGIN.left + vp.width ? 'visible' : 'hidden');
    } else {
      cursorPath.attr('visibility', 'hidden');
      cursorHead.attr('visibility', 'hidden');
    }
    if (source && selection && selection.to > selection.from) {
      const a = Math.max(0, selection.from);
      const b = Math.min(n, selection.to) - 1;
      selectionPath.attr('d', spanPath(vp, a, b)).attr('visibility', 'visible');
    } else selectionPath.attr('visibility', 'hidden');
    if (source && hover) {
      const { i, j } = hover;
      hoverPath.attr('d', visiblePolyline(vp, [{ x: i, h: 0 }, { x: (i + j) / 2, h: (j - i) / 2 }, { x: j, h: 0 }]) || null).attr('visibility', 'visible');
      const p = cellCentre(vp, i, j);
      hoverDot.attr('cx', p.px + MARGIN.left).attr('cy', p.py + MARGIN.top).attr('visibility', 'visible');
    } else {
      hoverPath.attr('visibility', 'hidden');
      hoverDot.attr('visibility', 'hidden');
    }
  }

  // ---- hover read-out
  function hoverInfo(): HoverInfo | null {
    if (!hover) return null;
    const a = hoverValues?.a ?? NaN;
    const b = hoverValues?.b ?? NaN;
    return { i: hover.i, j: hover.j, a, b, z: lut.similarity(a), zStar: lut.similarity(b) };
  }

  function updateReadout(): void {
    const h = hoverInfo();
    if (!h || !source) {
      readout.innerHTML = source ? `<span class="muted">${options.hoverHint ?? 'Point at the plot: the figure takes both poses.'}</span>` : '';
      return;
    }
    const fps = source.fps;
    const approx = hoverValues && !hoverValues.exact ? '≈' : '';
    const num = (v: number) => (Number.isFinite(v) ? `${approx}${v.toFixed(3)}` : '…');
    readout.innerHTML =
      `<div><b>t<sub>i</sub></b> ${(h.i / fps).toFixed(3)} s <span class="muted">frame ${h.i}</span></div>` +
      `<div><b>t<sub>j</sub></b> ${(h.j / fps).toFixed(3)} s <span class="muted">frame ${h.j}</span></div>` +
      `<div><b class="zr">Z</b> ${num(h.z)} <b class="zc">Z*</b> ${num(h.zStar)}</div>` +
      (source.kind === 'distance' ? `<div class="muted">D ${num(h.a)} · D* ${num(h.b)}</div>` : '');
  }

  function setHoverCell(cell: { i: number; j: number } | null, announce: boolean): void {
    if (cell && hover && cell.i === hover.i && cell.j === hover.j) return;
    hover = cell;
    hoverAbort?.abort();
    hoverAbort = null;
    hoverValues = cell ? tiles.lookup(cell.i, cell.j) : null;
    if (cell && source && !(hoverValues?.exact)) {
      const src = source;
      const ctl = new AbortController();
      hoverAbort = ctl;
      src.tile({ i0: cell.i, i1: cell.i + 1, j0: cell.j, j1: cell.j + 1 }, ctl.signal).then((r) => {
        if (ctl.signal.aborted || src !== source) return;
        hoverValues = { a: r.a[0]!, b: r.b[0]!, exact: true };
        updateReadout();
        if (announce) emit('hover', hoverInfo());
      }, () => { /* superseded */ });
    }
    updateReadout();
    drawMarks();
    if (announce) emit('hover', hoverInfo());
  }

  // ---- interaction
  // Mouse: move to hover, drag to pan, click to pick. Touch: drag to pan, pinch to zoom, tap to
  // pick, press and hold (then slide) to hover: the figure takes both poses while the finger rests.
  let drag: { x: number; y: number; vp: Viewport; moved: boolean; id: number; touch: boolean; holding: boolean } | null = null;
  let holdTimer: ReturnType<typeof setTimeout> | null = null;
  const touches = new Map<number, { px: number; py: number }>();
  let pinch: { dist: number; vp: Viewport } | null = null;
  /** How long a finger rests before it hovers instead of panning. */
  const HOLD_MS = 380;

  function localPoint(ev: { clientX: number; clientY: number }): { px: number; py: number } {
    const r = canvas.getBoundingClientRect();
    return { px: ev.clientX - r.left, py: ev.clientY - r.top };
  }

  function setViewport(next: Viewport): void {
    if (!source) return;
    const same = next.x0 === vp.x0 && next.y0 === vp.y0 && next.k === vp.k;
    vp = next;
    if (same) return;
    emitView();
    requestDraw();
    schedule();
  }

  function cancelHold(): void {
    if (holdTimer !== null) clearTimeout(holdTimer);
    holdTimer = null;
  }

  function pinchSpread(): { dist: number; px: number; py: number } {
    const [p, q] = [...touches.values()] as [{ px: number; py: number }, { px: number; py: number }];
    return { dist: Math.max(1, Math.hypot(p.px - q.px, p.py - q.py)), px: (p.px + q.px) / 2, py: (p.py + q.py) / 2 };
  }

  plot.addEventListener('pointerdown', (ev) => {
    if (ev.button !== 0) return;
    plot.focus({ preventScroll: true });
    const p = localPoint(ev);
    const touch = ev.pointerType === 'touch' || ev.pointerType === 'pen';
    if (touch) {
      touches.set(ev.pointerId, p);
      if (touches.size === 2) {
        // A second finger: pinch, and no tap or hold from the first.
        cancelHold();
        drag = null;
        pinch = { dist: pinchSpread().dist, vp };
        return;
      }
      // A new touch clears the hover a previous hold left.
      if (hover) setHoverCell(null, true);
    }
    drag = { x: p.px, y: p.py, vp, moved: false, id: ev.pointerId, touch, holding: false };
    plot.setPointerCapture(ev.pointerId);
    if (touch) {
      cancelHold();
      holdTimer = setTimeout(() => {
        holdTimer = null;
        if (!drag || drag.moved || !source) return;
        drag.holding = true;
        plot.classList.add('holding');
        setHoverCell(cellAt(vp, drag.x, drag.y, source.n), true);
      }, HOLD_MS);
    }
  });
  plot.addEventListener('pointermove', (ev) => {
    if (!source) return;
    const p = localPoint(ev);
    if (touches.has(ev.pointerId)) touches.set(ev.pointerId, p);
    if (pinch && touches.size >= 2) {
      const sp = pinchSpread();
      setViewport(zoomAt(pinch.vp, sp.dist / pinch.dist, sp.px, sp.py, source.n));
      return;
    }
    if (drag && drag.id === ev.pointerId) {
      const dx = p.px - drag.x;
      const dy = p.py - drag.y;
      if (drag.holding) { setHoverCell(cellAt(vp, p.px, p.py, source.n), true); return; }
      if (!drag.moved && Math.hypot(dx, dy) > (drag.touch ? 8 : 4)) { drag.moved = true; cancelHold(); plot.classList.add('dragging'); }
      if (drag.moved) { setViewport(panBy(drag.vp, dx, dy, source.n)); return; }
      if (drag.touch) return;
    }
    if (ev.pointerType === 'touch') return;
    setHoverCell(cellAt(vp, p.px, p.py, source.n), true);
  });
  const endDrag = (ev: PointerEvent) => {
    touches.delete(ev.pointerId);
    if (pinch) { if (touches.size < 2) pinch = null; drag = null; return; }
    cancelHold();
    if (!drag || drag.id !== ev.pointerId) return;
    const wasTap = !drag.moved && !drag.holding;
    drag = null;
    plot.classList.remove('dragging', 'holding');
    if (wasTap && source && ev.type === 'pointerup') {
      const p = localPoint(ev);
      const c = cellAt(vp, p.px, p.py, source.n);
      if (c) emit('pick', c);
    }
  };
  plot.addEventListener('pointerup', endDrag);
  plot.addEventListener('pointercancel', endDrag);
  // A finger lifted after a hold leaves its hover (the two poses) until the next touch.
  plot.addEventListener('pointerleave', (ev) => { if (!drag && ev.pointerType !== 'touch') setHoverCell(null, true); });
  plot.addEventListener('wheel', (ev) => {
    if (!source) return;
    ev.preventDefault();
    const scale = ev.deltaMode === 1 ? 16 : ev.deltaMode === 2 ? 400 : 1;
    const p = localPoint(ev);
    setViewport(zoomAt(vp, Math.exp(-ev.deltaY * scale * 0.002), p.px, p.py, source.n));
  }, { passive: false });
  plot.addEventListener('dblclick', (ev) => {
    if (!source) return;
    const p = localPoint(ev);
    setViewport(zoomAt(vp, ev.shiftKey ? 0.5 : 2, p.px, p.py, source.n));
  });
  plot.addEventListener('keydown', (ev) => {
    if (!source) return;
    const n = source.n;
    const panStep = vp.width * 0.1;
    let handled = true;
    if (ev.key === '+' || ev.key === '=') zoomBy(1.5);
    else if (ev.key === '-' || ev.key === '_') zoomBy(1 / 1.5);
    else if (ev.key === '0') resetZoom();
    else if (ev.shiftKey && ev.key === 'ArrowLeft') setViewport(panBy(vp, panStep, 0, n));
    else if (ev.shiftKey && ev.key === 'ArrowRight') setViewport(panBy(vp, -panStep, 0, n));
    else if (ev.shiftKey && ev.key === 'ArrowUp') setViewport(panBy(vp, 0, vp.height * 0.1, n));
    else if (ev.shiftKey && ev.key === 'ArrowDown') setViewport(panBy(vp, 0, -vp.height * 0.1, n));
    else handled = false;
    if (handled) { ev.preventDefault(); ev.stopPropagation(); }
  });

  root.querySelectorAll<HTMLInputElement>(`input[name="${id}-ch"]`).forEach((r) => {
    r.addEventListener('change', () => { if (r.checked) setChannels(r.value as Channels); });
  });
  thetaAuto.addEventListener('change', () => setThetaHalf(thetaAuto.checked ? 'auto' : Number(thetaInput.value)));
  thetaInput.addEventListener('input', () => setThetaHalf(Number(thetaInput.value)));
  root.querySelector('.tri-toolbar')!.addEventListener('click', (ev) => {
    const act = (ev.target as HTMLElement).closest<HTMLButtonElement>('button[data-act]')?.dataset.act;
    if (act === 'in') zoomBy(1.5);
    else if (act === 'out') zoomBy(1 / 1.5);
    else if (act === 'reset') resetZoom();
    else if (act === 'png') void exportPng();
    else if (act === 'npy') void exportNpy();
    else if (act === 'npy-full') void exportNpy(true);
  });

  const resize = new ResizeObserver(() => layout());
  resize.observe(plot);

  // ---- API
  function zoomBy(factor: number): void {
    if (!source) return;
    // Zoom about the time cursor when it is on screen, else about the middle, on the axis.
    let px = vp.width / 2;
    if (cursor !== null) {
      const c = toScreen(vp, cursor, 0).px;
      if (c >= 0 && c <= vp.width) px = c;
    }
    setViewport(zoomAt(vp, factor, px, vp.height, source.n));
  }

  function resetZoom(): void {
    if (!source) return;
    setViewport(fitViewport(source.n, vp.width, vp.height));
  }

  function showRange(from: number, to: number): void {
    if (!source) return;
    const span = Math.max(2, to - from);
    const k = vp.width / span;
    setViewport(clampViewport({ ...vp, k, x0: from - 0.5, y0: 0 }, source.n));
  }

  function setSource(next: TriangleSource | null): void {
    tiles.setSource(next);
    probeAbort?.abort();
    probing = false;
    hoverAbort?.abort();
    generation++;
    source = next;
    hover = null;
    hoverValues = null;
    thetaAutoValue = next && next.kind === 'distance' ? null : 15;
    plot.dataset.complete = 'false';
    plot.setAttribute('aria-label', next
      ? `Z/Z* plot of ${next.label ?? 'the clip'}, ${next.n} frames. + and − zoom, 0 fits, Shift+arrows pan.`
      : 'Z/Z* plot (nothing loaded)');
    if (!next) { requestDraw(); updateReadout(); return; }
    overviewStart = performance.now();
    vp = fitViewport(next.n, vp.width, vp.height);
    tiles.setOverview(screenOverviewStep(next.n, vp.width, vp.height, dpr));
    rebuildLut();
    emitView();
    if (next.kind === 'distance') {
      const gen = generation;
      void probeTheta(next, gen).then(() => { if (gen === generation) schedule(); });
    } else schedule();
    requestDraw();
  }

  function setChannels(c: Channels): void {
    if (c === channels) return;
    channels = c;
    const radio = root.querySelector<HTMLInputElement>(`input[name="${id}-ch"][value="${c}"]`);
    if (radio) radio.checked = true;
    colourVersion++;
    drawLegend();
    requestDraw();
  }

  function setThetaHalf(t: number | 'auto'): void {
    thetaMode = t === 'auto' ? 'auto' : Math.min(90, Math.max(0.5, t));
    thetaAuto.checked = thetaMode === 'auto';
    rebuildLut();
    emit('theta', { degrees: currentTheta(), auto: thetaMode === 'auto' });
  }

  async function exportPng(): Promise<void> {
    draw();
    const blob = await new Promise<Blob | null>((res) => canvas.toBlob(res, 'image/png'));
    if (blob) downloadBlob(blob, `${fileStem()}_ZZstar.png`);
  }

  function fileStem(): string {
    return (source?.label ?? 'plot').replace(/\.[a-z0-9]+$/i, '').replace(/[^\w.-]+/g, '_');
  }

  async function exportNpy(full = false): Promise<void> {
    if (!source) return;
    const { step, v } = npyStep(full);
    const req: TileRequest = { i0: v.i0, i1: v.i1, j0: v.j0, j1: v.j1, step };
    const r = await source.tile(req, new AbortController().signal);
    const [na, nb] = source.kind === 'distance' ? ['D', 'Dstar'] : ['Z', 'Zstar'];
    const tag = `i${v.i0}-${v.i1}_j${v.j0}-${v.j1}${step > 1 ? `_step${step}` : ''}`;
    downloadBlob(new Blob([encodeNpy(r.a, [r.rows, r.cols]) as BlobPart], { type: 'application/octet-stream' }), `${fileStem()}_${na}_${tag}.npy`);
    downloadBlob(new Blob([encodeNpy(r.b, [r.rows, r.cols]) as BlobPart], { type: 'application/octet-stream' }), `${fileStem()}_${nb}_${tag}.npy`);
  }

  layout();
  rebuildLut();

  return {
    element: root,
    setSource,
    setCursor(frame) {
      if (frame === cursor) return;
      cursor = frame;
      drawMarks();
    },
    setSelection(sel) {
      selection = sel;
      drawMarks();
    },
    setHover(cell) { setHoverCell(cell, false); },
    setChannels,
    setThetaHalf,
    zoomBy,
    resetZoom,
    showRange,
    exportPng,
    exportNpy,
    on(event, fn) {
      const map = listeners as Record<string, Set<(e: unknown) => void>>;
      const set = (map[event] ??= new Set());
      const f = fn as (e: unknown) => void;
      set.add(f);
      return () => { set.delete(f); };
    },
    destroy() {
      tiles.destroy();
      probeAbort?.abort();
      generation++;
      resize.disconnect();
      root.remove();
    },
  };
}

export { PLOT_MARGIN } from './plotOverlay';
