// Mask similarity kernel (docs/conventions.md §6): Z_ij = |ρ_i ∧ ρ_j| / sqrt(|ρ_i| |ρ_j|) and
// Z*_ij = |ρ_i ∧ ρ*_j| / sqrt(|ρ_i| |ρ_j|) on bit-packed, centred body masks.
//
// Memory layout (managed by src/camera/masksKernel.ts): frame f's record sits at
// base + f * (16 + 8 * wpm) bytes: an i32 count |ρ_f| padded to 16 bytes, then the wpm words
// of ρ_f, then the wpm words of its mirror ρ*_f. wpm is a multiple of 4 so every mask is a
// whole number of 16-byte vectors. The mirror is stored rather than computed because
// reversing bits inside rows costs more than the overlap itself.

/** First 16-byte aligned address past the module's static data. */
export function heapBase(): usize {
  return (__heap_base + 15) & ~(<usize>15);
}

// Sum of the 8 u16 lanes. The u16 accumulators cannot overflow: each block of 31 vectors
// adds at most 496 per lane, so up to 132 blocks (4092 vectors) fit; the loader caps grids
// at 360 × 360 (1080 vectors).
// @ts-ignore: decorator
@inline function laneSum(acc: v128): i32 {
  const w = i32x4.extadd_pairwise_i16x8_u(acc);
  return i32x4.extract_lane(w, 0) + i32x4.extract_lane(w, 1) + i32x4.extract_lane(w, 2) + i32x4.extract_lane(w, 3);
}

// @ts-ignore: decorator
@inline function overlap(count: i32, ni: i32, nj: i32): f32 {
  // Same operations, in the same order, as the TypeScript reference: the results are equal bit for bit.
  if (ni == 0 || nj == 0) return 0;
  return <f32>(<f64>count / Math.sqrt(<f64>ni * <f64>nj));
}

/**
 * Z and Z* for rows i = i0, i0+step, … < i1 against columns j = j0, j0+step, … < j1,
 * written row-major as f32 to outZ and outZs. Two columns are done together so each vector
 * of ρ_i is loaded once for four overlaps. Byte-lane popcounts are summed as bytes for up to
 * 31 vectors (31 × 8 < 256) before widening, which saves a widening add per vector.
 */
export function zTile(base: usize, wpm: i32, i0: i32, i1: i32, j0: i32, j1: i32, step: i32, outZ: usize, outZs: usize): void {
  const stride = <usize>(16 + (wpm << 3));
  const maskBytes = <usize>(wpm << 2);
  const nv = wpm >> 2;
  const zero = i16x8.splat(0);
  let o: usize = 0;
  for (let i = i0; i < i1; i += step) {
    const pi = base + <usize>i * stride;
    const ni = load<i32>(pi);
    const ai = pi + 16;
    let j = j0;
    for (; j + step < j1; j += step << 1) {
      const p0 = base + <usize>j * stride;
      const p1 = p0 + <usize>step * stride;
      const b0 = p0 + 16, m0 = b0 + maskBytes;
      const b1 = p1 + 16, m1 = b1 + maskBytes;
      let z0 = zero, s0 = zero, z1 = zero, s1 = zero;
      for (let k0 = 0; k0 < nv; k0 += 31) {
        const k1 = min(nv, k0 + 31);
        let bz0 = zero, bs0 = zero, bz1 = zero, bs1 = zero;
        for (let k = k0; k < k1; k++) {
          const off = <usize>(k << 4);
          const a = v128.load(ai + off);
          bz0 = i8x16.add(bz0, i8x16.popcnt(v128.and(a, v128.load(b0 + off))));
          bs0 = i8x16.add(bs0, i8x16.popcnt(v128.and(a, v128.load(m0 + off))));
          bz1 = i8x16.add(bz1, i8x16.popcnt(v128.and(a, v128.load(b1 + off))));
          bs1 = i8x16.add(bs1, i8x16.popcnt(v128.and(a, v128.load(m1 + off))));
        }
        z0 = i16x8.add(z0, i16x8.extadd_pairwise_i8x16_u(bz0));
        s0 = i16x8.add(s0, i16x8.extadd_pairwise_i8x16_u(bs0));
        z1 = i16x8.add(z1, i16x8.extadd_pairwise_i8x16_u(bz1));
        s1 = i16x8.add(s1, i16x8.extadd_pairwise_i8x16_u(bs1));
      }
      const n0 = load<i32>(p0), n1 = load<i32>(p1);
      store<f32>(outZ + o, overlap(laneSum(z0), ni, n0));
      store<f32>(outZs + o, overlap(laneSum(s0), ni, n0));
      store<f32>(outZ + o + 4, overlap(laneSum(z1), ni, n1));
      store<f32>(outZs + o + 4, overlap(laneSum(s1), ni, n1));
      o += 8;
    }
    if (j < j1) {
      const p0 = base + <usize>j * stride;
      const b0 = p0 + 16, m0 = b0 + maskBytes;
      let z0 = zero, s0 = zero;
      for (let k0 = 0; k0 < nv; k0 += 31) {
        const k1 = min(nv, k0 + 31);
        let bz0 = zero, bs0 = zero;
        for (let k = k0; k < k1; k++) {
          const off = <usize>(k << 4);
          const a = v128.load(ai + off);
          bz0 = i8x16.add(bz0, i8x16.popcnt(v128.and(a, v128.load(b0 + off))));
          bs0 = i8x16.add(bs0, i8x16.popcnt(v128.and(a, v128.load(m0 + off))));
        }
        z0 = i16x8.add(z0, i16x8.extadd_pairwise_i8x16_u(bz0));
        s0 = i16x8.add(s0, i16x8.extadd_pairwise_i8x16_u(bs0));
      }
      const n0 = load<i32>(p0);
      store<f32>(outZ + o, overlap(laneSum(z0), ni, n0));
      store<f32>(outZs + o, overlap(laneSum(s0), ni, n0));
      o += 4;
    }
  }
}

/** Scalar variant (i64 popcount), kept to compare against the vector one in the bench. */
export function zTileScalar(base: usize, wpm: i32, i0: i32, i1: i32, j0: i32, j1: i32, step: i32, outZ: usize, outZs: usize): void {
  const stride = <usize>(16 + (wpm << 3));
  const maskBytes = <usize>(wpm << 2);
  const nw = wpm >> 1;
  let o: usize = 0;
  for (let i = i0; i < i1; i += step) {
    const pi = base + <usize>i * stride;
    const ni = load<i32>(pi);
    const ai = pi + 16;
    for (let j = j0; j < j1; j += step) {
      const pj = base + <usize>j * stride;
      const bj = pj + 16, mj = bj + maskBytes;
      let z: i64 = 0, s: i64 = 0;
      for (let k = 0; k < nw; k++) {
        const off = <usize>(k << 3);
        const a = load<u64>(ai + off);
        z += popcnt<u64>(a & load<u64>(bj + off));
        s += popcnt<u64>(a & load<u64>(mj + off));
      }
      const nj = load<i32>(pj);
      store<f32>(outZ + o, overlap(<i32>z, ni, nj));
      store<f32>(outZs + o, overlap(<i32>s, ni, nj));
      o += 4;
    }
  }
}
