/**
 * The thesis's notation on screen (docs/motion-graphs.md §6): state and path names carry an
 * overbar on symmetric letters (a combining overline after the letter), motif labels read as
 * words.
 */
import type { Selection } from 'd3';
import { OVERLINE } from '../lib/constants';

/** A motif label in words: 'anti-phase-cycle' → 'anti-phase cycle'. */
export function motifWords(label: string): string {
  return label.replace(/-/g, ' ').replace(/^anti /, 'anti-');
}

/** Splits a thesis-notation name into runs with and without an overline. */
export function notationRuns(name: string): { text: string; bar: boolean }[] {
  const runs: { text: string; bar: boolean }[] = [];
  const chars = [...name];
  for (let k = 0; k < chars.length; k++) {
    const ch = chars[k]!;
    if (ch === OVERLINE) continue;
    const bar = chars[k + 1] === OVERLINE;
    const last = runs[runs.length - 1];
    if (last && last.bar === bar) last.text += ch;
    else runs.push({ text: ch, bar });
  }
  return runs;
}

/** A name without its overbars, for screen readers and plain text. */
export function plainName(name: string): string {
  return name.replace(new RegExp(OVERLINE, 'g'), '');
}

/** Writes a name into an SVG text element, the overbars as overlined runs. */
export function setNotation(text: Selection<SVGTextElement, unknown, null, undefined>, name: string): void {
  text.selectAll('tspan').remove();
  for (const run of notationRuns(name)) {
    const t = text.append('tspan').text(run.text);
    if (run.bar) t.attr('text-decoration', 'overline').style('text-decoration', 'overline');
  }
}
