/**
 * Full-resolution D and D* streamed to .npy files in bands of rows, so N = 10 000 (two 400 MB
 * files) needs a few tens of MB of memory.
 *
 * Square (one recording): only the upper triangle is computed. Band [i0, i1) gives rows
 * i0 … i1 − 1 from their diagonal on, written where they belong, and, transposed, the same
 * numbers as the left parts of every later row (positional writes into the file). Every cell
 * of the file is written exactly once. Rectangle (two recordings): rows written in order.
 */
import { closeSync, openSync, writeSync } from 'node:fs';
import { npyHeader } from '../similarity/npy';
import type { DistanceEngine, EngineResult } from './engine';

/** Bytes of D + D* per band (default). */
const BAND_BYTES = 64 << 20;

function bytesOf(a: Float32Array, from: number, length: number): Uint8Array {
  return new Uint8Array(a.buffer, a.byteOffset + from * 4, length * 4);
}

/** Opens both files and writes their headers; `f` gets (fdD, fdDstar, headerBytes). */
function withFiles(pathD: string, pathDs: string, shape: number[], f: (fd: number, fds: number, header: number) => Promise<void>): Promise<void> {
  const header = npyHeader(shape);
  const fd = openSync(pathD, 'w');
  let fds = -1;
  const close = () => { closeSync(fd); if (fds >= 0) closeSync(fds); };
  try {
    fds = openSync(pathDs, 'w');
    writeSync(fd, header);
    writeSync(fds, header);
  } catch (e) {
    close();
    throw e;
  }
  return f(fd, fds, header.length).finally(close);
}

/** Already computed full matrices (the overview at full resolution): written as they are. */
export function writeWholeNpy(pathD: string, pathDs: string, m: EngineResult): Promise<void> {
  return withFiles(pathD, pathDs, [m.rows, m.cols], async (fd, fds) => {
    writeSync(fd, bytesOf(m.D, 0, m.D.length));
    writeSync(fds, bytesOf(m.Dstar, 0, m.Dstar.length));
  });
}

/** D and D* of the engine's N frames against each other, from the upper triangle only. */
export function writeSymmetricNpy(pathD: string, pathDs: string, N: number, engine: DistanceEngine, bandBytes = BAND_BYTES): Promise<void> {
  const band = Math.max(1, Math.min(N, Math.floor(bandBytes / (8 * Math.max(1, N)))));
  // Transposed band: row c of the file gets band's column c (length ≤ band).
  const tD = new Float32Array(band * N);
  const tS = new Float32Array(band * N);
  return withFiles(pathD, pathDs, [N, N], async (fd, fds, header) => {
    for (let i0 = 0; i0 < N; i0 += band) {
      const i1 = Math.min(N, i0 + band);
      const b = i1 - i0;
      const r = await engine.rect({ i0, i1, j0: i0, j1: N, upper: true });
      const cols = r.cols; // N − i0
      for (let k = 0; k < b; k++) {
        // Row i0 + k from its diagonal (column k of the band) to the end.
        const pos = header + ((i0 + k) * N + i0 + k) * 4;
        writeSync(fd, bytesOf(r.D, k * cols + k, cols - k), 0, (cols - k) * 4, pos);
        writeSync(fds, bytesOf(r.Dstar, k * cols + k, cols - k), 0, (cols - k) * 4, pos);
      }
      transposeBand(r.D, b, cols, tD);
      transposeBand(r.Dstar, b, cols, tS);
      for (let c = 1; c < cols; c++) {
        // Row i0 + c, columns i0 … min(i1, i0 + c) − 1: the band's column c above its diagonal.
        const len = Math.min(b, c);
        const pos = header + ((i0 + c) * N + i0) * 4;
        writeSync(fd, bytesOf(tD, c * b, len), 0, len * 4, pos);
        writeSync(fds, bytesOf(tS, c * b, len), 0, len * 4, pos);
      }
    }
  });
}

/** out[c·rows + k] = M[k·cols + c], blocked so both sides stay in cache. */
function transposeBand(M: Float32Array, rows: number, cols: number, out: Float32Array): void {
  const B = 32;
  for (let c0 = 0; c0 < cols; c0 += B) {
    const c1 = Math.min(cols, c0 + B);
    for (let k0 = 0; k0 < rows; k0 += B) {
      const k1 = Math.min(rows, k0 + B);
      for (let c = c0; c < c1; c++) {
        const o = c * rows;
        for (let k = k0; k < k1; k++) out[o + k] = M[k * cols + c]!;
      }
    }
  }
}

/** A rows × cols rectangle (`req` rows [i0, i1), columns [j0, j1)), rows in order. */
export function writeRectNpy(pathD: string, pathDs: string, req: { i0: number; i1: number; j0: number; j1: number }, engine: DistanceEngine, bandBytes = BAND_BYTES): Promise<void> {
  const rows = req.i1 - req.i0;
  const cols = req.j1 - req.j0;
  const band = Math.max(1, Math.min(rows, Math.floor(bandBytes / (8 * Math.max(1, cols)))));
  return withFiles(pathD, pathDs, [rows, cols], async (fd, fds) => {
    for (let r0 = 0; r0 < rows; r0 += band) {
      const r1 = Math.min(rows, r0 + band);
      const r = await engine.rect({ i0: req.i0 + r0, i1: req.i0 + r1, j0: req.j0, j1: req.j1 });
      writeSync(fd, bytesOf(r.D, 0, r.D.length));
      writeSync(fds, bytesOf(r.Dstar, 0, r.Dstar.length));
    }
  });
}
