/**
 * A clip as the page holds it: the parse worker's ParsedClip (src/mocap/parsedClip.ts) with an
 * id unique within the page.
 */
import type { ParsedClip } from '../mocap/parsedClip';

export type { ClipState, ParsedClip, SynthInfo } from '../mocap/parsedClip';

export type PageClip = ParsedClip & {
  /** Unique within the page. */
  id: string;
};
