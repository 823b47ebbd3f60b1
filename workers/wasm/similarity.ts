// @shared-memory
// D and D* (MATH.md §4) for a rectangle of frame pairs, in AssemblyScript with SIMD.
//
// Layout (STACK.md: layout matters more than anything): the tile's COLUMN frames are packed
// frames-across-lanes, four frames per v128 and one v128 per quaternion component, so one
// block of four output cells needs no horizontal sums and is stored with one v128.store.
// ROW frames are broadcast (load32_splat) from a small per-row buffer, and two rows share
// every column load.
//
// Joints are visited as "terms" in a fixed order: the axial joints first, then each limb
// joint immediately followed by its twin. For an axial joint the mirror W only flips y and z,
// so with P = w·w' + x·x' and Q = y·y' + z·z' the two dots are P + Q (for D) and P − Q (for
// D*). For a twin pair (k, t), D* needs q_ak · W(q_bt) = P(ak, bt) − Q(ak, bt), i.e. the same
// column data read with the other row joint.
//
// Weights are folded into the ROW side: w_k·|q_ak·q_bk| = |(w_k q_ak)·q_bk|, and the D* term
// of row joint k also carries w_k (D*_ab = Σ_k w_k d(q_ak, (WΨ_b)_k)), so scaling row joint
// k by w_k serves D and D* with unequal weights too. Then D = Σw − Σ|dot| per cell.
//
// No allocation here: the host lays out memory and passes pointers, so several instances
// (one per worker) can share one imported memory.

/** First byte the host may use (after static data). */
export function heapBase(): usize {
  return __heap_base;
}

/**
 * Packs columns j = j0 + c·step, c < cols, of Ψ (nFrames × J × 4 f32 at `psi`) into
 * frames-across-lanes blocks at `dst`: block b, term s, component c at
 * dst + ((b·nTerms + s)·4 + c)·16, lane = frame − 4b. Lanes past `cols` are zero.
 * `order` (nTerms i32) gives the joint of each term.
 */
export function packColumns(psi: usize, J: i32, order: usize, nTerms: i32, j0: i32, step: i32, cols: i32, dst: usize): void {
  const nBlocks = (cols + 3) >> 2;
  const frameBytes = <usize>J << 4;
  for (let b = 0; b < nBlocks; b++) {
    const blockBase = dst + ((<usize>b * <usize>nTerms) << 6);
    for (let lane = 0; lane < 4; lane++) {
      const c = (b << 2) + lane;
      const laneBase = blockBase + (<usize>lane << 2);
      if (c < cols) {
        const src = psi + <usize>(j0 + c * step) * frameBytes;
        for (let s = 0; s < nTerms; s++) {
          const q = src + (<usize>load<i32>(order + (<usize>s << 2)) << 4);
          const d = laneBase + (<usize>s << 6);
          store<f32>(d, load<f32>(q));
          store<f32>(d, load<f32>(q, 4), 16);
          store<f32>(d, load<f32>(q, 8), 32);
          store<f32>(d, load<f32>(q, 12), 48);
        }
      } else {
        for (let s = 0; s < nTerms; s++) {
          const d = laneBase + (<usize>s << 6);
          store<f32>(d, 0);
          store<f32>(d, 0, 16);
          store<f32>(d, 0, 32);
          store<f32>(d, 0, 48);
        }
      }
    }
  }
}

/**
 * Packs rows i = i0 + r·step, r < rows, into `dst` (rows × nTerms × 4 f32), each term's
 * quaternion scaled by its weight (`weights`: nTerms f32, in term order).
 */
export function packRows(psi: usize, J: i32, order: usize, weights: usize, nTerms: i32, i0: i32, step: i32, rows: i32, dst: usize): void {
  const frameBytes = <usize>J << 4;
  let d = dst;
  for (let r = 0; r < rows; r++) {
    const src = psi + <usize>(i0 + r * step) * frameBytes;
    for (let s = 0; s < nTerms; s++) {
      const q = src + (<usize>load<i32>(order + (<usize>s << 2)) << 4);
      const w = load<f32>(weights + (<usize>s << 2));
      store<f32>(d, w * load<f32>(q));
      store<f32>(d, w * load<f32>(q, 4), 4);
      store<f32>(d, w * load<f32>(q, 8), 8);
      store<f32>(d, w * load<f32>(q, 12), 12);
      d += 16;
    }
  }
}

// w·w' + x·x' of a broadcast row quaternion at `a` against four column frames c0, c1.
// @ts-ignore: decorator
@inline function pPart(a: usize, c0: v128, c1: v128): v128 {
  return f32x4.add(f32x4.mul(v128.load32_splat(a), c0), f32x4.mul(v128.load32_splat(a, 4), c1));
}

// y·y' + z·z'
// @ts-ignore: decorator
@inline function qPart(a: usize, c2: v128, c3: v128): v128 {
  return f32x4.add(f32x4.mul(v128.load32_splat(a, 8), c2), f32x4.mul(v128.load32_splat(a, 12), c3));
}

// Stores the first `n` (1..3) lanes of v at p.
// @ts-ignore: decorator
@inline function storeLanes(p: usize, v: v128, n: i32): void {
  v128.store32_lane(p, v, 0);
  if (n > 1) v128.store32_lane(p, v, 1, 4);
  if (n > 2) v128.store32_lane(p, v, 2, 8);
}

/**
 * D (at outD) and D* (at outS) for `rows` packed rows (rowBuf, from packRows) against `cols`
 * packed columns (colBuf, from packColumns). Output row r starts at out + r·outStride floats.
 * `wsum` = Σ weights (D = Σ w_k (1 − |dot_k|) = wsum − Σ |w_k dot_k|).
 */
export function tileRows(rowBuf: usize, nAxial: i32, nPairs: i32, rows: i32, colBuf: usize, cols: i32,
                         outD: usize, outS: usize, outStride: i32, wsum: f32): void {
  const nTerms = nAxial + 2 * nPairs;
  const rowBytes = <usize>nTerms << 4;
  const blockBytes = <usize>nTerms << 6;
  const full = cols >> 2;
  const rem = cols & 3;
  const nBlocks = (cols + 3) >> 2;
  const W = f32x4.splat(wsum);
  const strideBytes = <usize>outStride << 2;
  let r = 0;
  for (; r + 2 <= rows; r += 2) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const a1 = a0 + rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    const od1 = od0 + strideBytes;
    const os0 = outS + <usize>r * strideBytes;
    const os1 = os0 + strideBytes;
    let col = colBuf;
    for (let b = 0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let s0 = f32x4.splat(0);
      let d1 = f32x4.splat(0);
      let s1 = f32x4.splat(0);
      let p0 = a0;
      let p1 = a1;
      for (let k = 0; k < nAxial; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        let P = pPart(p0, c0, c1);
        let Q = qPart(p0, c2, c3);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(P, Q)));
        s0 = f32x4.add(s0, f32x4.abs(f32x4.sub(P, Q)));
        P = pPart(p1, c0, c1);
        Q = qPart(p1, c2, c3);
        d1 = f32x4.add(d1, f32x4.abs(f32x4.add(P, Q)));
        s1 = f32x4.add(s1, f32x4.abs(f32x4.sub(P, Q)));
        col += 64;
        p0 += 16;
        p1 += 16;
      }
      for (let k = 0; k < nPairs; k++) {
        // Column joint k: D with row joint k, D* with row twin t (row t · W(column k)).
        let c0 = v128.load(col);
        let c1 = v128.load(col, 16);
        let c2 = v128.load(col, 32);
        let c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(pPart(p0, c0, c1), qPart(p0, c2, c3))));
        s0 = f32x4.add(s0, f32x4.abs(f32x4.sub(pPart(p0 + 16, c0, c1), qPart(p0 + 16, c2, c3))));
        d1 = f32x4.add(d1, f32x4.abs(f32x4.add(pPart(p1, c0, c1), qPart(p1, c2, c3))));
        s1 = f32x4.add(s1, f32x4.abs(f32x4.sub(pPart(p1 + 16, c0, c1), qPart(p1 + 16, c2, c3))));
        // Column twin t: D with row t, D* with row k.
        c0 = v128.load(col, 64);
        c1 = v128.load(col, 80);
        c2 = v128.load(col, 96);
        c3 = v128.load(col, 112);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(pPart(p0 + 16, c0, c1), qPart(p0 + 16, c2, c3))));
        s0 = f32x4.add(s0, f32x4.abs(f32x4.sub(pPart(p0, c0, c1), qPart(p0, c2, c3))));
        d1 = f32x4.add(d1, f32x4.abs(f32x4.add(pPart(p1 + 16, c0, c1), qPart(p1 + 16, c2, c3))));
        s1 = f32x4.add(s1, f32x4.abs(f32x4.sub(pPart(p1, c0, c1), qPart(p1, c2, c3))));
        col += 128;
        p0 += 32;
        p1 += 32;
      }
      const o = <usize>b << 4;
      if (b < full) {
        v128.store(od0 + o, f32x4.sub(W, d0));
        v128.store(od1 + o, f32x4.sub(W, d1));
        v128.store(os0 + o, f32x4.sub(W, s0));
        v128.store(os1 + o, f32x4.sub(W, s1));
      } else {
        storeLanes(od0 + o, f32x4.sub(W, d0), rem);
        storeLanes(od1 + o, f32x4.sub(W, d1), rem);
        storeLanes(os0 + o, f32x4.sub(W, s0), rem);
        storeLanes(os1 + o, f32x4.sub(W, s1), rem);
      }
    }
  }
  if (r < rows) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    const os0 = outS + <usize>r * strideBytes;
    let col = colBuf;
    for (let b = 0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let s0 = f32x4.splat(0);
      let p0 = a0;
      for (let k = 0; k < nAxial; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        const P = pPart(p0, c0, c1);
        const Q = qPart(p0, c2, c3);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(P, Q)));
        s0 = f32x4.add(s0, f32x4.abs(f32x4.sub(P, Q)));
        col += 64;
        p0 += 16;
      }
      for (let k = 0; k < nPairs; k++) {
        let c0 = v128.load(col);
        let c1 = v128.load(col, 16);
        let c2 = v128.load(col, 32);
        let c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(pPart(p0, c0, c1), qPart(p0, c2, c3))));
        s0 = f32x4.add(s0, f32x4.abs(f32x4.sub(pPart(p0 + 16, c0, c1), qPart(p0 + 16, c2, c3))));
        c0 = v128.load(col, 64);
        c1 = v128.load(col, 80);
        c2 = v128.load(col, 96);
        c3 = v128.load(col, 112);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(pPart(p0 + 16, c0, c1), qPart(p0 + 16, c2, c3))));
        s0 = f32x4.add(s0, f32x4.abs(f32x4.sub(pPart(p0, c0, c1), qPart(p0, c2, c3))));
        col += 128;
        p0 += 32;
      }
      const o = <usize>b << 4;
      if (b < full) {
        v128.store(od0 + o, f32x4.sub(W, d0));
        v128.store(os0 + o, f32x4.sub(W, s0));
      } else {
        storeLanes(od0 + o, f32x4.sub(W, d0), rem);
        storeLanes(os0 + o, f32x4.sub(W, s0), rem);
      }
    }
  }
}

/** D alone (no mirror): same layout as tileRows, for callers that do not need D*. */
export function tileRowsD(rowBuf: usize, nTerms: i32, rows: i32, colBuf: usize, cols: i32,
                          outD: usize, outStride: i32, wsum: f32): void {
  const rowBytes = <usize>nTerms << 4;
  const full = cols >> 2;
  const rem = cols & 3;
  const nBlocks = (cols + 3) >> 2;
  const W = f32x4.splat(wsum);
  const strideBytes = <usize>outStride << 2;
  let r = 0;
  for (; r + 2 <= rows; r += 2) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const a1 = a0 + rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    const od1 = od0 + strideBytes;
    let col = colBuf;
    for (let b = 0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let d1 = f32x4.splat(0);
      let p0 = a0;
      let p1 = a1;
      for (let k = 0; k < nTerms; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(pPart(p0, c0, c1), qPart(p0, c2, c3))));
        d1 = f32x4.add(d1, f32x4.abs(f32x4.add(pPart(p1, c0, c1), qPart(p1, c2, c3))));
        col += 64;
        p0 += 16;
        p1 += 16;
      }
      const o = <usize>b << 4;
      if (b < full) {
        v128.store(od0 + o, f32x4.sub(W, d0));
        v128.store(od1 + o, f32x4.sub(W, d1));
      } else {
        storeLanes(od0 + o, f32x4.sub(W, d0), rem);
        storeLanes(od1 + o, f32x4.sub(W, d1), rem);
      }
    }
  }
  if (r < rows) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    let col = colBuf;
    for (let b = 0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let p0 = a0;
      for (let k = 0; k < nTerms; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, f32x4.abs(f32x4.add(pPart(p0, c0, c1), qPart(p0, c2, c3))));
        col += 64;
        p0 += 16;
      }
      const o = <usize>b << 4;
      if (b < full) v128.store(od0 + o, f32x4.sub(W, d0));
      else storeLanes(od0 + o, f32x4.sub(W, d0), rem);
    }
  }
}
