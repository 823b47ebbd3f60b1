/**
 * The speed track under the plot: |dΨ/dt| = D(Ψ_i, Ψ_(i−1)) · fps (docs/conventions.md §4.1),
 * on the plot's time axis. Slow stretches are where the identity axis of the triangle is wide and bright.
 * A click or drag on it moves the time cursor.
 */
import { axisLeft, format, scaleLinear, select } from 'd3';
import type { Viewport } from '../similarity/triangleGeometry';
import { PLOT_MARGIN } from './plotOverlay';

export interface SpeedTrack {
  setData(speed: Float32Array | null): void;
  setView(vp: Viewport): void;
  setCursor(frame: number | null): void;
  /** Marks frames i and j of a hovered pair. */
  setHover(cell: { i: number; j: number } | null): void;
  onPick(fn: (frame: number) => void): void;
}

const HEIGHT = 64;

export function mountSpeedTrack(container: HTMLElement): SpeedTrack {
  const root = document.createElement('div');
  root.className = 'speed';
  root.innerHTML = `<canvas data-testid="speed-track" aria-label="Speed |dΨ/dt| along the clip" role="img"></canvas><svg aria-hidden="true"></svg><svg class="speed-marks" aria-hidden="true"></svg>`;
  container.appendChild(root);
  const canvas = root.querySelector('canvas')!;
  const svg = select(root.querySelector('svg')!);
  const marksSvg = select(root.querySelector<SVGSVGElement>('.speed-marks')!);
  const gAxis = svg.append('g').attr('class', 'axis');
  svg.append('text').attr('class', 'speed-label').attr('x', PLOT_MARGIN.left + 6).attr('y', 12).text('speed |dΨ/dt| (1/s)');
  const marks = marksSvg.append('g').attr('class', 'marks');
  const cursorLine = marks.append('line').attr('class', 'cursor');
  const hoverI = marks.append('line').attr('class', 'hover');
  const hoverJ = marks.append('line').attr('class', 'hover');

  let speed: Float32Array | null = null;
  let top = 1;
  let vp: Viewport | null = null;
  let cursor: number | null = null;
  let hover: { i: number; j: number } | null = null;
  let queued = false;
  let pick: ((f: number) => void) | null = null;

  const xOf = (frame: number) => (vp ? (frame - vp.x0) * vp.k + PLOT_MARGIN.left : 0);

  function draw(): void {
    queued = false;
    const width = Math.max(1, root.clientWidth);
    const dpr = Math.max(1, Math.min(3, window.devicePixelRatio || 1));
    canvas.style.width = `${width}px`;
    canvas.style.height = `${HEIGHT}px`;
    if (canvas.width !== Math.round(width * dpr)) canvas.width = Math.round(width * dpr);
    if (canvas.height !== Math.round(HEIGHT * dpr)) canvas.height = Math.round(HEIGHT * dpr);
    svg.attr('width', width).attr('height', HEIGHT);
    marksSvg.attr('width', width).attr('height', HEIGHT);
    const g = canvas.getContext('2d')!;
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.clearRect(0, 0, canvas.width, canvas.height);
    const y = scaleLinear().domain([0, top]).range([HEIGHT - 4, 16]);
    // Two significant digits fit the margin whatever the scale (a still clip: 5e-5).
    gAxis.attr('transform', `translate(${PLOT_MARGIN.left},0)`).call(axisLeft(y).ticks(2).tickFormat(format('.2~g')).tickSizeOuter(0));
    if (speed && vp) {
      const s = speed;
      const left = PLOT_MARGIN.left;
      const right = width - PLOT_MARGIN.right;
      g.scale(dpr, dpr);
      g.beginPath();
      g.rect(left, 0, right - left, HEIGHT);
      g.clip();
      // Per pixel column the largest speed in it: spikes stay visible at any zoom.
      g.beginPath();
      g.moveTo(left, y(0));
      const framesPerPx = 1 / vp.k;
      for (let px = left; px <= right; px++) {
        const f0 = Math.floor(vp.x0 + (px - left) * framesPerPx + 0.5);
        const f1 = Math.max(f0 + 1, Math.floor(vp.x0 + (px + 1 - left) * framesPerPx + 0.5));
        let m = -1;
        for (let f = Math.max(0, f0); f < Math.min(s.length, f1); f++) if (s[f]! > m) m = s[f]!;
        if (m >= 0) g.lineTo(px, y(Math.min(m, top)));
        else g.lineTo(px, y(0));
      }
      g.lineTo(right, y(0));
      g.closePath();
      g.fillStyle = 'rgba(122, 162, 247, 0.35)';
      g.strokeStyle = '#7aa2f7';
      g.lineWidth = 1;
      g.fill();
      g.stroke();
    }
    drawMarks();
  }

  function drawMarks(): void {
    const inside = (x: number) => vp !== null && x >= PLOT_MARGIN.left && x <= root.clientWidth - PLOT_MARGIN.right;
    const place = (line: typeof cursorLine, frame: number | null) => {
      if (frame === null || !vp) { line.attr('visibility', 'hidden'); return; }
      const x = xOf(frame);
      line.attr('x1', x).attr('x2', x).attr('y1', 14).attr('y2', HEIGHT - 2).attr('visibility', inside(x) ? 'visible' : 'hidden');
    };
    place(cursorLine, cursor);
    place(hoverI, hover ? hover.i : null);
    place(hoverJ, hover ? hover.j : null);
  }

  function request(): void {
    if (queued) return;
    queued = true;
    requestAnimationFrame(draw);
  }

  let dragging = false;
  const frameAt = (ev: PointerEvent) => {
    if (!vp || !speed) return null;
    const r = canvas.getBoundingClientRect();
    const f = Math.round(vp.x0 + (ev.clientX - r.left - PLOT_MARGIN.left) / vp.k);
    return Math.max(0, Math.min(speed.length - 1, f));
  };
  root.addEventListener('pointerdown', (ev) => {
    const f = frameAt(ev);
    if (f === null) return;
    dragging = true;
    root.setPointerCapture(ev.pointerId);
    pick?.(f);
  });
  root.addEventListener('pointermove', (ev) => {
    if (!dragging) return;
    const f = frameAt(ev);
    if (f !== null) pick?.(f);
  });
  root.addEventListener('pointerup', () => { dragging = false; });
  new ResizeObserver(request).observe(root);

  return {
    setData(s) {
      speed = s;
      if (s && s.length > 0) {
        // The 99.5th percentile: one glitch frame must not flatten the rest.
        const sorted = Float32Array.from(s).sort();
        top = Math.max(1e-6, sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * 0.995))]! * 1.1);
      }
      request();
    },
    setView(v) { vp = v; request(); },
    setCursor(f) { cursor = f; drawMarks(); },
    setHover(c) { hover = c; drawMarks(); },
    onPick(fn) { pick = fn; },
  };
}
