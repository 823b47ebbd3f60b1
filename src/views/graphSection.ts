/**
 * The motion-graph section of the page, bound to the store: the graph view beside the plot, the
 * motif band under the plot's time axis, the span overlay on the plot, the status line and the
 * export buttons. It reads `graph`, `highlights` and the cursor; hovering, clicking and new
 * thresholds go to the graph controller (src/app/graphController.ts).
 */
import type { GraphController, GraphExportKind } from '../app/graphController';
import { currentClip, type AppStore, type GraphState } from '../app/store';
import { DEFAULT_THRESHOLDS, type GraphThresholds } from '../graph/index';
import { downloadBlob } from './download';
import { motifWords, mountGraphView, mountMotifBand, mountSpanOverlay } from './graphView';
import { PLOT_MARGIN, type TriangleView } from './triangle';

export interface GraphSectionElements {
  /** The section (#graph-panel): carries data-state, data-classification, data-clip. */
  panel: HTMLElement;
  /** Where the graph is drawn. */
  host: HTMLElement;
  status: HTMLElement;
}

/** The status line of the motion graph, and the panel state it stands for. */
export function graphStatus(g: GraphState): { text: string; state: 'waiting' | 'busy' | 'done' | 'error' } {
  switch (g.phase) {
    case 'none': return { text: 'Motion graph: no clip', state: 'waiting' };
    case 'waiting': return { text: 'Motion graph: waiting for the plot', state: 'waiting' };
    case 'reading': return { text: `Reading motion graph… ${Math.round(g.fraction * 100)} %`, state: 'busy' };
    case 'analysing': return { text: g.result ? 'Analysing again…' : 'Reading motion graph… analysing', state: 'busy' };
    case 'error': return { text: `Motion graph failed: ${g.message}`, state: 'error' };
    case 'done': {
      const a = g.result!.analysis;
      const c = a.classification;
      const what = c.labels.length ? c.labels.map(motifWords).join(' + ') : 'no dominant motif';
      const states = a.graph.nodes.length;
      const paths = a.graph.edges.length;
      return {
        text: `${what[0]!.toUpperCase()}${what.slice(1)}${c.period_s ? `, period ${c.period_s.toFixed(2)} s` : ''}` +
          ` · ${states} state${states === 1 ? '' : 's'}, ${paths} path${paths === 1 ? '' : 's'} · ${a.motifs.length} motif${a.motifs.length === 1 ? '' : 's'}` +
          ` · symmetric ${Math.round(100 * c.symmetricFraction)} %`,
        state: 'done',
      };
    }
  }
}

export function mountGraphSection(el: GraphSectionElements, store: AppStore, triangle: TriangleView, graph: GraphController): void {
  const graphView = mountGraphView(el.host, {
    thresholds: { ...DEFAULT_THRESHOLDS },
    svgButton: false,
    onHover: (f) => graph.hover(f),
    onPlay: (f) => graph.play(f),
    onThresholds: (t: GraphThresholds) => graph.setThresholds(t),
  });
  const bandHost = document.createElement('div');
  bandHost.className = 'motif-band-host';
  triangle.element.insertAdjacentElement('afterend', bandHost);
  const band = mountMotifBand(bandHost, {
    onHover: (m) => graph.hoverMotif(m),
    onClick: (m) => graph.clickMotif(m),
  });
  const spanOverlay = mountSpanOverlay(triangle.element.querySelector<HTMLElement>('.tri-plot')!);
  const exports = [...el.panel.querySelectorAll<HTMLButtonElement>('[data-export]')];

  triangle.on('view', ({ viewport }) => {
    spanOverlay.setViewport(viewport, currentClip(store.state)?.nFrames ?? 0);
    band.setAxis({ x0: viewport.x0, k: viewport.k, left: PLOT_MARGIN.left, width: viewport.width });
  });
  // The graph is read once the overview is complete, so it never delays the first picture.
  triangle.on('ready', () => graph.plotReady());

  const showStatus = (g: GraphState) => {
    const { text, state } = graphStatus(g);
    if (el.status.textContent !== text) el.status.textContent = text;
    el.panel.dataset.state = state;
    el.status.classList.toggle('is-error', state === 'error');
  };

  store.subscribe((s, prev) => {
    const g = s.graph;
    if (g !== prev.graph) {
      const r = g.result;
      if (r !== prev.graph.result) {
        if (r) {
          const a = r.analysis;
          graphView.setAnalysis(a);
          graphView.setCursor(s.cursor + r.base);
          band.setMotifs(a.motifs, r.base);
          band.setCursor(s.cursor);
          el.panel.dataset.classification = a.classification.labels.join(' ');
          el.panel.dataset.clip = r.clip.name;
        } else {
          graphView.setAnalysis(null);
          graphView.setCursor(null);
          band.setMotifs([]);
          delete el.panel.dataset.classification;
          delete el.panel.dataset.clip;
        }
        for (const b of exports) b.disabled = !r;
      }
      showStatus(g);
    }
    if (s.highlights !== prev.highlights) {
      const h = s.highlights;
      spanOverlay.setSpans(h?.spans ?? null, h?.kind === 'state' ? 'cells' : h?.kind === 'path' ? 'ridges' : null);
      band.setHighlights(h?.spans ?? null);
    }
    if (s.cursor !== prev.cursor || currentClip(s) !== currentClip(prev)) {
      graphView.setCursor(g.result ? s.cursor + g.result.base : null);
      band.setCursor(s.cursor);
    }
  });

  el.panel.querySelector('.graph-exports')!.addEventListener('click', (ev) => {
    const kind = (ev.target as HTMLElement).closest<HTMLButtonElement>('button[data-export]')?.dataset.export as GraphExportKind | undefined;
    if (!kind) return;
    const file = graph.exportFile(kind, graphView.shownGraph(), () => graphView.toSVG());
    if (file) downloadBlob(new Blob([file.text], { type: file.type }), file.name);
  });
}
