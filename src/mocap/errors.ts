/**
 * An error in an input file, always naming the file, the 1-based line and the problem, so
 * the CLI can print one line and the page can show it next to the file.
 */
export class InputError extends Error {
  readonly file: string;
  readonly line: number;
  readonly problem: string;
  constructor(file: string, line: number, problem: string) {
    super(line > 0 ? `${file}:${line}: ${problem}` : `${file}: ${problem}`);
    this.name = 'InputError';
    this.file = file;
    this.line = line;
    this.problem = problem;
  }
}

/** Rejects text that is not text: NUL bytes or a high share of control characters. */
export function assertText(file: string, text: string): void {
  if (text.length === 0) throw new InputError(file, 0, 'the file is empty');
  const probe = Math.min(text.length, 4096);
  let bad = 0;
  for (let i = 0; i < probe; i++) {
    const c = text.charCodeAt(i);
    if (c === 0) {
      const line = text.slice(0, i).split('\n').length;
      throw new InputError(file, line, 'binary data (NUL byte): not a text motion file');
    }
    if ((c < 32 && c !== 9 && c !== 10 && c !== 13) || c === 0xfffd) bad++;
  }
  if (bad > probe * 0.05) throw new InputError(file, 1, 'binary data: not a text motion file');
}
