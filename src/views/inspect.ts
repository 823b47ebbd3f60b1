/**
 * What the page draws, read back: `window.ppInspect`, for the end-to-end tests and for a look
 * from the devtools console. Views register read-only probes here; nothing in the app reads
 * them, and a probe only copies numbers out of what is already on screen.
 */

/** The stick figure as last drawn: positions in metres (y up), one [x, y, z] per clip joint. */
export interface FigureProbe {
  /** The frame the figure shows. */
  frame: number;
  /** The clip's joint names, in the order of the positions. */
  joints: string[];
  pose: number[][];
  /** The hover ghost (frame j of a hovered cell), when shown. */
  ghost: number[][] | null;
  /** The mirror ghost (W Ψ at the same moment), when shown. */
  mirror: number[][] | null;
  /** Joints left undrawn (outside the model: eyes, fingers), and the bones drawn. */
  hidden: string[];
  bones: [string, string][];
}

export interface PageProbes {
  figure?: () => FigureProbe | null;
}

export function registerProbe<K extends keyof PageProbes>(name: K, probe: NonNullable<PageProbes[K]>): void {
  const w = window as unknown as { ppInspect?: PageProbes };
  (w.ppInspect ??= {})[name] = probe;
}
