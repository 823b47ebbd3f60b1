/**
 * NumPy .npy (format 1.0) for float32 matrices: a header, then rows little-endian. Pure:
 * the header is built here, the caller writes it and the rows (so a 10 000 × 10 000 matrix
 * can be streamed to disk row block by row block without being held whole).
 */

/** The .npy header for a little-endian float32 C-order array of the given shape. */
export function npyHeader(shape: readonly number[]): Uint8Array {
  const dict = `{'descr': '<f4', 'fortran_order': False, 'shape': (${shape.join(', ')}${shape.length === 1 ? ',' : ''}), }`;
  // magic (6) + version (2) + header length (2) + dict + padding + '\n', total a multiple of 64
  const unpadded = 10 + dict.length + 1;
  const total = Math.ceil(unpadded / 64) * 64;
  const headerLen = total - 10;
  const out = new Uint8Array(total);
  out.set([0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59, 1, 0, headerLen & 0xff, headerLen >> 8]);
  const text = dict + ' '.repeat(total - unpadded) + '\n';
  for (let k = 0; k < text.length; k++) out[10 + k] = text.charCodeAt(k);
  return out;
}

/** Bytes of a float32 array as little-endian (every platform we run on is little-endian). */
export function float32Bytes(a: Float32Array): Uint8Array {
  return new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
}

/** A whole .npy file in memory (for small matrices and the page's export). */
export function encodeNpy(data: Float32Array, shape: readonly number[]): Uint8Array {
  const expected = shape.reduce((a, b) => a * b, 1);
  if (expected !== data.length) throw new Error(`npy: shape ${shape.join('×')} does not match ${data.length} values`);
  const h = npyHeader(shape);
  const out = new Uint8Array(h.length + data.byteLength);
  out.set(h);
  out.set(float32Bytes(data), h.length);
  return out;
}

/** Reads a float32 .npy (for tests and round trips). */
export function decodeNpy(bytes: Uint8Array): { shape: number[]; data: Float32Array } {
  if (bytes[0] !== 0x93 || String.fromCharCode(...bytes.subarray(1, 6)) !== 'NUMPY') throw new Error('not an .npy file');
  const headerLen = bytes[8]! | (bytes[9]! << 8);
  const header = String.fromCharCode(...bytes.subarray(10, 10 + headerLen));
  if (!header.includes("'<f4'")) throw new Error(`npy: only <f4 is supported (${header.trim()})`);
  const m = /'shape': \(([^)]*)\)/.exec(header);
  const shape = (m?.[1] ?? '').split(',').map((s) => s.trim()).filter(Boolean).map(Number);
  const start = 10 + headerLen;
  // Copy into a fresh, aligned buffer (a Node Buffer may be a view into a shared pool).
  const copy = new Uint8Array(bytes.length - start);
  copy.set(bytes.subarray(start));
  return { shape, data: new Float32Array(copy.buffer) };
}
