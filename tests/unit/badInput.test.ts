/**
 * A bad-input corpus the tests write themselves: every case must fail with an InputError
 * naming the file, the line and the problem — never a crash, a hang or a silent result.
 */
import { describe, expect, it } from 'vitest';
import { parseAsf } from '../../src/mocap/asf';
import { checkAmcHead, parseAmc } from '../../src/mocap/amc';
import { parseBvh } from '../../src/mocap/bvh';
import { InputError } from '../../src/mocap/errors';

const ASF = `# tiny skeleton
:version 1.10
:name test
:units
  mass 1.0
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name lfemur
     direction 0 -1 0
     length 7
     axis 0 0 20 XYZ
     dof rx ry rz
     limits (-160.0 20.0)
            (-70.0 70.0)
            (-60.0 70.0)
  end
  begin
     id 2
     name rfemur
     direction 0 -1 0
     length 7
     axis 0 0 -20 XYZ
     dof rx ry rz
  end
  begin
     id 3
     name lowerback
     direction 0 1 0
     length 2
     axis 0 0 0 XYZ
     dof rx rz
  end
:hierarchy
  begin
    root lfemur rfemur lowerback
  end
`;

const AMC = `#!OML:ASF F:\\VICON\\USERDATA\\INSTALL\\rory3\\rory3.ASF
:FULLY-SPECIFIED
:DEGREES
1
root 1 17 2 0 90 -1.43125e-014
lfemur 10 0 0
rfemur -10 0 0
lowerback 1 2
2
root 1 17 3 0 91 0
lfemur 12 0 0
rfemur -12 0 0
lowerback 1 2
`;

function errorOf(fn: () => unknown): InputError {
  try {
    fn();
  } catch (e) {
    if (e instanceof InputError) return e;
    throw new Error(`expected an InputError, got ${String(e)}`, { cause: e });
  }
  throw new Error('expected an InputError, but parsing succeeded');
}

const sk = () => parseAsf(ASF, 'test.asf');

describe('the good corpus parses', () => {
  it('ASF + AMC, LF and CRLF', () => {
    expect(parseAmc(AMC, sk(), 'ok.amc').nFrames).toBe(2);
    const crlf = parseAmc(AMC.replace(/\n/g, '\r\n'), parseAsf(ASF.replace(/\n/g, '\r\n'), 'crlf.asf'), 'crlf.amc');
    expect(crlf.nFrames).toBe(2);
    expect(crlf.values[5]).toBe(-1.43125e-14);
  });
});

describe('bad AMC input names file, line and problem', () => {
  const cases: Array<[string, string, number, RegExp]> = [
    ['truncated mid-frame', AMC.slice(0, AMC.indexOf('rfemur -12')), 11, /frame 2 .*has 2 bone lines, earlier frames 4 .*missing rfemur, lowerback/],
    ['truncated mid-line', AMC.slice(0, AMC.indexOf('rfemur -12') + 9), 12, /rfemur.*1 values.*dof says 3/],
    ['a bone missing from the ASF', AMC.replace('lowerback 1 2\n2', 'lclavicle 1 2\n2'), 8, /bone "lclavicle" is not in the skeleton test\.asf/],
    ['wrong number of values', AMC.replace('lfemur 10 0 0', 'lfemur 10 0'), 6, /"lfemur" has 2 values, its ASF dof says 3/],
    ['NaN', AMC.replace('lfemur 12 0 0', 'lfemur 12 NaN 0'), 11, /"NaN" is not a finite number/],
    ['Inf', AMC.replace('rfemur -10 0 0', 'rfemur -10 inf 0'), 7, /"inf" is not a finite number/],
    ['non-consecutive frames', AMC.replace('\n2\n', '\n3\n'), 9, /frame 3 follows frame 1: frames must be consecutive/],
    ['binary garbage', '\u0000\u0001\u0002PK\u0003\u0004garbage', 1, /binary data/],
    ['an empty file', '', 0, /empty/],
    ['bone line before a frame', ':FULLY-SPECIFIED\n:DEGREES\nroot 1 2 3 4 5 6\n', 3, /before the first frame number/],
    ['a bone twice in a frame', AMC.replace('rfemur -10 0 0', 'lfemur -10 0 0'), 7, /"lfemur" appears twice in frame 1/],
    ['no frames', ':FULLY-SPECIFIED\n:DEGREES\n', 2, /no frames/],
  ];
  it.each(cases)('%s', (_name, text, line, problem) => {
    const e = errorOf(() => parseAmc(text, sk(), 'bad.amc'));
    expect(e.file).toBe('bad.amc');
    expect(e.line).toBe(line);
    expect(e.problem).toMatch(problem);
    expect(e.message.startsWith(line > 0 ? `bad.amc:${line}: ` : 'bad.amc: ')).toBe(true);
  });
});

describe('an AMC checked without its skeleton gets the error the parser gives with it', () => {
  const noSkeletonNeeded: Array<[string, string]> = [
    ['binary garbage', '\u0000\u0001\u0002PK\u0003\u0004garbage'],
    ['an empty file', ''],
    ['only blank lines and comments', '\n  \n# nothing\n\n'],
    ['prose, not AMC', 'Dear diary,\ntoday I walked.\n'],
    ['a bone line before a frame', ':FULLY-SPECIFIED\n:DEGREES\nroot 1 2 3 4 5 6\n'],
    ['a bad frame number', ':DEGREES\n12a\nroot 1 2 3 4 5 6\n'],
    ['no frames', ':FULLY-SPECIFIED\n:DEGREES\n'],
    ['random bytes as text', Array.from({ length: 3000 }, (_, k) => String.fromCharCode((k * 37) % 256)).join('')],
  ];
  it.each(noSkeletonNeeded)('%s', (_name, text) => {
    const withSkeleton = errorOf(() => parseAmc(text, sk(), 'x.amc'));
    const without = errorOf(() => checkAmcHead('x.amc', text, true));
    expect(without.message).toBe(withSkeleton.message);
  });

  it('passes what only the skeleton can judge, and a head cut anywhere in a good file', () => {
    // Unknown bones and value counts need the skeleton: the parser finds those.
    expect(() => checkAmcHead('x.amc', AMC.replace('lfemur 10 0 0', 'lclavicle 1'), true)).not.toThrow();
    for (let cut = 1; cut < AMC.length; cut += 7) expect(() => checkAmcHead('x.amc', AMC.slice(0, cut), false)).not.toThrow();
    expect(() => checkAmcHead('x.amc', AMC, true)).not.toThrow();
    // A head that ends before the first frame is not yet "no frames".
    expect(() => checkAmcHead('x.amc', ':FULLY-SPECIFIED\n:DEGREES\n', false)).not.toThrow();
  });
});

describe('bad ASF input names file, line and problem', () => {
  const cases: Array<[string, string, number, RegExp]> = [
    ['a hierarchy cycle', ASF.replace('    root lfemur rfemur lowerback\n', '    root lfemur lowerback\n    rfemur rfemur\n'), 0, /cycle|not in the hierarchy|two parents/],
    ['an unknown parent', ASF.replace('    root lfemur rfemur lowerback\n', '    root lfemur rfemur\n    thorax lowerback\n'), 44, /unknown parent "thorax"/],
    ['an unknown child', ASF.replace('root lfemur rfemur lowerback', 'root lfemur rfemur lowerback ltibia'), 43, /unknown bone "ltibia"/],
    ['truncated inside a bone', ASF.slice(0, ASF.indexOf('name rfemur')), 25, /no "end"/],
    ['a NaN direction', ASF.replace('direction 0 -1 0', 'direction 0 nan 0'), 17, /direction: expected a finite number, got "nan"/],
    ['a bad dof', ASF.replace('dof rx rz', 'dof rx rq'), 39, /unknown dof "rq"/],
    ['binary garbage', 'MZ\u0000\u0000\u0090', 1, /binary/],
    ['an empty file', '', 0, /empty/],
    ['not an ASF', 'hello world\n', 0, /no :bonedata/],
  ];
  it.each(cases)('%s', (_name, text, line, problem) => {
    const e = errorOf(() => parseAsf(text, 'bad.asf'));
    expect(e.file).toBe('bad.asf');
    if (line > 0) expect(e.line).toBe(line);
    expect(e.problem).toMatch(problem);
  });
  it('a cycle is reported on the hierarchy line that closes it', () => {
    // lfemur → lowerback → lfemur: both have a parent, neither reaches the root.
    const text = ASF.replace('    root lfemur rfemur lowerback\n', '    root rfemur\n    lfemur lowerback\n    lowerback lfemur\n');
    const e = errorOf(() => parseAsf(text, 'cycle.asf'));
    expect(e.problem).toMatch(/cycle/);
    expect(e.line).toBeGreaterThanOrEqual(43);
  });
});

const BVH = `HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT LeftUpLeg
  {
    OFFSET 1 -1 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    End Site
    {
      OFFSET 0 -7 0
    }
  }
}
MOTION
Frames: 2
Frame Time: .0083333
0 17 0 0 0 0 1 2 3
0 17 1 0 0 0 1 2 4
`;

describe('bad BVH input names file, line and problem', () => {
  it('the good one parses', () => {
    const r = parseBvh(BVH, 'ok.bvh');
    expect(r.clip.nFrames).toBe(2);
    expect(r.clip.fps).toBeCloseTo(120, 1);
  });
  const cases: Array<[string, string, number, RegExp]> = [
    ['no MOTION section', BVH.slice(0, BVH.indexOf('MOTION')), 16, /expected "MOTION"/],
    ['truncated rows', BVH.slice(0, BVH.lastIndexOf('0 17 1')), 20, /only 1 MOTION rows, "Frames:" says 2/],
    ['short row', BVH.replace('0 17 1 0 0 0 1 2 4', '0 17 1 0 0 0 1 2'), 20, /row 2 has 8 values, the hierarchy has 9 channels/],
    ['NaN in a row', BVH.replace('1 2 4', '1 NaN 4'), 20, /"NaN" is not a finite number/],
    ['unknown channel', BVH.replace('Zrotation Yrotation Xrotation\n    End', 'Zrotation Yrotation Wrotation\n    End'), 9, /unknown channel "Wrotation"/],
    ['unbalanced braces', BVH.replace('  }\n}\nMOTION', '  }\nMOTION'), 15, /MOTION before the hierarchy was closed/],
    ['not a BVH', 'hello\n', 1, /not a BVH file/],
    ['an empty file', '', 0, /empty/],
    ['binary garbage', '\u0000\u00ff\u0001', 1, /binary/],
  ];
  it.each(cases)('%s', (_name, text, line, problem) => {
    const e = errorOf(() => parseBvh(text, 'bad.bvh'));
    expect(e.file).toBe('bad.bvh');
    expect(e.line).toBe(line);
    expect(e.problem).toMatch(problem);
  });
});
