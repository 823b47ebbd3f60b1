/**
 * "Compare": two loaded clips against each other (docs/compare.md §5). Pick A and B, press
 * Compare; the rectangle of Z/Z* is drawn with A's frames across and B's up (red: the same
 * movement, cyan: the mirror-side movement), the dynamic-time-warping path on it in yellow and
 * its cost in the status. Pointing at a cell (or the arrow keys) shows the two poses side by
 * side, each centred at its root and seen from the front of its own heading.
 *
 * The view only draws and forwards input; the comparison itself is src/app/compare.ts's.
 */
import type { PageClip } from '../app/clipData';
import type { Comparison } from '../app/compare';
import type { AppStore } from '../app/store';
import { isAbortError } from '../lib/workerClient';
import { rasterRectangle, rectanglePixelToPair } from '../similarity/picture';
import { angleOfDistance } from '../similarity/sensitivity';
import { SIDE_COLOURS } from './figure';

export interface CompareDeps {
  compare(a: PageClip, b: PageClip, signal: AbortSignal): Promise<Comparison>;
}

/** The picture's longer side, canvas pixels. */
const PICTURE = 480;

const esc = (s: string) => s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]!);

export function mountComparePanel(container: HTMLElement, store: AppStore, deps: CompareDeps): void {
  container.innerHTML = `
    <h2 class="panel-title" id="compare-title">Compare two clips <span class="muted">(frames of A across, of B up)</span></h2>
    <div class="compare-controls" role="group" aria-labelledby="compare-title">
      <label>A <select data-testid="compare-a"></select></label>
      <label>B <select data-testid="compare-b"></select></label>
      <button type="button" data-testid="compare-go" disabled>Compare</button>
    </div>
    <p class="compare-status" data-testid="compare-status" role="status" aria-live="polite">Load two clips (or one, against itself) to compare them.</p>
    <div class="compare-body">
      <canvas data-testid="compare-canvas" class="compare-canvas" tabindex="0" width="1" height="1"
        aria-label="Z/Z* between the frames of A (across) and B (up); arrow keys move the compared pair"></canvas>
      <canvas data-testid="compare-figures" class="compare-figures" width="320" height="200" aria-label="The two compared poses side by side"></canvas>
    </div>
    <p class="compare-pair muted" data-testid="compare-pair"></p>`;
  const $ = <T extends HTMLElement>(id: string) => container.querySelector<T>(`[data-testid="${id}"]`)!;
  const selA = $<HTMLSelectElement>('compare-a');
  const selB = $<HTMLSelectElement>('compare-b');
  const go = $<HTMLButtonElement>('compare-go');
  const status = $<HTMLParagraphElement>('compare-status');
  const canvas = $<HTMLCanvasElement>('compare-canvas');
  const figures = $<HTMLCanvasElement>('compare-figures');
  const pairText = $<HTMLParagraphElement>('compare-pair');
  const ctx = canvas.getContext('2d')!;
  const fctx = figures.getContext('2d')!;

  let shown: Comparison | null = null;
  let running: AbortController | null = null;
  let cell: { a: number; b: number } | null = null;

  const fillSelect = (sel: HTMLSelectElement, clips: readonly PageClip[], fallback: number) => {
    const keep = sel.value;
    sel.innerHTML = clips.map((c) => `<option value="${esc(c.id)}">${esc(c.name)} (${c.nFrames} frames)</option>`).join('');
    const still = clips.some((c) => c.id === keep);
    const pick = clips[Math.max(0, Math.min(clips.length - 1, fallback))];
    sel.value = still ? keep : pick?.id ?? '';
  };

  const syncClips = (clips: readonly PageClip[]) => {
    fillSelect(selA, clips, 0);
    fillSelect(selB, clips, clips.length - 1);
    go.disabled = clips.length === 0;
    // A comparison of a clip that was removed is gone with it.
    if (shown && (!clips.includes(shown.a) || !clips.includes(shown.b))) clear('Load two clips (or one, against itself) to compare them.');
  };

  const clear = (text: string) => {
    shown = null;
    cell = null;
    canvas.width = 1;
    canvas.height = 1;
    fctx.clearRect(0, 0, figures.width, figures.height);
    pairText.textContent = '';
    delete container.dataset.hoverA;
    delete container.dataset.hoverB;
    status.textContent = text;
  };

  store.subscribe((s, prev) => { if (s.clips !== prev.clips) syncClips(s.clips); });
  syncClips(store.state.clips);

  go.addEventListener('click', () => void run());

  async function run(): Promise<void> {
    const clips = store.state.clips;
    const a = clips.find((c) => c.id === selA.value);
    const b = clips.find((c) => c.id === selB.value);
    if (!a || !b) return;
    running?.abort();
    const ctl = new AbortController();
    running = ctl;
    container.dataset.state = 'computing';
    status.textContent = `Comparing ${a.name} with ${b.name}…`;
    try {
      const c = await deps.compare(a, b, ctl.signal);
      if (running !== ctl) return;
      show(c);
    } catch (err) {
      if (running !== ctl || isAbortError(err)) return;
      clear(`Cannot compare ${a.name} with ${b.name}: ${err instanceof Error ? err.message : String(err)}`);
      container.dataset.state = 'failed';
    } finally {
      if (running === ctl) running = null;
    }
  }

  function show(c: Comparison): void {
    shown = c;
    const img = rasterRectangle(c.D, c.Dstar, c.rows, c.cols, c.reading.beta, PICTURE, c.reading.path);
    canvas.width = img.width;
    canvas.height = img.height;
    ctx.putImageData(new ImageData(new Uint8ClampedArray(img.rgba), img.width, img.height), 0, 0);
    const r = c.reading;
    const dropped = [...c.droppedA.map((j) => `${j} (A)`), ...c.droppedB.map((j) => `${j} (B)`)];
    status.textContent =
      `${c.a.name} × ${c.b.name}: ${c.cols} × ${c.rows} frames compared` + (c.step > 1 ? ` (every ${c.step}th)` : '') +
      ` — time warp: mean ${r.meanAngle.toFixed(1)}° between aligned poses over ${r.path.a.length} steps` +
      `, ${Math.round(r.mirroredFraction * 100)} % mirror-side` +
      (dropped.length ? ` — left out: ${dropped.join(', ')}` : '');
    const d = container.dataset;
    d.state = 'ready';
    d.rows = String(c.rows);
    d.cols = String(c.cols);
    d.step = String(c.step);
    d.warpCost = String(r.path.cost);
    d.warpMeanCost = String(r.path.meanCost);
    d.mirroredFraction = String(r.mirroredFraction);
    d.thetaHalf = String(r.thetaHalf);
    // The path as A and B frames (clip frames, 0-based), for a look from the console or a test.
    d.warpPath = Array.from(r.path.a, (a, k) => `${a * c.step}:${r.path.b[k]! * c.step}`).join(' ');
    point({ a: Math.floor(c.cols / 2), b: Math.floor(c.rows / 2) });
  }

  function point(next: { a: number; b: number }): void {
    const c = shown;
    if (!c) return;
    cell = { a: Math.max(0, Math.min(c.cols - 1, next.a)), b: Math.max(0, Math.min(c.rows - 1, next.b)) };
    const fa = Math.min(c.a.nFrames - 1, cell.a * c.step);
    const fb = Math.min(c.b.nFrames - 1, cell.b * c.step);
    const k = cell.b * c.cols + cell.a;
    container.dataset.hoverA = String(fa);
    container.dataset.hoverB = String(fb);
    pairText.textContent = `A frame ${fa + 1}, B frame ${fb + 1}: ` +
      `${angleOfDistance(c.D[k]!).toFixed(1)}° apart, ${angleOfDistance(c.Dstar[k]!).toFixed(1)}° from the mirror`;
    drawPoses(fctx, figures.width, figures.height, [[c.a, fa], [c.b, fb]]);
  }

  canvas.addEventListener('pointermove', (ev) => {
    const c = shown;
    if (!c) return;
    const r = canvas.getBoundingClientRect();
    const px = ((ev.clientX - r.left) / r.width) * canvas.width;
    const py = ((ev.clientY - r.top) / r.height) * canvas.height;
    const p = rectanglePixelToPair(Math.floor(px), Math.floor(py), canvas.width, canvas.height, c.rows, c.cols);
    if (p) point({ a: p[0], b: p[1] });
  });
  canvas.addEventListener('keydown', (ev) => {
    if (!cell) return;
    const big = ev.shiftKey ? 10 : 1;
    const moves: Record<string, [number, number]> = { ArrowRight: [big, 0], ArrowLeft: [-big, 0], ArrowUp: [0, big], ArrowDown: [0, -big] };
    const m = moves[ev.key];
    if (!m) return;
    ev.preventDefault();
    point({ a: cell.a + m[0], b: cell.b + m[1] });
  });
}

/**
 * Draws each clip's pose at its frame in its own half of the canvas: front view (x right, y up)
 * of the body turned to face the viewer (its heading removed), centred at the root, one scale
 * for both so their sizes compare.
 */
function drawPoses(g: CanvasRenderingContext2D, w: number, h: number, poses: Array<[PageClip, number]>): void {
  g.clearRect(0, 0, w, h);
  const scale = h / 2.2; // metres → pixels: a 2 m figure fits
  poses.forEach(([clip, f], side) => {
    const J = clip.clip.joints.length;
    const P = clip.positions;
    const o = f * J * 3;
    const heading = clip.state.heading[f] ?? 0;
    const cos = Math.cos(heading);
    const sin = Math.sin(heading);
    const rx = P[o]!;
    const rz = P[o + 2]!;
    const cx = (w / 4) * (2 * side + 1);
    const at = (k: number): [number, number] => {
      const x = P[o + k * 3]! - rx;
      const z = P[o + k * 3 + 2]! - rz;
      // Turn the body so its heading faces the viewer: the lateral axis runs across.
      const lateral = x * cos - z * sin;
      return [cx + lateral * scale, h - 8 - P[o + k * 3 + 1]! * scale];
    };
    g.lineWidth = 3;
    g.lineCap = 'round';
    clip.clip.joints.forEach((j, k) => {
      if (j.parent < 0) return;
      g.strokeStyle = SIDE_COLOURS[j.side];
      const [x0, y0] = at(j.parent);
      const [x1, y1] = at(k);
      g.beginPath();
      g.moveTo(x0, y0);
      g.lineTo(x1, y1);
      g.stroke();
    });
    g.fillStyle = '#ccc';
    g.font = '12px sans-serif';
    g.textAlign = 'center';
    g.fillText(`${side === 0 ? 'A' : 'B'}: frame ${f + 1}`, cx, 14);
  });
}
