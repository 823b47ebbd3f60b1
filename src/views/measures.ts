/**
 * Timings of the page, for the end-to-end tests and the bench, written on document.body's
 * dataset as the store reports them: open → plot (`loadToPlotMs`, `plotMs`), and plot → motion
 * graph on screen (`plotToGraphMs`, with the worker's `graphReadMs` and `graphAnalyseMs`).
 */
import type { AppStore } from '../app/store';

export function bindMeasures(store: AppStore, body: HTMLElement): void {
  store.subscribe((s, prev) => {
    const p = s.plot.timing;
    if (p && p !== prev.plot.timing) {
      body.dataset.loadToPlotMs = p.loadToPlotMs.toFixed(0);
      body.dataset.plotMs = p.plotMs.toFixed(0);
    }
    const g = s.graph.timing;
    if (g && g !== prev.graph.timing) {
      // Measured when the drawing is on screen: the frame after the graph view drew it.
      requestAnimationFrame(() => {
        body.dataset.plotToGraphMs = (performance.now() - g.plotReadyAt).toFixed(0);
        body.dataset.graphReadMs = g.readMs.toFixed(0);
        body.dataset.graphAnalyseMs = g.analyseMs.toFixed(0);
      });
    }
  });
}
