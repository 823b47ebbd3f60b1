/**
 * BVH parser → Clip. Channel order as listed is the product order, R = R_first·R_second·R_third;
 * offsets define a rest pose whose local frames are aligned with the world, so L = R (docs/conventions.md §1.3).
 */
import { InputError, assertText } from './errors';
import { scanNumbers, tokenAt, type ScanResult } from './numbers';
import { canonicalNames, findTwins } from './names';
import { qaxis, qmul, writeQuat, type Quat } from './quat';
import type { Clip, Joint, Progress } from './types';

interface BvhJoint {
  name: string;
  parent: number;
  offset: [number, number, number];
  /** Channel kinds: 0..2 = X/Y/Z position, 3..5 = X/Y/Z rotation. */
  channels: number[];
  channelStart: number;
  endSite: boolean;
}

export interface BvhOptions {
  /** Trim a leading rest pose (T-pose frame and, for the Daz release, its blend). Default true. */
  trimRestPose?: boolean;
  /** Keep only MOTION rows from..to (1-based, inclusive); disables trimming. */
  from?: number;
  to?: number;
  onProgress?: Progress;
}

export interface BvhResult {
  clip: Clip;
  /** MOTION rows dropped as a leading rest pose. */
  trimmed: number;
  /** Total MOTION rows in the file. */
  rows: number;
}

const CHANNEL_KIND: Record<string, number> = {
  xposition: 0, yposition: 1, zposition: 2, xrotation: 3, yrotation: 4, zrotation: 5,
};

/** Candidate length units, metres per file unit. */
const UNITS = [0.0254 / 0.45, 0.01, 0.0254, 1, 0.001];

function guessMetresPerUnit(joints: BvhJoint[]): number {
  // Rest-pose height from the offsets; a person is about 1.7 m tall.
  const pos: Array<[number, number, number]> = [];
  let minY = Infinity;
  let maxY = -Infinity;
  joints.forEach((j, i) => {
    const p: [number, number, number] = j.parent < 0 ? [0, 0, 0] : pos[j.parent]!;
    const q: [number, number, number] = i === 0 ? [0, 0, 0] : [p[0] + j.offset[0], p[1] + j.offset[1], p[2] + j.offset[2]];
    pos.push(q);
    minY = Math.min(minY, q[1]);
    maxY = Math.max(maxY, q[1]);
  });
  const h = maxY - minY;
  if (!(h > 0)) return 0.01;
  let best = UNITS[0]!;
  for (const u of UNITS) if (Math.abs(Math.log((h * u) / 1.7)) < Math.abs(Math.log((h * best) / 1.7))) best = u;
  return best;
}

export function parseBvh(text: string, file = 'motion.bvh', opts: BvhOptions = {}): BvhResult {
  assertText(file, text);
  // ---- hierarchy: a tokenizer that remembers line numbers
  let pos = 0;
  let line = 1;
  const len = text.length;
  const next = (): string | null => {
    while (pos < len) {
      const c = text.charCodeAt(pos);
      if (c === 10) { line++; pos++; } else if (c <= 32) pos++; else break;
    }
    if (pos >= len) return null;
    const s = pos;
    while (pos < len && text.charCodeAt(pos) > 32) pos++;
    return text.slice(s, pos);
  };
  const expectNum = (what: string): number => {
    const t = next();
    const v = t === null ? NaN : Number(t);
    if (!Number.isFinite(v)) throw new InputError(file, line, `${what}: expected a number, got "${t ?? 'end of file'}"`);
    return v;
  };
  const first = next();
  if (first !== 'HIERARCHY') throw new InputError(file, line, `expected "HIERARCHY", got "${(first ?? '').slice(0, 40)}": not a BVH file`);
  const joints: BvhJoint[] = [];
  const stack: number[] = [];
  let nChannels = 0;
  let tok = next();
  if (tok !== 'ROOT') throw new InputError(file, line, `expected "ROOT", got "${tok ?? 'end of file'}"`);
  let pendingName: string | null = null;
  let pendingEnd = false;
  // Reads joints until the hierarchy's braces close.
  const startJoint = (name: string, endSite: boolean) => { pendingName = name; pendingEnd = endSite; };
  startJoint(next() ?? '', false);
  for (;;) {
    tok = next();
    if (tok === null) throw new InputError(file, line, 'the file ends inside HIERARCHY (no MOTION section)');
    if (tok === '{') {
      if (pendingName === null) throw new InputError(file, line, 'unexpected "{"');
      const parent = stack.length ? stack[stack.length - 1]! : -1;
      const parentName = parent >= 0 ? joints[parent]!.name : '';
      joints.push({ name: pendingEnd ? `${parentName}_end` : pendingName, parent, offset: [0, 0, 0], channels: [], channelStart: nChannels, endSite: pendingEnd });
      stack.push(joints.length - 1);
      pendingName = null;
    } else if (tok === '}') {
      if (!stack.length) throw new InputError(file, line, 'unbalanced "}"');
      stack.pop();
      if (!stack.length) break;
    } else if (tok === 'OFFSET') {
      const j = joints[stack[stack.length - 1]!];
      if (!j) throw new InputError(file, line, 'OFFSET outside a joint');
      j.offset = [expectNum('OFFSET'), expectNum('OFFSET'), expectNum('OFFSET')];
    } else if (tok === 'CHANNELS') {
      const j = joints[stack[stack.length - 1]!];
      if (!j) throw new InputError(file, line, 'CHANNELS outside a joint');
      const n = expectNum('CHANNELS count');
      if (!Number.isInteger(n) || n < 0 || n > 6) throw new InputError(file, line, `bad channel count ${n}`);
      j.channelStart = nChannels;
      for (let k = 0; k < n; k++) {
        const c = next() ?? '';
        const kind = CHANNEL_KIND[c.toLowerCase()];
        if (kind === undefined) throw new InputError(file, line, `unknown channel "${c}"`);
        j.channels.push(kind);
      }
      nChannels += n;
    } else if (tok === 'JOINT') {
      startJoint(next() ?? '', false);
    } else if (tok === 'End') {
      const site = next();
      if (site !== 'Site') throw new InputError(file, line, `expected "End Site", got "End ${site ?? ''}"`);
      startJoint('', true);
    } else if (tok === 'MOTION') {
      throw new InputError(file, line, 'MOTION before the hierarchy was closed (unbalanced braces)');
    } else {
      throw new InputError(file, line, `unexpected "${tok.slice(0, 40)}" in HIERARCHY`);
    }
  }
  tok = next();
  if (tok !== 'MOTION') throw new InputError(file, line, `expected "MOTION" after the hierarchy, got "${(tok ?? 'end of file').slice(0, 40)}"`);
  if (next() !== 'Frames:') throw new InputError(file, line, 'expected "Frames: N"');
  const rows = expectNum('Frames');
  if (!Number.isInteger(rows) || rows < 0) throw new InputError(file, line, `bad frame count ${rows}`);
  if (next() !== 'Frame' || next() !== 'Time:') throw new InputError(file, line, 'expected "Frame Time: T"');
  const frameTime = expectNum('Frame Time');
  if (!(frameTime > 0)) throw new InputError(file, line, `bad Frame Time ${frameTime}`);
  // ---- motion rows
  while (pos < len && text.charCodeAt(pos) !== 10) pos++;
  const values = new Float64Array(rows * nChannels);
  const scan: ScanResult = { count: 0, badAt: -1 };
  let row = 0;
  while (pos < len && row < rows + 1) {
    let e = text.indexOf('\n', pos + 1);
    if (e < 0) e = len;
    const s = pos + 1;
    line++;
    pos = e;
    // skip blank lines
    let k = s;
    while (k < e && text.charCodeAt(k) <= 32) k++;
    if (k >= e) continue;
    if (row >= rows) throw new InputError(file, line, `more MOTION rows than "Frames: ${rows}"`);
    scanNumbers(text, s, e, values, row * nChannels, nChannels, scan);
    if (scan.badAt >= 0) throw new InputError(file, line, `"${tokenAt(text, scan.badAt)}" is not a finite number`);
    if (scan.count !== nChannels) throw new InputError(file, line, `MOTION row ${row + 1} has ${scan.count} values, the hierarchy has ${nChannels} channels`);
    row++;
    if (opts.onProgress && (row & 1023) === 0) opts.onProgress(row / rows);
  }
  if (row < rows) throw new InputError(file, line, `only ${row} MOTION rows, "Frames:" says ${rows} (truncated file?)`);
  if (rows === 0) throw new InputError(file, line, 'no MOTION rows');

  // ---- rows to clip
  const nj = joints.length;
  const rowRotation = (r: number, j: BvhJoint): Quat => {
    let q: Quat = [1, 0, 0, 0];
    for (let c = 0; c < j.channels.length; c++) {
      const kind = j.channels[c]!;
      if (kind >= 3) q = qmul(q, qaxis((kind - 3) as 0 | 1 | 2, (values[r * nChannels + j.channelStart + c]! * Math.PI) / 180));
    }
    return q;
  };
  let from = 1;
  let to = rows;
  let trimmed = 0;
  if (opts.from !== undefined || opts.to !== undefined) {
    from = opts.from ?? 1;
    to = opts.to ?? rows;
    if (!(from >= 1 && to <= rows && from <= to)) throw new InputError(file, 0, `frame range ${from}..${to} outside 1..${rows}`);
  } else if (opts.trimRestPose !== false) {
    trimmed = restPoseRows(values, rows, nChannels, joints);
    from = 1 + trimmed;
  }
  const N = to - from + 1;
  const rotations = new Float64Array(N * nj * 4);
  const rootPosition = new Float64Array(N * 3);
  const frameNumbers = new Int32Array(N);
  const root = joints[0]!;
  for (let f = 0; f < N; f++) {
    const r = from - 1 + f;
    frameNumbers[f] = r + 1;
    for (let j = 0; j < nj; j++) writeQuat(rotations, (f * nj + j) * 4, rowRotation(r, joints[j]!));
    const p: [number, number, number] = [root.offset[0], root.offset[1], root.offset[2]];
    root.channels.forEach((kind, c) => { if (kind < 3) p[kind] = values[r * nChannels + root.channelStart + c]!; });
    rootPosition.set(p, f * 3);
  }
  const names = joints.map((j) => j.name);
  const { twin, side } = findTwins(names);
  const canonical = canonicalNames(names);
  const clipJoints: Joint[] = joints.map((j, i) => ({
    name: j.name,
    canonical: j.endSite ? null : canonical[i]!,
    parent: j.parent,
    segment: j.offset,
    side: side[i]!,
    twin: twin[i]!,
  }));
  return {
    clip: {
      name: file,
      source: 'bvh',
      fps: Math.round((1 / frameTime) * 1000) / 1000,
      nFrames: N,
      joints: clipJoints,
      rotations,
      rootPosition,
      metresPerUnit: guessMetresPerUnit(joints),
      segmentConvention: 'parent',
      frameNumbers,
    },
    trimmed,
    rows,
  };
}

/**
 * Leading rest-pose rows. A T-pose first row shows as a jump: its change to the next row is
 * many times the take's typical (median) change per row. The Daz release then blends from
 * the T-pose into the take over a few rows, each still changing far faster than the take;
 * those rows are trimmed too (at most 12). A take without a T-pose starts with ordinary steps
 * and loses nothing.
 */
function restPoseRows(values: Float64Array, rows: number, nChannels: number, joints: BvhJoint[]): number {
  if (rows < 8) return 0;
  const rotChannels: number[] = [];
  for (const j of joints) j.channels.forEach((kind, c) => { if (kind >= 3) rotChannels.push(j.channelStart + c); });
  const step = (r: number): number => {
    let s = 0;
    for (const c of rotChannels) {
      let d = Math.abs(values[r * nChannels + c]! - values[(r - 1) * nChannels + c]!);
      if (d > 180) d = 360 - (d % 360); // Euler angles wrap
      s += d;
    }
    return s;
  };
  const sample: number[] = [];
  for (let r = 13; r < Math.min(rows, 2000); r++) sample.push(step(r));
  if (sample.length < 4) return 0;
  sample.sort((a, b) => a - b);
  const median = sample[sample.length >> 1]!;
  if (!(step(1) > 4 * median)) return 0;
  let trimmed = 1;
  while (trimmed < 12 && trimmed + 1 < rows && step(trimmed + 1) > 2 * median) trimmed++;
  return trimmed;
}
