/**
 * ASF (Acclaim skeleton) parser. Pure: text in, Skeleton out; errors name file and line.
 */
import { InputError, assertText } from './errors';
import { DEG } from '../lib/constants';

export type Axis = 0 | 1 | 2;

export interface AsfBone {
  name: string;
  /** Unit direction of the bone in the world rest frame. */
  direction: [number, number, number];
  /** Length in ASF units (already divided by nothing: file value). */
  length: number;
  /** Bone frame Euler angles in radians and their order. */
  axis: [number, number, number];
  axisOrder: Axis[];
  /** Rotational degrees of freedom in file order (0 = rx, 1 = ry, 2 = rz). */
  dof: Axis[];
  parent: number;
  children: number[];
  /** Line of the bone's `begin`, for messages. */
  line: number;
}

export interface AsfSkeleton {
  file: string;
  name: string;
  /** `:units length`: ASF unit = inches / lengthScale (CMU: 0.45). */
  lengthScale: number;
  angleUnit: 'deg' | 'rad';
  /** Root channel order, e.g. ['TX','TY','TZ','RX','RY','RZ']. */
  rootOrder: string[];
  rootAxisOrder: Axis[];
  rootPosition: [number, number, number];
  /** Root orientation angles in radians. */
  rootOrientation: [number, number, number];
  /** bones[0] is the root (direction 0, length 0). */
  bones: AsfBone[];
  byName: Map<string, number>;
}

const AXIS_OF: Record<string, Axis> = { x: 0, y: 1, z: 2 };

function parseAxisOrder(file: string, line: number, token: string): Axis[] {
  const t = token.toLowerCase();
  if (!/^[xyz]{3}$/.test(t) || new Set(t).size !== 3) {
    throw new InputError(file, line, `bad axis order "${token}" (expected e.g. XYZ)`);
  }
  return [...t].map((c) => AXIS_OF[c]!);
}

function num(file: string, line: number, token: string | undefined, what: string): number {
  const v = token === undefined ? NaN : Number(token);
  if (!Number.isFinite(v)) {
    throw new InputError(file, line, `${what}: expected a finite number, got "${token ?? ''}"`);
  }
  return v;
}

export function parseAsf(text: string, file = 'skeleton.asf'): AsfSkeleton {
  assertText(file, text);
  const lines = text.split(/\r?\n/);
  const sk: AsfSkeleton = {
    file,
    name: '',
    lengthScale: 1,
    angleUnit: 'deg',
    rootOrder: ['TX', 'TY', 'TZ', 'RX', 'RY', 'RZ'],
    rootAxisOrder: [0, 1, 2],
    rootPosition: [0, 0, 0],
    rootOrientation: [0, 0, 0],
    bones: [],
    byName: new Map(),
  };
  const rootBone: AsfBone = {
    name: 'root', direction: [0, 0, 0], length: 0, axis: [0, 0, 0], axisOrder: [0, 1, 2],
    dof: [], parent: -1, children: [], line: 0,
  };
  sk.bones.push(rootBone);
  sk.byName.set('root', 0);

  type Section = '' | 'units' | 'root' | 'bonedata' | 'hierarchy' | 'other';
  let section: Section = '';
  let bone: AsfBone | null = null;
  let rawAxis: [number, number, number] = [0, 0, 0];
  const pendingAxis: Array<{ bone: AsfBone; raw: [number, number, number] }> = [];
  let rootOrientationRaw: [number, number, number] = [0, 0, 0];
  let inLimits = false;
  let sawBonedata = false;
  let sawHierarchy = false;
  const hierarchyLines: Array<{ line: number; tokens: string[] }> = [];
  let hierarchyOpen = false;

  for (let li = 0; li < lines.length; li++) {
    const lineNo = li + 1;
    const raw = lines[li]!;
    const hash = raw.indexOf('#');
    const content = (hash >= 0 ? raw.slice(0, hash) : raw).trim();
    if (content === '') continue;
    if (content.startsWith(':')) {
      const [kw, ...rest] = content.split(/\s+/);
      inLimits = false;
      switch (kw!.toLowerCase()) {
        case ':version': section = 'other'; break;
        case ':name': sk.name = rest.join(' '); section = 'other'; break;
        case ':units': section = 'units'; break;
        case ':documentation': section = 'other'; break;
        case ':root': section = 'root'; break;
        case ':bonedata': section = 'bonedata'; sawBonedata = true; break;
        case ':hierarchy': section = 'hierarchy'; sawHierarchy = true; break;
        default: section = 'other';
      }
      continue;
    }
    const tokens = content.split(/\s+/);
    const key = tokens[0]!.toLowerCase();
    if (section === 'units') {
      if (key === 'length') sk.lengthScale = num(file, lineNo, tokens[1], 'units length');
      else if (key === 'angle') {
        const u = (tokens[1] ?? '').toLowerCase();
        if (u.startsWith('deg')) sk.angleUnit = 'deg';
        else if (u.startsWith('rad')) sk.angleUnit = 'rad';
        else throw new InputError(file, lineNo, `unknown angle unit "${tokens[1] ?? ''}"`);
      }
    } else if (section === 'root') {
      if (key === 'order') {
        const order = tokens.slice(1).map((t) => t.toUpperCase());
        for (const t of order) {
          if (!/^[TR][XYZ]$/.test(t)) throw new InputError(file, lineNo, `bad root channel "${t}"`);
        }
        sk.rootOrder = order;
      } else if (key === 'axis') {
        sk.rootAxisOrder = parseAxisOrder(file, lineNo, tokens[1] ?? '');
      } else if (key === 'position') {
        sk.rootPosition = [0, 1, 2].map((k) => num(file, lineNo, tokens[k + 1], 'root position')) as [number, number, number];
      } else if (key === 'orientation') {
        rootOrientationRaw = [0, 1, 2].map((k) => num(file, lineNo, tokens[k + 1], 'root orientation')) as [number, number, number];
      }
    } else if (section === 'bonedata') {
      if (key === 'begin') {
        if (bone) throw new InputError(file, lineNo, `"begin" inside bone "${bone.name}" (missing "end")`);
        bone = { name: '', direction: [0, 1, 0], length: 0, axis: [0, 0, 0], axisOrder: [0, 1, 2], dof: [], parent: -1, children: [], line: lineNo };
        rawAxis = [0, 0, 0];
        inLimits = false;
        continue;
      }
      if (!bone) throw new InputError(file, lineNo, `"${tokens[0]}" outside a bone's begin/end`);
      if (key === 'end') {
        if (!bone.name) throw new InputError(file, bone.line, 'bone without a name');
        if (sk.byName.has(bone.name)) throw new InputError(file, bone.line, `bone "${bone.name}" defined twice`);
        sk.byName.set(bone.name, sk.bones.length);
        sk.bones.push(bone);
        pendingAxis.push({ bone, raw: rawAxis });
        bone = null;
        inLimits = false;
        continue;
      }
      if (key === 'limits' || (inLimits && tokens[0]!.startsWith('('))) { inLimits = true; continue; }
      inLimits = false;
      if (key === 'id') continue;
      if (key === 'name') bone.name = tokens[1] ?? '';
      else if (key === 'direction') {
        const d = [0, 1, 2].map((k) => num(file, lineNo, tokens[k + 1], 'direction'));
        const n = Math.hypot(d[0]!, d[1]!, d[2]!);
        bone.direction = (n > 0 ? d.map((v) => v / n) : [0, 0, 0]) as [number, number, number];
      } else if (key === 'length') bone.length = num(file, lineNo, tokens[1], 'length');
      else if (key === 'axis') {
        rawAxis = [0, 1, 2].map((k) => num(file, lineNo, tokens[k + 1], 'axis')) as [number, number, number];
        bone.axisOrder = parseAxisOrder(file, lineNo, tokens[4] ?? 'XYZ');
      } else if (key === 'dof') {
        bone.dof = tokens.slice(1).map((t) => {
          const m = /^r([xyz])$/i.exec(t);
          if (!m) {
            if (/^(t[xyz]|l)$/i.test(t)) throw new InputError(file, lineNo, `unsupported dof "${t}" (only rx ry rz on bones)`);
            throw new InputError(file, lineNo, `unknown dof "${t}"`);
          }
          return AXIS_OF[m[1]!.toLowerCase()]!;
        });
      } else if (key === 'bodymass' || key === 'cofmass') {
        // not used by the analysis
      } else {
        throw new InputError(file, lineNo, `unknown bone field "${tokens[0]}"`);
      }
    } else if (section === 'hierarchy') {
      if (key === 'begin') { hierarchyOpen = true; continue; }
      if (key === 'end') { hierarchyOpen = false; continue; }
      if (!hierarchyOpen) throw new InputError(file, lineNo, 'hierarchy line outside begin/end');
      hierarchyLines.push({ line: lineNo, tokens });
    }
  }
  if (bone) throw new InputError(file, bone.line, `bone "${bone.name || '?'}" has no "end" (truncated file?)`);
  if (!sawBonedata) throw new InputError(file, 0, 'no :bonedata section: not an ASF skeleton');
  if (!sawHierarchy) throw new InputError(file, 0, 'no :hierarchy section (truncated file?)');
  if (hierarchyOpen) throw new InputError(file, lines.length, 'hierarchy has no "end" (truncated file?)');

  const toRad = sk.angleUnit === 'deg' ? DEG : 1;
  for (const { bone: b, raw } of pendingAxis) b.axis = [raw[0] * toRad, raw[1] * toRad, raw[2] * toRad];
  sk.rootOrientation = [rootOrientationRaw[0] * toRad, rootOrientationRaw[1] * toRad, rootOrientationRaw[2] * toRad];

  for (const { line, tokens } of hierarchyLines) {
    const p = sk.byName.get(tokens[0]!);
    if (p === undefined) throw new InputError(file, line, `hierarchy names unknown parent "${tokens[0]}"`);
    for (const childName of tokens.slice(1)) {
      const c = sk.byName.get(childName);
      if (c === undefined) throw new InputError(file, line, `hierarchy names unknown bone "${childName}"`);
      if (c === 0) throw new InputError(file, line, 'the root cannot be a child');
      if (sk.bones[c]!.parent !== -1) throw new InputError(file, line, `bone "${childName}" has two parents`);
      sk.bones[c]!.parent = p;
      sk.bones[p]!.children.push(c);
    }
  }
  // Every bone must reach the root; a cycle never does.
  for (let i = 1; i < sk.bones.length; i++) {
    const b = sk.bones[i]!;
    if (b.parent === -1) throw new InputError(file, b.line, `bone "${b.name}" is not in the hierarchy`);
    let k = i;
    for (let steps = 0; k !== 0; steps++) {
      if (steps > sk.bones.length) {
        const hl = hierarchyLines.find((h) => h.tokens.slice(1).includes(b.name));
        throw new InputError(file, hl?.line ?? b.line, `hierarchy has a cycle through "${b.name}"`);
      }
      k = sk.bones[k]!.parent;
    }
  }
  return sk;
}
