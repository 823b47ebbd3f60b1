import { describe, expect, it } from 'vitest';
import { parseAsf } from '../../src/mocap/asf';
import { AmcParser, parseAmc } from '../../src/mocap/amc';
import { clipFromAmc } from '../../src/mocap/clip';
import { parseBvh } from '../../src/mocap/bvh';
import { bodyState } from '../../src/mocap/state';
import { jointPositions } from '../../src/mocap/kinematics';
import { scanNumbers } from '../../src/mocap/numbers';
import { THESIS_JOINTS } from '../../src/mocap/names';
import { describeData, listData, readData } from '../dataDir';

describe('number scanner', () => {
  it('reads the shapes CMU files use, exactly as Number() does', () => {
    const text = ' -1.43125e-014 7.62852e-016 12 -0.5 +3.25 1e3 .5 -.25 0.000001 123456.789012 1.7976931348623157e308 ';
    const out = new Float64Array(16);
    const r = { count: 0, badAt: -1 };
    scanNumbers(text, 0, text.length, out, 0, 16, r);
    const expected = text.trim().split(/\s+/).map(Number);
    expect(r.badAt).toBe(-1);
    expect(r.count).toBe(expected.length);
    expected.forEach((v, k) => expect(out[k]).toBe(v));
  });
  it('flags tokens that are not finite numbers', () => {
    for (const bad of ['1.2.3', 'nan', 'NaN', 'inf', '-Infinity', '1e', '12abc', '--1', '1e999']) {
      const r = { count: 0, badAt: -1 };
      scanNumbers(`0 ${bad} 1`, 0, bad.length + 4, new Float64Array(4), 0, 4, r);
      expect(r.badAt, bad).toBe(2);
    }
  });
});

describeData('ASF on every real CMU skeleton', () => {
  const files = listData('.asf', 'cmu', 'asf');
  it.each(files)('%s', (f) => {
    const sk = parseAsf(readData('cmu', 'asf', f), f);
    expect(sk.bones.length).toBe(31); // root + 30 bones
    expect(sk.lengthScale).toBeCloseTo(0.45);
    expect(sk.angleUnit).toBe('deg');
    expect(sk.rootOrder).toEqual(['TX', 'TY', 'TZ', 'RX', 'RY', 'RZ']);
    const femur = sk.bones[sk.byName.get('lfemur')!]!;
    expect(sk.bones[femur.parent]!.name).toBe('lhipjoint');
    expect(femur.dof).toEqual([0, 1, 2]);
    expect(Math.hypot(...femur.direction)).toBeCloseTo(1, 9);
    expect(sk.bones[sk.byName.get('lhipjoint')!]!.dof).toEqual([]);
  });
});

describeData('AMC on real CMU trials', () => {
  it('parses CRLF (16_15) and LF (07_03) files alike, with the right frame counts', () => {
    const a = parseAmc(readData('cmu', 'amc', '16_15.amc'), parseAsf(readData('cmu', 'asf', '16.asf'), '16.asf'), '16_15.amc');
    const b = parseAmc(readData('cmu', 'amc', '07_03.amc'), parseAsf(readData('cmu', 'asf', '07.asf'), '07.asf'), '07_03.amc');
    expect(a.nFrames).toBe(471);
    expect(b.nFrames).toBe(415);
    expect(a.frameNumbers[0]).toBe(1);
    expect(a.frameNumbers[470]).toBe(471);
    expect(a.channelsPerFrame).toBe(62);
    expect(a.angleUnit).toBe('deg');
  });
  it('gives the same values whatever the chunk boundaries', () => {
    const sk = parseAsf(readData('cmu', 'asf', '09.asf'), '09.asf');
    const text = readData('cmu', 'amc', '09_06.amc');
    const whole = parseAmc(text, sk, '09_06.amc');
    const p = new AmcParser(sk, '09_06.amc');
    for (let k = 0; k < text.length; k += 997) p.push(text.slice(k, k + 997));
    const chunked = p.finish();
    expect(chunked.nFrames).toBe(141);
    expect(Array.from(chunked.values)).toEqual(Array.from(whole.values));
  });
  it('puts a walking subject on the floor at a human height (forward kinematics)', () => {
    const sk = parseAsf(readData('cmu', 'asf', '07.asf'), '07.asf');
    const clip = clipFromAmc(sk, parseAmc(readData('cmu', 'amc', '07_03.amc'), sk, '07_03.amc'));
    const pos = jointPositions(clip, 100);
    const ys = clip.joints.map((_, j) => pos[j * 3 + 1]!);
    const head = ys[clip.joints.findIndex((j) => j.name === 'head')]!;
    const toes = Math.min(ys[clip.joints.findIndex((j) => j.name === 'ltoes')]!, ys[clip.joints.findIndex((j) => j.name === 'rtoes')]!);
    expect(head - toes).toBeGreaterThan(1.4);
    expect(head - toes).toBeLessThan(1.9);
  });
});

describeData('BVH releases', () => {
  // The BVH prints angles to 4 decimals (-3.2316 where the AMC has -3.23164): a rounding of
  // up to 5e-5° per angle, ~1e-6 in a quaternion. Agreement beyond that is not in the files;
  // the 1e-9 check of our Ψ is against the independent reference vectors (vectors.test.ts).
  it('cgspeed 01_01.bvh and 01_01.amc give the same Ψ to the BVH\'s printed precision (T-pose row trimmed)', () => {
    const sk = parseAsf(readData('cmu', 'asf', '01.asf'), '01.asf');
    const amc = bodyState(clipFromAmc(sk, parseAmc(readData('cmu', 'amc', '01_01.amc'), sk, '01_01.amc')));
    const bvh = parseBvh(readData('cmu', 'bvh', '01_01.bvh'), '01_01.bvh');
    expect(bvh.rows).toBe(2752);
    expect(bvh.trimmed).toBe(1);
    const b = bodyState(bvh.clip);
    expect(b.joints).toEqual(amc.joints);
    expect(b.nFrames).toBe(amc.nFrames);
    let max = 0;
    for (let k = 0; k < amc.psi.length; k++) max = Math.max(max, Math.abs(amc.psi[k]! - b.psi[k]!));
    expect(max).toBeLessThan(2e-6);
    expect(max).toBeGreaterThan(0); // two files, two roundings: equality would mean one was read twice
    expect(bvh.clip.fps).toBeCloseTo(120, 0);
  });
  it('maps the Daz "hip" release onto 13 joints and trims its T-pose blend', () => {
    const r = parseBvh(readData('cmu', 'bvh', '16_15.daz.bvh'), '16_15.daz.bvh');
    const s = bodyState(r.clip);
    expect(s.joints.length).toBe(13);
    expect(s.missing).toEqual(['thorax', 'upperneck']);
    expect(r.trimmed).toBeGreaterThanOrEqual(1);
    expect(r.trimmed).toBeLessThanOrEqual(8);
    expect(r.clip.nFrames).toBe(472 - r.trimmed);
  });
  it('trims nothing from a release without a T-pose (131_01 3dsMax, 16_15 IMUSim)', () => {
    const max = parseBvh(readData('cmu', 'bvh', '131_01.max.bvh'), '131_01.max.bvh');
    expect(max.trimmed).toBe(0);
    expect(bodyState(max.clip).joints).toEqual([...THESIS_JOINTS]);
    const imu = parseBvh(readData('cmu', 'bvh', '16_15.imusim.bvh'), '16_15.imusim.bvh');
    expect(imu.trimmed).toBe(0);
    expect(bodyState(imu.clip).joints.length).toBe(15);
  });
  // Left and right, against the AMC of the same trial. The whole-body D and D* cannot tell (a
  // left/right swap is an isometry of both), nor can Ψ itself (each release has its own rest
  // pose); what a release cannot change is how far each bone turns between two moments:
  // d_j(a, b) = 1 − |q_a · q_b| is the same whatever constant rest rotation multiplies q.
  // So the BVH's "lfemur" must turn, frame pair by frame pair, as the AMC's lfemur does, not as
  // its rfemur. Frame offsets from the data's manifest: the Daz and cgspeed "Hips" releases
  // prepend one T-pose row, the 3ds Max release and the IMUSim conversion none.
  const pairs = [
    { bvh: '16_15.daz.bvh', asf: '16', amc: '16_15', prepended: 1 },
    { bvh: '07_03.daz.bvh', asf: '07', amc: '07_03', prepended: 1 },
    { bvh: '05_01.daz.bvh', asf: '05', amc: '05_01', prepended: 1 },
    { bvh: '131_01.max.bvh', asf: '131', amc: '131_01', prepended: 0 },
    { bvh: '16_15.imusim.bvh', asf: '16', amc: '16_15', prepended: 0 },
    { bvh: '01_01.bvh', asf: '01', amc: '01_01', prepended: 1 },
  ];
  const SIDED = ['lfemur', 'ltibia', 'lhumerus', 'lradius', 'rfemur', 'rtibia', 'rhumerus', 'rradius'];
  it.each(pairs)('$bvh keeps left and right: each sided bone turns as the AMC\'s bone of that name', ({ bvh, asf, amc, prepended }) => {
    const b = parseBvh(readData('cmu', 'bvh', bvh), bvh);
    const sb = bodyState(b.clip);
    const sk = parseAsf(readData('cmu', 'asf', `${asf}.asf`), `${asf}.asf`);
    const sa = bodyState(clipFromAmc(sk, parseAmc(readData('cmu', 'amc', `${amc}.amc`), sk, `${amc}.amc`)));
    const q = (s: typeof sa, f: number, j: number) => s.psi.subarray((f * s.joints.length + j) * 4, (f * s.joints.length + j) * 4 + 4);
    const turn = (s: typeof sa, f: number, g: number, j: number) => {
      const u = q(s, f, j);
      const v = q(s, g, j);
      return 1 - Math.abs(u[0]! * v[0]! + u[1]! * v[1]! + u[2]! * v[2]! + u[3]! * v[3]!);
    };
    // AMC frame index of each BVH frame (its MOTION row, less the prepended rows).
    const amcFrame = (k: number) => b.clip.frameNumbers[k]! - 1 - prepended;
    for (const name of SIDED) {
      const twinName = (name[0] === 'l' ? 'r' : 'l') + name.slice(1);
      const jb = sb.joints.indexOf(name);
      const ja = sa.joints.indexOf(name);
      const jt = sa.joints.indexOf(twinName);
      expect(jb, `${bvh} maps a joint onto ${name}`).toBeGreaterThanOrEqual(0);
      expect(sb.side[jb], `${bvh} ${name}`).toBe(name[0] === 'l' ? 'left' : 'right');
      let same = 0;
      let crossed = 0;
      let pairsSeen = 0;
      for (let k = 0; k + 40 < sb.nFrames; k += 3) {
        const fa = amcFrame(k);
        const ga = amcFrame(k + 40);
        if (fa < 0 || ga >= sa.nFrames) continue;
        const db = turn(sb, k, k + 40, jb);
        same += Math.abs(db - turn(sa, fa, ga, ja));
        crossed += Math.abs(db - turn(sa, fa, ga, jt));
        pairsSeen++;
      }
      expect(pairsSeen).toBeGreaterThan(100);
      expect(same / pairsSeen, `${bvh} ${name}: follows the AMC's ${name} (${(same / pairsSeen).toExponential(2)}) rather than its ${twinName} (${(crossed / pairsSeen).toExponential(2)})`)
        .toBeLessThan(0.3 * (crossed / pairsSeen));
    }
  });
  it('keeps the T-pose when trimming is off, and --from/--to pick MOTION rows', () => {
    const text = readData('cmu', 'bvh', '01_01.bvh');
    expect(parseBvh(text, '01_01.bvh', { trimRestPose: false }).clip.nFrames).toBe(2752);
    const r = parseBvh(text, '01_01.bvh', { from: 2, to: 601 });
    expect(r.clip.nFrames).toBe(600);
    expect(r.clip.frameNumbers[0]).toBe(2);
  });
});
