/**
 * How a command of the CLI fails on bad input or a failed run: one line on stderr, prefixed by
 * the command's name (an InputError says file, line and problem), no stack trace, exit code 2.
 */
import { InputError } from '../mocap/errors';

export function reportFailure(tool: string, e: unknown): 2 {
  const msg = e instanceof InputError ? e.message : e instanceof Error ? e.message.split('\n')[0]! : String(e);
  process.stderr.write(`${tool}: ${msg}\n`);
  return 2;
}
