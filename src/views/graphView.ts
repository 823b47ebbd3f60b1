/**
 * The motion-graph views, one module each: the graph panel (graphPanel.ts), the motif band
 * (motifBand.ts) and the span overlay on the triangle (spanOverlay.ts), with the thesis's
 * notation (notation.ts).
 */
export { mountGraphView, type GraphFrames, type GraphView, type GraphViewOptions } from './graphPanel';
export { MOTIF_COLOURS, mountMotifBand, type MotifBand, type MotifBandOptions, type TimeAxis } from './motifBand';
export { mountSpanOverlay, type SpanOverlay } from './spanOverlay';
export { motifWords, notationRuns } from './notation';
export { scoreOpacity } from './graphStyles';
