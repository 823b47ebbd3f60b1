/**
 * BVH text for a clip (docs/synthesis.md §7). A BVH source keeps its hierarchy and offsets; an
 * ASF/AMC clip becomes the BVH of the same skeleton — a joint at the start of each bone, its
 * offset the parent bone's segment, an End Site at the tip of each leaf bone — whose rotations
 * are the same L (both formats' rest frames are aligned with the world). Every joint gets
 * Xrotation Yrotation Zrotation (R = Rx · Ry · Rz), the root its position first.
 */
import type { Clip } from '../mocap/types';
import { readQuat } from '../mocap/quat';
import { eulerAngles } from './euler';
import { DEGREES_PER_RADIAN } from '../lib/constants';


interface Node { joint: number; offset: [number, number, number]; children: Node[]; endSite: [number, number, number] | null }

/** The BVH hierarchy of a clip: which joints carry channels, and where each sits. */
function hierarchy(clip: Clip): Node {
  const kids = clip.joints.map(() => [] as number[]);
  clip.joints.forEach((j, i) => { if (j.parent >= 0) kids[j.parent]!.push(i); });
  const root = clip.joints.findIndex((j) => j.parent < 0);
  if (clip.segmentConvention === 'parent') {
    // Parsed from BVH: a childless joint named after its parent + "_end" was an End Site.
    const isEnd = (i: number) => kids[i]!.length === 0 && clip.joints[i]!.parent >= 0 && clip.joints[i]!.name === `${clip.joints[clip.joints[i]!.parent]!.name}_end`;
    const build = (i: number): Node => {
      const ends = kids[i]!.filter(isEnd);
      return {
        joint: i, offset: [...clip.joints[i]!.segment], children: kids[i]!.filter((k) => !isEnd(k)).map(build),
        endSite: ends.length ? [...clip.joints[ends[0]!]!.segment] : null,
      };
    };
    return build(root);
  }
  // ASF: a bone's segment ends it, so a joint's offset is its parent bone's segment.
  const build = (i: number): Node => ({
    joint: i,
    offset: clip.joints[i]!.parent < 0 ? [0, 0, 0] : [...clip.joints[clip.joints[i]!.parent]!.segment],
    children: kids[i]!.map(build),
    endSite: kids[i]!.length === 0 ? [...clip.joints[i]!.segment] : null,
  });
  return build(root);
}

export function writeBvh(clip: Clip): string {
  const top = hierarchy(clip);
  const order: number[] = [];
  const out: string[] = ['HIERARCHY'];
  const v3 = (v: readonly number[]) => v.map(String).join(' ');
  const emit = (n: Node, depth: number) => {
    const pad = '  '.repeat(depth);
    order.push(n.joint);
    out.push(`${pad}${depth === 0 ? 'ROOT' : 'JOINT'} ${clip.joints[n.joint]!.name}`, `${pad}{`, `${pad}  OFFSET ${v3(n.offset)}`);
    out.push(`${pad}  CHANNELS ${depth === 0 ? '6 Xposition Yposition Zposition ' : '3 '}Xrotation Yrotation Zrotation`);
    for (const c of n.children) emit(c, depth + 1);
    if (n.endSite) out.push(`${pad}  End Site`, `${pad}  {`, `${pad}    OFFSET ${v3(n.endSite)}`, `${pad}  }`);
    out.push(`${pad}}`);
  };
  emit(top, 0);
  out.push('MOTION', `Frames: ${clip.nFrames}`, `Frame Time: ${1 / clip.fps}`);
  const nj = clip.joints.length;
  for (let f = 0; f < clip.nFrames; f++) {
    const row: number[] = [clip.rootPosition[f * 3]!, clip.rootPosition[f * 3 + 1]!, clip.rootPosition[f * 3 + 2]!];
    for (const j of order) {
      // R = Rx · Ry · Rz is "about z first, then y, then x" in the parsers' fixed-axes terms.
      const [z, y, x] = eulerAngles(readQuat(clip.rotations, (f * nj + j) * 4), [2, 1, 0]);
      row.push(x! * DEGREES_PER_RADIAN, y! * DEGREES_PER_RADIAN, z! * DEGREES_PER_RADIAN);
    }
    out.push(row.map(String).join(' '));
  }
  return out.join('\n') + '\n';
}
