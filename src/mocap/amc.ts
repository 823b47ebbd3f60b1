/**
 * AMC (Acclaim motion) parser, streaming: text arrives in chunks of any size (a 200 MB file is
 * never held as one string), values go into one growing Float64Array.
 */
import type { AsfSkeleton } from './asf';
import { InputError, assertText } from './errors';
import { scanNumbers, tokenAt, type ScanResult } from './numbers';

export interface AmcMotion {
  file: string;
  nFrames: number;
  /** The file's frame numbers, in order (consecutive). */
  frameNumbers: Int32Array;
  /** nFrames × channelsPerFrame raw values as written (angles in the file's unit). */
  values: Float64Array;
  channelsPerFrame: number;
  /** Offset of each skeleton bone's channels inside a frame (-1 for bones without dofs). */
  channelOffset: Int32Array;
  angleUnit: 'deg' | 'rad';
}

/** The parser's words for what is wrong before any skeleton is needed (shared with checkAmcHead). */
const EMPTY = 'the file is empty';
const NO_FRAMES = 'no frames (a frame starts with a line holding its number)';
const notFrameNumber = (token: string) => `expected a frame number or a bone line, got "${token}"`;
const beforeAnyFrame = (name: string, sawHeader: boolean) => (sawHeader
  ? `bone line "${name.slice(0, 40)}" before the first frame number`
  : `"${name.slice(0, 40)}" before any frame: not an AMC file?`);

export class AmcParser {
  private readonly sk: AsfSkeleton;
  private readonly file: string;
  private readonly channelCount: Int32Array;
  private readonly channelOffset: Int32Array;
  private readonly channelsPerFrame: number;
  private carry = '';
  private lineNo = 0;
  private values: Float64Array;
  private frameNumbers: Int32Array;
  private nFrames = 0;
  private inFrame = false;
  private seenInFrame: Uint8Array;
  private seenCount = 0;
  private expectedBones = -1;
  private frameStartLine = 0;
  private angleUnit: 'deg' | 'rad' | null = null;
  private sawHeader = false;
  private sawAnyContent = false;
  private readonly scan: ScanResult = { count: 0, badAt: -1 };
  private readonly sizeHint: number;
  private bytesSeen = 0;
  private firstFrameBytes = 0;

  /** `sizeHint`: total characters expected, to size the value array once. */
  constructor(sk: AsfSkeleton, file = 'motion.amc', sizeHint = 0) {
    this.sk = sk;
    this.file = file;
    this.sizeHint = sizeHint;
    const n = sk.bones.length;
    this.channelCount = new Int32Array(n);
    this.channelOffset = new Int32Array(n).fill(-1);
    let off = 0;
    for (let b = 0; b < n; b++) {
      const count = b === 0 ? sk.rootOrder.length : sk.bones[b]!.dof.length;
      this.channelCount[b] = count;
      if (count > 0) { this.channelOffset[b] = off; off += count; }
    }
    this.channelsPerFrame = off;
    this.values = new Float64Array(off * 256);
    this.frameNumbers = new Int32Array(256);
    this.seenInFrame = new Uint8Array(n);
  }

  private fail(line: number, problem: string): never {
    throw new InputError(this.file, line, problem);
  }

  push(chunk: string): void {
    if (this.lineNo === 0 && this.carry === '' && chunk.length > 0) assertText(this.file, chunk);
    this.bytesSeen += chunk.length;
    const text = this.carry.length > 0 ? this.carry + chunk : chunk;
    let start = 0;
    while (true) {
      const nl = text.indexOf('\n', start);
      if (nl < 0) break;
      this.lineNo++;
      this.line(text, start, nl);
      start = nl + 1;
    }
    this.carry = text.slice(start);
  }

  private grow(): void {
    let cap = this.frameNumbers.length * 2;
    if (this.sizeHint > 0 && this.firstFrameBytes > 0 && this.nFrames === 1) {
      cap = Math.max(cap, Math.ceil((this.sizeHint / this.firstFrameBytes) * 1.02) + 2);
    }
    const fn = new Int32Array(cap);
    fn.set(this.frameNumbers);
    this.frameNumbers = fn;
    const v = new Float64Array(cap * this.channelsPerFrame);
    v.set(this.values);
    this.values = v;
  }

  private endFrame(atLine: number): void {
    if (!this.inFrame) return;
    if (this.expectedBones < 0) {
      this.expectedBones = this.seenCount;
      this.firstFrameBytes = Math.max(1, this.bytesSeen);
    }
    if (this.seenCount !== this.expectedBones) {
      const missing: string[] = [];
      for (let b = 0; b < this.sk.bones.length; b++) {
        if (this.channelCount[b]! > 0 && !this.seenInFrame[b]) missing.push(this.sk.bones[b]!.name);
      }
      this.fail(atLine, `frame ${this.frameNumbers[this.nFrames - 1]} (line ${this.frameStartLine}) has ${this.seenCount} bone lines, earlier frames ${this.expectedBones}` +
        (missing.length ? ` (missing ${missing.slice(0, 4).join(', ')}${missing.length > 4 ? ', …' : ''}; truncated file?)` : ''));
    }
    this.inFrame = false;
  }

  private line(text: string, start: number, end: number): void {
    // trim
    while (start < end && (text.charCodeAt(start) <= 32)) start++;
    while (end > start && text.charCodeAt(end - 1) <= 32) end--;
    if (start === end) return;
    const c0 = text.charCodeAt(start);
    if (c0 === 35 /* # */) return;
    this.sawAnyContent = true;
    if (c0 === 58 /* : */) {
      const kw = text.slice(start, end).toUpperCase();
      if (kw === ':DEGREES') this.angleUnit = 'deg';
      else if (kw === ':RADIANS') this.angleUnit = 'rad';
      this.sawHeader = true;
      return;
    }
    if (c0 >= 48 && c0 <= 57) {
      // frame number line
      let n = 0;
      let i = start;
      for (; i < end; i++) {
        const c = text.charCodeAt(i);
        if (c < 48 || c > 57) break;
        n = n * 10 + (c - 48);
      }
      if (i !== end) this.fail(this.lineNo, notFrameNumber(tokenAt(text, start)));
      this.endFrame(this.lineNo);
      if (this.nFrames > 0) {
        const prev = this.frameNumbers[this.nFrames - 1]!;
        if (n !== prev + 1) this.fail(this.lineNo, `frame ${n} follows frame ${prev}: frames must be consecutive`);
      }
      if (this.nFrames === this.frameNumbers.length) this.grow();
      this.frameNumbers[this.nFrames] = n;
      this.values.fill(0, this.nFrames * this.channelsPerFrame, (this.nFrames + 1) * this.channelsPerFrame);
      this.nFrames++;
      this.inFrame = true;
      this.seenInFrame.fill(0);
      this.seenCount = 0;
      this.frameStartLine = this.lineNo;
      return;
    }
    // bone line: name v1 v2 ...
    let i = start;
    while (i < end && text.charCodeAt(i) > 32) i++;
    const name = text.slice(start, i);
    if (!this.inFrame) this.fail(this.lineNo, beforeAnyFrame(name, this.nFrames > 0 || this.sawHeader));
    const b = this.sk.byName.get(name);
    if (b === undefined) this.fail(this.lineNo, `bone "${name.slice(0, 40)}" is not in the skeleton ${this.sk.file}`);
    const count = this.channelCount[b]!;
    if (count === 0) this.fail(this.lineNo, `bone "${name}" has no dof in ${this.sk.file} but has values here`);
    if (this.seenInFrame[b]) this.fail(this.lineNo, `bone "${name}" appears twice in frame ${this.frameNumbers[this.nFrames - 1]}`);
    const off = (this.nFrames - 1) * this.channelsPerFrame + this.channelOffset[b]!;
    scanNumbers(text, i, end, this.values, off, count, this.scan);
    if (this.scan.badAt >= 0) {
      this.fail(this.lineNo, `bone "${name}": "${tokenAt(text, this.scan.badAt)}" is not a finite number`);
    }
    if (this.scan.count !== count) {
      this.fail(this.lineNo, `bone "${name}" has ${this.scan.count} values, its ASF dof says ${count}`);
    }
    this.seenInFrame[b] = 1;
    this.seenCount++;
  }

  finish(): AmcMotion {
    if (this.carry.length > 0) {
      const rest = this.carry;
      this.carry = '';
      this.lineNo++;
      this.line(rest, 0, rest.length);
    }
    if (!this.sawAnyContent) this.fail(0, EMPTY);
    if (this.nFrames === 0) this.fail(this.lineNo, NO_FRAMES);
    this.endFrame(this.lineNo);
    const unit = this.angleUnit ?? this.sk.angleUnit;
    return {
      file: this.file,
      nFrames: this.nFrames,
      frameNumbers: this.frameNumbers.slice(0, this.nFrames),
      values: this.values.length === this.nFrames * this.channelsPerFrame
        ? this.values
        : this.values.slice(0, this.nFrames * this.channelsPerFrame),
      channelsPerFrame: this.channelsPerFrame,
      channelOffset: this.channelOffset,
      angleUnit: unit,
    };
  }
}

/** Parses a whole AMC text (convenience over AmcParser). */
export function parseAmc(text: string, sk: AsfSkeleton, file = 'motion.amc'): AmcMotion {
  const p = new AmcParser(sk, file, text.length);
  p.push(text);
  return p.finish();
}

/**
 * What an AMC's first characters show without its skeleton: an empty file, binary data, text
 * that is not AMC before its first frame, and (when `head` is the whole file) no frames at all.
 * Throws the InputError the parser would throw, at the same line; returns when the head reads
 * as AMC so far (bone names and values need the skeleton, so the parser checks those). The page
 * runs it on an AMC that waits for its skeleton, so a bad file is reported at once.
 */
export function checkAmcHead(file: string, head: string, whole: boolean): void {
  if (head.length === 0 && !whole) return;
  assertText(file, head);
  let lineNo = 0;
  let sawContent = false;
  let sawHeader = false;
  let start = 0;
  // Without the whole file, the last line may be cut: only complete lines are read.
  const stop = whole ? head.length : head.lastIndexOf('\n') + 1;
  while (start < stop) {
    let end = head.indexOf('\n', start);
    if (end < 0 || end > stop) end = stop;
    lineNo++;
    const line = head.slice(start, end).trim();
    start = end + 1;
    if (line === '' || line.startsWith('#')) continue;
    sawContent = true;
    if (line.startsWith(':')) { sawHeader = true; continue; }
    const c0 = line.charCodeAt(0);
    if (c0 >= 48 && c0 <= 57) {
      if (!/^\d+$/.test(line)) throw new InputError(file, lineNo, notFrameNumber(tokenAt(line, 0)));
      return; // the first frame: from here on, lines need the skeleton
    }
    throw new InputError(file, lineNo, beforeAnyFrame(line.split(/\s/, 1)[0]!, sawHeader));
  }
  if (!whole) return;
  if (!sawContent) throw new InputError(file, 0, EMPTY);
  throw new InputError(file, lineNo, NO_FRAMES);
}
