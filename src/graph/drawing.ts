/**
 * Where a motion graph is drawn (docs/motion-graphs.md §6.10): states in the composite basis,
 * symmetric states on the vertical symmetry axis, a state A on one side and its mirror A*
 * opposite at the same height; paths as curves that bend around the states they would cross,
 * parallel paths bowing apart; every label (states, paths, the axis and its sides) placed
 * where it meets no other label and no state. Pure geometry in SVG user units: the graph view
 * draws what this returns, and the tests check it on every real trial.
 *
 * Label sizes are estimated from their characters (an em-width table for the serif fonts the
 * view uses), on the generous side, so a drawn label fits inside the box reserved for it.
 */
import { OVERLINE } from '../lib/constants';
import type { GraphEdge, GraphNode, MotionGraph } from './types';

export interface Rect { x: number; y: number; w: number; h: number }

export interface DrawnNode {
  node: GraphNode;
  x: number;
  y: number;
  /** Circle radius: the standard size, or larger to hold a long name. */
  r: number;
  /** The name's box, centred in the circle. */
  label: Rect;
}

export interface DrawnEdge {
  edge: GraphEdge;
  /** SVG path data of the curve (or loop). */
  d: string;
  /** Centre of the label (text-anchor middle, central baseline). */
  lx: number;
  ly: number;
  label: Rect;
  /** Points along the curve (for hit tests and bounds). */
  samples: [number, number][];
}

export interface AxisLabel { text: string; x: number; y: number; anchor: 'start' | 'end'; box: Rect }

export interface GraphDrawing {
  /** The SVG viewBox: [x, y, width, height]. */
  viewBox: [number, number, number, number];
  /** x of the symmetry axis. */
  axisX: number;
  nodes: DrawnNode[];
  edges: DrawnEdge[];
  /** 'symmetry axis (S)' at the top of the axis, 'A' and 'A*' at the bottom corners. */
  axisLabels: AxisLabel[];
}

/** The drawing's nominal box; it grows (never shrinks) to hold what is placed. */
export const DRAWING_WIDTH = 560;
export const DRAWING_HEIGHT = 380;
export const NODE_RADIUS = 15;
/** Font sizes of the view's labels (px): state names, path names, axis words. */
export const NODE_FONT = 17;
export const EDGE_FONT = 15;
export const AXIS_FONT = 12;

const PAD = 46;
/** Clear space between two circles, or a label and anything. */
const GAP = 6;
const LABEL_GAP = 2;

/** Width of a character in em of a serif font, generous (bold capitals are the widest). */
function charEm(ch: string): number {
  if (ch === OVERLINE) return 0;
  if ('₀₁₂₃₄₅₆₇₈₉'.includes(ch)) return 0.42;
  if ('()[]*|.,:;\'`!il1 '.includes(ch)) return 0.4;
  if (/[A-Z]/.test(ch)) return ch === 'W' || ch === 'M' ? 1.0 : 0.78;
  if (/[0-9]/.test(ch)) return 0.56;
  if (ch === 'm' || ch === 'w') return 0.85;
  return 0.58;
}

/** The box of a label of `text` at `font` px, centred at (cx, cy). */
export function labelBox(text: string, font: number, cx: number, cy: number): Rect {
  let em = 0;
  for (const ch of text) em += charEm(ch);
  const w = Math.max(0.5, em) * font + 2;
  const h = font * 1.2;
  return { x: cx - w / 2, y: cy - h / 2, w, h };
}

export function rectsIntersect(a: Rect, b: Rect, margin = 0): boolean {
  return a.x < b.x + b.w + margin && b.x < a.x + a.w + margin && a.y < b.y + b.h + margin && b.y < a.y + a.h + margin;
}

export function circleIntersectsRect(cx: number, cy: number, r: number, b: Rect, margin = 0): boolean {
  const nx = Math.max(b.x, Math.min(cx, b.x + b.w));
  const ny = Math.max(b.y, Math.min(cy, b.y + b.h));
  return Math.hypot(cx - nx, cy - ny) < r + margin;
}

/** The rest of the thesis's notation: mirrors carry a star. */
const isStarred = (n: GraphNode) => n.name.replace(new RegExp(OVERLINE, 'g'), '').endsWith('*');

interface Unit { nodes: GraphNode[]; tx: number; ty: number; kind: 'axis' | 'pair' | 'single' }

/**
 * States in the composite basis: x antisymmetric (scaled so the widest state sits near the
 * edge), y symmetric; then each symmetric state, mirror pair or lone state in turn (top to
 * bottom) takes the free spot nearest its target: pairs and lone states move outwards first,
 * then down; symmetric states move along the axis only. Every spot tried keeps the rules.
 */
function placeNodes(nodes: GraphNode[], cx: number): DrawnNode[] {
  const maxX = Math.max(1e-9, ...nodes.map((n) => Math.abs(n.x)));
  const ys = nodes.map((n) => n.y);
  const minY = Math.min(...ys);
  const spanY = Math.max(...ys) - minY;
  const top = PAD + 10;
  const radius = (n: GraphNode) => Math.max(NODE_RADIUS, labelBox(n.name, NODE_FONT, 0, 0).w / 2 + 3);
  const target = (n: GraphNode) => ({
    tx: n.symmetric ? cx : cx + (n.x / maxX) * (DRAWING_WIDTH / 2 - PAD) * 0.85 + Math.sign(n.x || -1) * 30,
    ty: spanY < 1e-6 ? DRAWING_HEIGHT / 2 : top + ((n.y - minY) / spanY) * (DRAWING_HEIGHT - top - PAD),
  });
  const byId = new Map(nodes.map((n) => [n.id, n]));
  const units: Unit[] = [];
  const taken = new Set<string>();
  for (const n of nodes) {
    if (taken.has(n.id)) continue;
    taken.add(n.id);
    const t = target(n);
    const m = n.mirrorOf ? byId.get(n.mirrorOf) : undefined;
    if (n.symmetric) { units.push({ nodes: [n], tx: cx, ty: t.ty, kind: 'axis' }); continue; }
    if (m && !m.symmetric && !taken.has(m.id)) {
      taken.add(m.id);
      const tm = target(m);
      // A on the left, A* on the right (by the star; else by the side each came from).
      const left = isStarred(n) !== isStarred(m) ? (isStarred(n) ? m : n) : (n.x <= m.x ? n : m);
      const right = left === n ? m : n;
      const dx = (Math.abs(t.tx - cx) + Math.abs(tm.tx - cx)) / 2;
      units.push({ nodes: [left, right], tx: dx, ty: (t.ty + tm.ty) / 2, kind: 'pair' });
      continue;
    }
    units.push({ nodes: [n], tx: t.tx, ty: t.ty, kind: 'single' });
  }
  units.sort((a, b) => a.ty - b.ty || a.nodes[0]!.id.localeCompare(b.nodes[0]!.id));

  const placed: DrawnNode[] = [];
  const free = (x: number, y: number, r: number, extra: DrawnNode[] = []) =>
    [...placed, ...extra].every((p) => Math.hypot(p.x - x, p.y - y) >= p.r + r + GAP);
  const make = (node: GraphNode, x: number, y: number): DrawnNode => {
    const r = radius(node);
    return { node, x, y, r, label: labelBox(node.name, NODE_FONT, x, y) };
  };
  const maxOut = DRAWING_WIDTH / 2 - PAD / 2;
  for (const u of units) {
    const step = 6;
    let done = false;
    // dy: 0, +6, −6, +12, … (never above the top row); dx: outwards from the target.
    for (let k = 0; !done; k++) {
      const dy = (k % 2 === 1 ? 1 : -1) * Math.ceil(k / 2) * step;
      const y = u.ty + dy;
      if (y < top) continue;
      if (u.kind === 'axis') {
        const r = radius(u.nodes[0]!);
        if (free(cx, y, r)) { placed.push(make(u.nodes[0]!, cx, y)); done = true; }
        continue;
      }
      for (let ex = 0; ex <= maxOut && !done; ex += 12) {
        if (u.kind === 'pair') {
          const [a, b] = u.nodes as [GraphNode, GraphNode];
          const ra = radius(a);
          const rb = radius(b);
          const dx = Math.max(u.tx + ex, (ra + rb + GAP) / 2);
          if (u.tx + ex > maxOut && ex > 0) break;
          const pa = make(a, cx - dx, y);
          if (free(pa.x, y, ra) && free(cx + dx, y, rb, [pa])) {
            placed.push(pa, make(b, cx + dx, y));
            done = true;
          }
        } else {
          const n = u.nodes[0]!;
          const side = u.tx >= cx ? 1 : -1;
          const x = u.tx + side * ex;
          if (Math.abs(x - cx) > maxOut && ex > 0) break;
          if (free(x, y, radius(n))) { placed.push(make(n, x, y)); done = true; }
        }
      }
    }
  }
  // Back in the order the graph lists its states.
  const order = new Map(nodes.map((n, k) => [n.id, k]));
  return placed.sort((a, b) => order.get(a.node.id)! - order.get(b.node.id)!);
}

function quadSamples(sx: number, sy: number, mx: number, my: number, ex: number, ey: number, count = 24): [number, number][] {
  const out: [number, number][] = [];
  for (let k = 0; k <= count; k++) {
    const t = k / count;
    const u = 1 - t;
    out.push([u * u * sx + 2 * u * t * mx + t * t * ex, u * u * sy + 2 * u * t * my + t * t * ey]);
  }
  return out;
}

function cubicSamples(p: number[], count = 24): [number, number][] {
  const out: [number, number][] = [];
  for (let k = 0; k <= count; k++) {
    const t = k / count;
    const u = 1 - t;
    const a = u * u * u, b = 3 * u * u * t, c = 3 * u * t * t, d = t * t * t;
    out.push([a * p[0]! + b * p[2]! + c * p[4]! + d * p[6]!, a * p[1]! + b * p[3]! + c * p[5]! + d * p[7]!]);
  }
  return out;
}

/** A curve between two states with control offset `bend` (perpendicular, SVG units). */
function curve(a: DrawnNode, b: DrawnNode, bend: number): { d: string; samples: [number, number][] } {
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  const L = Math.hypot(dx, dy) || 1;
  const ux = dx / L;
  const uy = dy / L;
  const mx0 = (a.x + b.x) / 2 - uy * bend;
  const my0 = (a.y + b.y) / 2 + ux * bend;
  // Leave each circle towards the control point, so bowed curves start on the rim.
  const dir = (px: number, py: number, qx: number, qy: number) => {
    const l = Math.hypot(qx - px, qy - py) || 1;
    return [(qx - px) / l, (qy - py) / l] as const;
  };
  const [sux, suy] = dir(a.x, a.y, mx0, my0);
  const [eux, euy] = dir(b.x, b.y, mx0, my0);
  const sx = a.x + sux * a.r;
  const sy = a.y + suy * a.r;
  const ex = b.x + eux * (b.r + 2);
  const ey = b.y + euy * (b.r + 2);
  const f = (v: number) => v.toFixed(1);
  return { d: `M${f(sx)},${f(sy)} Q${f(mx0)},${f(my0)} ${f(ex)},${f(ey)}`, samples: quadSamples(sx, sy, mx0, my0, ex, ey) };
}

/** A loop on a state, pointing away from the axis; the k-th loop of a state sits outside the (k−1)-th. */
function loop(a: DrawnNode, cx: number, k: number): { d: string; samples: [number, number][] } {
  const R = a.r;
  const s = R + 4 + k * 12;
  const out = a.x >= cx ? 1 : -1;
  const p = [
    a.x + out * R * 0.5, a.y - R * 0.87,
    a.x + out * (s * 0.6), a.y - R - s * 2.2,
    a.x + out * (R + s * 2.2), a.y - R - s * 0.4,
    a.x + out * R * 0.95, a.y - R * 0.3,
  ];
  const f = (v: number) => v.toFixed(1);
  return { d: `M${f(p[0]!)},${f(p[1]!)} C${f(p[2]!)},${f(p[3]!)} ${f(p[4]!)},${f(p[5]!)} ${f(p[6]!)},${f(p[7]!)}`, samples: cubicSamples(p) };
}

/** Does a curve pass through a state other than its ends? */
function crossesStates(samples: [number, number][], nodes: DrawnNode[], ends: Set<string>): boolean {
  return nodes.some((n) => !ends.has(n.node.id) && samples.some(([x, y]) => Math.hypot(x - n.x, y - n.y) < n.r + 3));
}

/**
 * The label of a path: beside its curve, near the middle first, on either side, a little
 * further out each round, at the first spot that meets no state and no label placed so far.
 * Every round tries the whole curve but its last twelfth at each end (the states' circles):
 * in a crowded drawing the free spot next to a short path is often near one of its ends.
 */
function placeLabel(name: string, samples: [number, number][], nodes: DrawnNode[], labels: Rect[], preferSide: number): { lx: number; ly: number; box: Rect } {
  const probe = labelBox(name, EDGE_FONT, 0, 0);
  const fits = (b: Rect) => !labels.some((l) => rectsIntersect(l, b, LABEL_GAP)) && !nodes.some((n) => circleIntersectsRect(n.x, n.y, n.r, b, LABEL_GAP));
  const last = samples.length - 1;
  const ts = [0.5, 0.4, 0.6, 0.3, 0.7, 0.22, 0.78, 0.15, 0.85, 0.08, 0.92];
  let fallback: { lx: number; ly: number; box: Rect } | null = null;
  for (let off = 4; off <= 400; off += off < 30 ? 5 : 12) {
    for (const t of ts) {
      const k = Math.round(t * last);
      const [x, y] = samples[k]!;
      const [x0, y0] = samples[Math.max(0, k - 1)]!;
      const [x1, y1] = samples[Math.min(last, k + 1)]!;
      const L = Math.hypot(x1 - x0, y1 - y0) || 1;
      const nx = -(y1 - y0) / L;
      const ny = (x1 - x0) / L;
      for (const side of [preferSide, -preferSide]) {
        // Far enough along the normal that the box clears the curve's point by `off`.
        const reach = off + Math.abs(nx) * probe.w / 2 + Math.abs(ny) * probe.h / 2;
        const lx = x + side * nx * reach;
        const ly = y + side * ny * reach;
        const box = labelBox(name, EDGE_FONT, lx, ly);
        if (fits(box)) return { lx, ly, box };
        fallback ??= { lx, ly, box };
      }
    }
  }
  return fallback!;
}

/** Lays out a motion graph: states, paths, their labels, the axis and its words. */
export function layoutGraph(g: MotionGraph): GraphDrawing {
  const cx = DRAWING_WIDTH / 2;
  const nodes = g.nodes.length ? placeNodes(g.nodes, cx) : [];
  const byId = new Map(nodes.map((n) => [n.node.id, n]));
  const labels: Rect[] = [];
  // The axis's name sits at its top, above every state.
  const topY = Math.min(PAD, ...nodes.map((n) => n.y - n.r)) - 28;
  const axisTop = labelBox('symmetry axis (S)', AXIS_FONT, 0, 0);
  const axisLabels: AxisLabel[] = [{ text: 'symmetry axis (S)', x: cx + 6, y: topY + 6, anchor: 'start', box: { ...axisTop, x: cx + 6, y: topY + 6 - axisTop.h / 2 } }];
  labels.push(axisLabels[0]!.box);

  const pairCount = new Map<string, number>();
  const loopCount = new Map<string, number>();
  const keyed = g.edges.map((e) => {
    const key = [e.from, e.to].sort().join('|');
    const k = pairCount.get(key) ?? 0;
    pairCount.set(key, k + 1);
    return { e, key, k };
  });
  const edges: DrawnEdge[] = [];
  for (const { e, key, k } of keyed) {
    const a = byId.get(e.from);
    const b = byId.get(e.to);
    if (!a || !b) continue;
    let shape: { d: string; samples: [number, number][] };
    let side: number;
    if (a === b) {
      const li = loopCount.get(a.node.id) ?? 0;
      loopCount.set(a.node.id, li + 1);
      shape = loop(a, cx, li);
      side = a.x >= cx ? 1 : -1;
    } else {
      const total = pairCount.get(key)!;
      const sign = e.from < e.to ? 1 : -1;
      const base = total === 1 ? 0 : (k - (total - 1) / 2) * 56 * sign;
      const ends = new Set([a.node.id, b.node.id]);
      // Bend around the states a straight (or the parallel) curve would cross.
      shape = curve(a, b, base);
      for (const extra of [28, -28, 56, -56, 90, -90, 130, -130]) {
        if (!crossesStates(shape.samples, nodes, ends)) break;
        shape = curve(a, b, base + extra);
      }
      side = base === 0 ? 1 : Math.sign(base);
    }
    const { lx, ly, box } = placeLabel(e.name, shape.samples, nodes, labels, side);
    labels.push(box);
    edges.push({ edge: e, d: shape.d, lx, ly, label: box, samples: shape.samples });
  }

  // The box: the nominal one, grown to hold everything, symmetric about the axis.
  let maxDx = DRAWING_WIDTH / 2;
  let bottom = DRAWING_HEIGHT - 30;
  let top = Math.min(0, topY - 14);
  const grow = (x: number, y: number) => {
    maxDx = Math.max(maxDx, Math.abs(x - cx) + 10);
    bottom = Math.max(bottom, y + 8);
    top = Math.min(top, y - 8);
  };
  for (const n of nodes) { grow(n.x - n.r, n.y + n.r); grow(n.x + n.r, n.y + n.r); }
  for (const e of edges) {
    grow(e.label.x, e.label.y);
    grow(e.label.x, e.label.y + e.label.h);
    grow(e.label.x + e.label.w, e.label.y + e.label.h);
    for (const [x, y] of e.samples) grow(x, y);
  }
  grow(axisLabels[0]!.box.x + axisLabels[0]!.box.w, axisLabels[0]!.box.y);
  const y0 = top;
  const height = bottom + 24 - y0;
  const x0 = cx - maxDx;
  // The sides' names in the bottom corners, under everything.
  const cornerY = y0 + height - 12;
  for (const [text, x, anchor] of [['A', x0 + 12, 'start'], ['A*', x0 + 2 * maxDx - 12, 'end']] as const) {
    const b = labelBox(text, AXIS_FONT, 0, 0);
    const bx = anchor === 'start' ? x : x - b.w;
    axisLabels.push({ text, x, y: cornerY, anchor, box: { x: bx, y: cornerY - b.h / 2, w: b.w, h: b.h } });
  }
  return { viewBox: [x0, y0, 2 * maxDx, height], axisX: cx, nodes, edges, axisLabels };
}

/** Every pair of drawn things that overlap: circles with circles, labels with labels and circles. */
export function drawingOverlaps(d: GraphDrawing): string[] {
  const out: string[] = [];
  const { nodes } = d;
  for (let i = 0; i < nodes.length; i++) {
    for (let j = i + 1; j < nodes.length; j++) {
      const a = nodes[i]!, b = nodes[j]!;
      if (Math.hypot(a.x - b.x, a.y - b.y) < a.r + b.r) out.push(`states ${a.node.name} and ${b.node.name}`);
    }
  }
  const labels: { what: string; box: Rect; own?: string }[] = [
    ...d.axisLabels.map((l) => ({ what: `'${l.text}'`, box: l.box })),
    ...d.edges.map((e) => ({ what: `path label ${e.edge.name}`, box: e.label })),
    ...nodes.map((n) => ({ what: `state label ${n.node.name}`, box: n.label, own: n.node.id })),
  ];
  for (let i = 0; i < labels.length; i++) {
    for (let j = i + 1; j < labels.length; j++) {
      if (rectsIntersect(labels[i]!.box, labels[j]!.box)) out.push(`${labels[i]!.what} and ${labels[j]!.what}`);
    }
    for (const n of nodes) {
      if (labels[i]!.own === n.node.id) continue;
      if (circleIntersectsRect(n.x, n.y, n.r, labels[i]!.box)) out.push(`${labels[i]!.what} and state ${n.node.name}`);
    }
  }
  return out;
}
