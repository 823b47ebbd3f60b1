/**
 * Names in the thesis's notation (docs/motion-graphs.md §6.6; docs/conventions.md §8): states
 * in order of first visit, symmetric ones X, Y, Z, W, V … with an overline, asymmetric A, B,
 * C …, a mirror its partner's letter and `*`; paths the lower-case pair of their states,
 * overlined when symmetric, `(xy)*` for a mirror, subscripts for distinct paths between the
 * same two states.
 */
import { OVERLINE } from '../../lib/constants';
import type { EdgeMirrors } from './mirrors';
import type { Edge, States } from './types';

/** The states in order of first visit, and each state's name (§6.6). */
export function nameStates(states: States): { order: { k: number; first: number }[]; names: string[] } {
  const { members, symmetric, mirror } = states;
  const order = members.map((vs, k) => ({ k, first: Math.min(...vs.map((v) => v.t)) })).sort((a, b) => a.first - b.first);
  const names = new Array<string>(members.length);
  const letters = letterPools();
  for (const { k } of order) {
    if (names[k]) continue;
    const letter = symmetric[k] ? letters.symmetric() : letters.asymmetric();
    names[k] = symmetric[k] ? letter + OVERLINE : letter;
    if (mirror[k]! >= 0) names[mirror[k]!] = letter + '*';
  }
  return { order, names };
}

/** The edges in order of first traversal, and each edge's name from its states' names (§6.6). */
export function nameEdges(edges: Edge[], names: string[], { edgeMirror, edgeSym }: EdgeMirrors): { order: { k: number; first: number }[]; names: string[] } {
  const eOrder = edges.map((e, k) => ({ k, first: Math.min(...e.spans.map((s) => s.p.a)) })).sort((a, b) => a.first - b.first);
  const eNames = new Array<string>(edges.length);
  const base = (e: Edge) => lower(names[e.from]!) + lower(names[e.to]!);
  // Subscripts for distinct paths between the same two states (mirror-named ones excepted).
  const groups = new Map<string, number[]>();
  for (const { k } of eOrder) {
    const mk = edgeMirror[k]!;
    if (mk >= 0 && eOrder.findIndex((o) => o.k === mk) < eOrder.findIndex((o) => o.k === k)) continue;
    const e = edges[k]!;
    const key = e.reversible ? [Math.min(e.from, e.to), Math.max(e.from, e.to)].join('-') : `${e.from}>${e.to}`;
    const l = groups.get(key);
    if (l) l.push(k); else groups.set(key, [k]);
  }
  for (const list of groups.values()) {
    list.forEach((k, idx) => {
      const e = edges[k]!;
      let nm = base(e);
      if (edgeSym[k]) nm = overline(nm);
      if (list.length > 1) nm += subscript(idx + 1);
      eNames[k] = nm;
    });
  }
  for (const { k } of eOrder) {
    if (eNames[k]) continue;
    const mk = edgeMirror[k]!;
    eNames[k] = `(${eNames[mk] ?? base(edges[mk]!)})*`;
  }
  return { order: eOrder, names: eNames };
}

function lower(name: string): string {
  return name.replace(new RegExp(OVERLINE, 'g'), '').toLowerCase();
}

function overline(s: string): string {
  let o = '';
  for (const ch of s) o += ch === '*' || ch === '(' || ch === ')' ? ch : ch + OVERLINE;
  return o;
}

const SUB = '₀₁₂₃₄₅₆₇₈₉';
function subscript(k: number): string {
  return String(k).split('').map((d) => SUB[Number(d)]).join('');
}

/**
 * The thesis's letters: symmetric states from X backwards (X, Y, Z, W, V, …), asymmetric
 * from A forwards; when a pool runs out, letters get a numeric suffix.
 */
function letterPools(): { symmetric: () => string; asymmetric: () => string } {
  const symOrder = 'XYZWVUTSRQPONM'.split('');
  const asymOrder = 'ABCDEFGHIJKL'.split('');
  let s = 0;
  let a = 0;
  return {
    symmetric: () => {
      const k = s++;
      return k < symOrder.length ? symOrder[k]! : symOrder[k % symOrder.length]! + String(Math.floor(k / symOrder.length));
    },
    asymmetric: () => {
      const k = a++;
      return k < asymOrder.length ? asymOrder[k]! : asymOrder[k % asymOrder.length]! + String(Math.floor(k / asymOrder.length));
    },
  };
}
