import { describe, expect, it } from 'vitest';
import { belongsTo, fileKind, planFiles, subjectOf } from '../../src/mocap/pairing';

const f = (name: string) => ({ name });

describe('pairing dropped files', () => {
  it('reads kinds and CMU subjects from names', () => {
    expect(fileKind('135_04.AMC')).toBe('amc');
    expect(fileKind('x.bvh')).toBe('bvh');
    expect(fileKind('notes.txt')).toBe('other');
    expect(subjectOf('135_04.amc')).toBe(135);
    expect(subjectOf('02.asf')).toBe(2);
    expect(subjectOf('unverified-05_pirouette.amc')).toBe(5);
    expect(subjectOf('walk.amc')).toBeNull();
    expect(belongsTo('02_01.amc', '2.asf')).toBe(true);
    expect(belongsTo('135_04.amc', '13.asf')).toBe(false);
    expect(belongsTo('walk.amc', 'walk.asf')).toBe(true);
  });

  it('gives one clip per AMC with the batch skeleton', () => {
    const asf = f('135.asf');
    const plan = planFiles([f('135_04.amc'), asf, f('135_02.amc'), f('x.bvh')]);
    expect(plan.jobs.map((j) => (j.kind === 'amc' ? `${j.amc.name}+${j.asf.name}` : j.file.name)))
      .toEqual(['135_04.amc+135.asf', '135_02.amc+135.asf', 'x.bvh']);
    expect(plan.skeletons).toEqual([asf]);
    expect(plan.waiting).toEqual([]);
  });

  it('matches subjects when several skeletons come at once', () => {
    const plan = planFiles([f('02.asf'), f('135.asf'), f('135_04.amc'), f('02_01.amc'), f('77_01.amc')]);
    expect(plan.jobs.map((j) => (j.kind === 'amc' ? `${j.amc.name}+${j.asf.name}` : ''))).toEqual(['135_04.amc+135.asf', '02_01.amc+02.asf']);
    expect(plan.waiting.map((x) => x.name)).toEqual(['77_01.amc']);
    expect(plan.notes.join(' ')).toMatch(/77_01\.amc needs its skeleton \(77\.asf\)/);
  });

  it('pairs with a skeleton loaded earlier, saying so', () => {
    const plan = planFiles([f('135_09.amc')], [f('02.asf'), f('135.asf')]);
    expect(plan.jobs).toHaveLength(1);
    expect(plan.jobs[0]).toMatchObject({ kind: 'amc', asf: { name: '135.asf' } });
    expect(plan.notes).toEqual(['135_09.amc paired with 135.asf loaded earlier']);
  });

  it('keeps an AMC waiting until its skeleton comes', () => {
    const first = planFiles([f('135_04.amc')]);
    expect(first.jobs).toEqual([]);
    expect(first.waiting.map((x) => x.name)).toEqual(['135_04.amc']);
    const unrelated = planFiles([f('02.asf')], [], first.waiting);
    expect(unrelated.jobs).toEqual([]);
    expect(unrelated.waiting.map((x) => x.name)).toEqual(['135_04.amc']);
    const second = planFiles([f('135.asf')], [f('02.asf')], unrelated.waiting);
    expect(second.jobs).toHaveLength(1);
    expect(second.notes).toEqual(['135_04.amc paired with 135.asf']);
  });

  it('rejects files that are not motion files, naming them', () => {
    const plan = planFiles([f('photo.png'), f('a.bvh')]);
    expect(plan.rejected.map((x) => x.name)).toEqual(['photo.png']);
    expect(plan.notes).toEqual(['photo.png is not a motion file (.asf, .amc or .bvh)']);
    expect(plan.jobs).toHaveLength(1);
  });
});
