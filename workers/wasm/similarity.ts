// @shared-memory
// D and D* (docs/conventions.md §4.1) for a rectangle of frame pairs,
// in AssemblyScript with SIMD. See docs/similarity-kernel.md for the layout and the costs.
//
// Layout: the tile's COLUMN frames are packed frames-across-lanes, four frames per v128 and
// one v128 per quaternion component, so one block of four output cells needs no horizontal
// sums and is stored with one v128.store. ROW frames are broadcast (load32_splat) from a small
// per-row buffer.
//
// Joints are visited as "terms" in a fixed order: the axial joints first, then each limb
// joint immediately followed by its twin. For an axial joint the mirror W only flips y and z,
// so with P = w·w' + x·x' and Q = y·y' + z·z' the two dots are P + Q (for D) and P − Q (for
// D*): one set of products serves both. For a limb term s (column joint k) D* needs
// q_a,twin(k) · W(q_bk) = P − Q of the same column data against the twin's row term, which
// sits 16 bytes after an even term of a pair and 16 bytes before an odd one.
//
// Weights are folded into the ROW side: w_k·|q_ak·q_bk| = |(w_k q_ak)·q_bk|, and the D* term
// of row joint k also carries w_k, so scaling row joint k by w_k serves D and D* with unequal
// weights too. Then D = Σw − Σ|dot| per cell.
//
// Register budget (x64 has 16 SIMD registers; V8 issues a loop body's loads before its
// arithmetic, so everything one iteration loads is live at once): D alone takes two rows per
// iteration (4 column vectors + 8 broadcasts + 2 sums), D + D* one row and one column term
// (4 + 8 + 2 for a limb term). |x| is an AND with a mask held in a register: f32x4.abs makes
// V8 rebuild its mask every time (three instructions instead of one).
//
// Upper triangle: `diag` is the column of row 0's first wanted cell (row r wants columns
// ≥ diag + r). Blocks of four columns before it are skipped and the cells before it are never
// written (another worker may be filling them in from the other half). A very negative diag
// computes whole rows.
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

// Stores lanes [from, to) of v at p (lane k at p + 4k), one 4-byte store each: an edge block of
// a row (left of its first wanted column, or past the tile's last column) must not touch the
// cells it does not own, which another worker may be writing.
// @ts-ignore: decorator
@inline function storeRange(p: usize, v: v128, from: i32, to: i32): void {
  if (from <= 0 && to > 0) v128.store32_lane(p, v, 0);
  if (from <= 1 && to > 1) v128.store32_lane(p, v, 1, 4);
  if (from <= 2 && to > 2) v128.store32_lane(p, v, 2, 8);
  if (from <= 3 && to > 3) v128.store32_lane(p, v, 3, 12);
}

// One output block: whole when it can be, else lanes [from, to).
// @ts-ignore: decorator
@inline function storeBlock(p: usize, v: v128, from: i32, to: i32): void {
  if (from <= 0 && to >= 4) v128.store(p, v);
  else storeRange(p, v, from, to);
}

// The dot of a broadcast row quaternion at `a` with four column frames (components c0..c3).
// @ts-ignore: decorator
@inline function dotSplat(a: usize, c0: v128, c1: v128, c2: v128, c3: v128): v128 {
  return f32x4.add(
    f32x4.add(f32x4.mul(v128.load32_splat(a), c0), f32x4.mul(v128.load32_splat(a, 4), c1)),
    f32x4.add(f32x4.mul(v128.load32_splat(a, 8), c2), f32x4.mul(v128.load32_splat(a, 12), c3)));
}
// The same against the mirrored columns: P − Q.
// @ts-ignore: decorator
@inline function dotSplatMirror(a: usize, c0: v128, c1: v128, c2: v128, c3: v128): v128 {
  return f32x4.sub(
    f32x4.add(f32x4.mul(v128.load32_splat(a), c0), f32x4.mul(v128.load32_splat(a, 4), c1)),
    f32x4.add(f32x4.mul(v128.load32_splat(a, 8), c2), f32x4.mul(v128.load32_splat(a, 12), c3)));
}

// First block of four columns that row `r` needs (see `diag` above).
// @ts-ignore: decorator
@inline function firstBlock(diag: i32, r: i32): i32 {
  const b = (diag + r) >> 2;
  return b < 0 ? 0 : b;
}

/**
 * D (at outD) and D* (at outS) for `rows` packed rows (rowBuf, from packRows) against `cols`
 * packed columns (colBuf, from packColumns). Output row r starts at out + r·outStride floats.
 * `wsum` = Σ weights (D = Σ w_k (1 − |dot_k|) = wsum − Σ |w_k dot_k|).
 */
export function tileRows(rowBuf: usize, nAxial: i32, nPairs: i32, rows: i32, colBuf: usize, cols: i32,
                         outD: usize, outS: usize, outStride: i32, wsum: f32, diag: i32): void {
  const nLimb = 2 * nPairs;
  const nTerms = nAxial + nLimb;
  const rowBytes = <usize>nTerms << 4;
  const blockBytes = <usize>nTerms << 6;
  const full = cols >> 2;
  const rem = cols & 3;
  const nBlocks = (cols + 3) >> 2;
  const W = f32x4.splat(wsum);
  const M = i32x4.splat(0x7fffffff);
  const strideBytes = <usize>outStride << 2;
  for (let r = 0; r < rows; r++) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    const os0 = outS + <usize>r * strideBytes;
    const b0 = firstBlock(diag, r);
    // Wanted cells of the first block start at lane `lead` (0 for whole rows).
    const lead = diag + r - (b0 << 2);
    let col = colBuf + <usize>b0 * blockBytes;
    for (let b = b0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let s0 = f32x4.splat(0);
      let p0 = a0;
      for (let k = 0; k < nAxial; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        const P = f32x4.add(f32x4.mul(v128.load32_splat(p0), c0), f32x4.mul(v128.load32_splat(p0, 4), c1));
        const Q = f32x4.add(f32x4.mul(v128.load32_splat(p0, 8), c2), f32x4.mul(v128.load32_splat(p0, 12), c3));
        d0 = f32x4.add(d0, v128.and(f32x4.add(P, Q), M));
        s0 = f32x4.add(s0, v128.and(f32x4.sub(P, Q), M));
        col += 64;
        p0 += 16;
      }
      // Limb terms, one column term per iteration: D with its own row term, D* with the twin's
      // row term (the pair partner, 16 bytes after an even term and 16 before an odd one).
      let off: isize = 16;
      for (let k = 0; k < nLimb; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, v128.and(dotSplat(p0, c0, c1, c2, c3), M));
        s0 = f32x4.add(s0, v128.and(dotSplatMirror(<usize>(<isize>p0 + off), c0, c1, c2, c3), M));
        col += 64;
        p0 += 16;
        off = -off;
      }
      const o = <usize>b << 4;
      const from = b == b0 ? lead : 0;
      const to = b < full ? 4 : rem;
      storeBlock(od0 + o, f32x4.sub(W, d0), from, to);
      storeBlock(os0 + o, f32x4.sub(W, s0), from, to);
    }
  }
}

/** D alone (no mirror): same layout as tileRows, for callers that do not need D*. */
export function tileRowsD(rowBuf: usize, nTerms: i32, rows: i32, colBuf: usize, cols: i32,
                          outD: usize, outStride: i32, wsum: f32, diag: i32): void {
  const rowBytes = <usize>nTerms << 4;
  const blockBytes = <usize>nTerms << 6;
  const full = cols >> 2;
  const rem = cols & 3;
  const nBlocks = (cols + 3) >> 2;
  const W = f32x4.splat(wsum);
  const M = i32x4.splat(0x7fffffff);
  const strideBytes = <usize>outStride << 2;
  let r = 0;
  for (; r + 2 <= rows; r += 2) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const a1 = a0 + rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    const od1 = od0 + strideBytes;
    const b0 = firstBlock(diag, r);
    // Wanted cells of the first block start at lane `lead` (0 for whole rows).
    const lead = diag + r - (b0 << 2);
    let col = colBuf + <usize>b0 * blockBytes;
    for (let b = b0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let d1 = f32x4.splat(0);
      let p0 = a0;
      let p1 = a1;
      for (let k = 0; k < nTerms; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, v128.and(dotSplat(p0, c0, c1, c2, c3), M));
        d1 = f32x4.add(d1, v128.and(dotSplat(p1, c0, c1, c2, c3), M));
        col += 64;
        p0 += 16;
        p1 += 16;
      }
      const o = <usize>b << 4;
      const to = b < full ? 4 : rem;
      storeBlock(od0 + o, f32x4.sub(W, d0), b == b0 ? lead : 0, to);
      storeBlock(od1 + o, f32x4.sub(W, d1), b == b0 ? lead + 1 : 0, to);
    }
  }
  if (r < rows) {
    const a0 = rowBuf + <usize>r * rowBytes;
    const od0 = outD + <usize>r * strideBytes;
    const b0 = firstBlock(diag, r);
    // Wanted cells of the first block start at lane `lead` (0 for whole rows).
    const lead = diag + r - (b0 << 2);
    let col = colBuf + <usize>b0 * blockBytes;
    for (let b = b0; b < nBlocks; b++) {
      let d0 = f32x4.splat(0);
      let p0 = a0;
      for (let k = 0; k < nTerms; k++) {
        const c0 = v128.load(col);
        const c1 = v128.load(col, 16);
        const c2 = v128.load(col, 32);
        const c3 = v128.load(col, 48);
        d0 = f32x4.add(d0, v128.and(dotSplat(p0, c0, c1, c2, c3), M));
        col += 64;
        p0 += 16;
      }
      const o = <usize>b << 4;
      storeBlock(od0 + o, f32x4.sub(W, d0), b == b0 ? lead : 0, b < full ? 4 : rem);
    }
  }
}

// The four rows a, b, c, d of a 4 × 4 block, transposed: lane k of output row m is lane m of
// input row k.
// @ts-ignore: decorator
@inline function storeTransposed(dst: usize, dstStride: usize, a: v128, b: v128, c: v128, d: v128): void {
  const t0 = v128.shuffle<i32>(a, b, 0, 4, 1, 5);
  const t1 = v128.shuffle<i32>(a, b, 2, 6, 3, 7);
  const t2 = v128.shuffle<i32>(c, d, 0, 4, 1, 5);
  const t3 = v128.shuffle<i32>(c, d, 2, 6, 3, 7);
  v128.store(dst, v128.shuffle<i32>(t0, t2, 0, 1, 4, 5));
  v128.store(dst + dstStride, v128.shuffle<i32>(t0, t2, 2, 3, 6, 7));
  v128.store(dst + 2 * dstStride, v128.shuffle<i32>(t1, t3, 0, 1, 4, 5));
  v128.store(dst + 3 * dstStride, v128.shuffle<i32>(t1, t3, 2, 3, 6, 7));
}

/** Tile edge of the blocked transpose in mirrorRows: two 32 × 32 float tiles stay in L1. */
const MIRROR_TILE = 32;

/**
 * D and D* are symmetric: copies the upper parts of rows [r0, r1) of the square n × n f32
 * matrix at `m` (row stride `stride` floats) into the lower triangle, M[x][c] = M[c][x] for
 * c in [r0, r1) and x > c. It reads only those rows and writes only lower cells of later rows,
 * which nobody else writes, so a worker can mirror its rows as soon as it has computed them.
 * 4 × 4 blocks are transposed with shuffles, inside 32 × 32 tiles.
 */
export function mirrorRows(m: usize, n: i32, stride: i32, r0: i32, r1: i32): void {
  const sb = <usize>stride << 2;
  for (let C = r0; C < r1; C += MIRROR_TILE) {
    const cEnd = min(r1, C + MIRROR_TILE);
    for (let X = C; X < n; X += MIRROR_TILE) {
      const xEnd = min(n, X + MIRROR_TILE);
      // Source rows c .. c + 3 at a time; destination rows x > c.
      let c = C;
      for (; c + 4 <= cEnd; c += 4) {
        let x = max(X, c + 1);
        // Rows that cross the diagonal of this group of four: cell by cell.
        for (; x < xEnd && x < c + 4; x++) mirrorCells(m, sb, x, c, x);
        for (; x + 4 <= xEnd; x += 4) {
          const src = m + <usize>c * sb + (<usize>x << 2);
          storeTransposed(m + <usize>x * sb + (<usize>c << 2), sb,
            v128.load(src), v128.load(src + sb), v128.load(src + 2 * sb), v128.load(src + 3 * sb));
        }
        for (; x < xEnd; x++) mirrorCells(m, sb, x, c, c + 4);
      }
      for (; c < cEnd; c++) {
        for (let x = max(X, c + 1); x < xEnd; x++) mirrorCells(m, sb, x, c, c + 1);
      }
    }
  }
}

// M[x][c] = M[c][x] for columns c in [c0, c1).
// @ts-ignore: decorator
@inline function mirrorCells(m: usize, sb: usize, x: i32, c0: i32, c1: i32): void {
  const row = m + <usize>x * sb;
  for (let c = c0; c < c1; c++) store<f32>(row + (<usize>c << 2), load<f32>(m + <usize>c * sb + (<usize>x << 2)));
}
