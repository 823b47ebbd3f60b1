/**
 * The camera recording's motion graph (docs/camera.md §7), drawn by the page's graph view
 * (src/views/graphView.ts) with the same notation and interactions as a clip's: hover a state
 * or path to light its frames, click to go to them, edit the thresholds to read it again. The
 * analysis itself is the page's graph job (the graph worker), handed in as `analyse`.
 */
import { maskThresholds, recordingGraphInput } from '../camera/graph';
import type { MaskSession } from '../camera/session';
import { DEFAULT_THRESHOLDS, toDot, type GraphThresholds, type MotionAnalysis, type MotionInput } from '../graph';
import { isAbortError } from '../lib/workerClient';
import { downloadBlob } from './download';
import { motifWords, mountGraphView, type GraphFrames, type GraphView } from './graphView';

/**
 * Runs analyzeMotion on matrices already in hand (in the graph worker); rejects with an
 * AbortError when aborted. The caller keeps its matrices (GraphJob.analyse copies them to the
 * worker, docs/architecture.md §3), so thresholds edited later read the same input again.
 */
export type AnalyseGraph = (input: MotionInput, thresholds: Partial<GraphThresholds>, signal?: AbortSignal) => Promise<MotionAnalysis>;

/** Recording frames [from, to) a hovered or clicked state or path stands for. */
export interface RecordingSpans {
  kind: 'state' | 'path';
  spans: { from: number; to: number; backward?: boolean }[];
  /** For a state, the frame of each visit (its turning or dwell frame). */
  frames: number[];
}

export interface CameraGraphOptions {
  analyse: AnalyseGraph;
  /** A state or path hovered (null: none). */
  onHover?: (s: RecordingSpans | null) => void;
  /** A state or path clicked: its k-th visit or traversal (one more each click). */
  onPick?: (s: RecordingSpans, k: number) => void;
  /** The exports' file stem. */
  stem: () => string;
  /** A graph was read (again) from this recording of body images (not from gesture states). */
  onAnalysis?: (a: MotionAnalysis, session: MaskSession) => void;
  /** The thresholds the analysis starts from (default: the body images' levels, docs/camera.md §7). */
  thresholds?: Partial<GraphThresholds>;
}

/** A recording that builds its own analysis input (the gesture states, docs/gestures.md §16). */
export interface GraphableRecording {
  readonly length: number;
  graphInput(): MotionInput;
}

export interface CameraGraph {
  /** Reads the recording's graph (again); resolves when it is drawn, failed or was superseded. */
  read(session: MaskSession | GraphableRecording | null): Promise<void>;
  destroy(): void;
}

/** Analysis frames are 1-based: frame f is recording frame f − 1. */
function recordingSpans(f: GraphFrames): RecordingSpans {
  return {
    kind: f.kind === 'node' ? 'state' : 'path',
    spans: f.spans.map((s) => ({ from: s.from - 1, to: s.to, backward: s.backward })),
    frames: f.frames.map((x) => x - 1),
  };
}

export function mountCameraGraph(host: HTMLElement, opts: CameraGraphOptions): CameraGraph {
  host.innerHTML = `
    <p class="cam-graph-status" role="status"></p>
    <div class="cam-graph-view"></div>
    <div class="cam-graph-exports" hidden><button type="button" data-testid="camera-graph-dot">Graph (.dot)</button></div>`;
  const status = host.querySelector<HTMLParagraphElement>('.cam-graph-status')!;
  const viewHost = host.querySelector<HTMLDivElement>('.cam-graph-view')!;
  const exportsRow = host.querySelector<HTMLDivElement>('.cam-graph-exports')!;
  let thresholds: GraphThresholds = { ...DEFAULT_THRESHOLDS, ...(opts.thresholds ?? maskThresholds()) };
  let view: GraphView | null = null;
  let input: MotionInput | null = null;
  let analysis: MotionAnalysis | null = null;
  let readFrom: MaskSession | null = null;
  let running: AbortController | null = null;
  const picks = new Map<string, number>();

  function ensureView(): GraphView {
    view ??= mountGraphView(viewHost, {
      thresholds,
      svgButton: true,
      onHover: (f) => opts.onHover?.(f ? recordingSpans(f) : null),
      onPlay: (f) => {
        if (f.spans.length === 0) return;
        const k = (picks.get(f.id) ?? 0) % f.spans.length;
        picks.set(f.id, k + 1);
        opts.onPick?.(recordingSpans(f), k);
      },
      onThresholds: (t) => { thresholds = t; if (input) void analyse(input); },
    });
    return view;
  }

  async function analyse(inp: MotionInput): Promise<void> {
    running?.abort();
    const ctl = new AbortController();
    running = ctl;
    status.textContent = analysis ? 'Analysing again…' : 'Reading the plot…';
    try {
      const a = await opts.analyse(inp, thresholds, ctl.signal);
      if (ctl.signal.aborted) return;
      show(a);
    } catch (e) {
      if (ctl.signal.aborted || isAbortError(e)) return;
      status.textContent = `The motion graph could not be read: ${e instanceof Error ? e.message : String(e)}`;
    } finally {
      if (running === ctl) running = null;
    }
  }

  function show(a: MotionAnalysis): void {
    analysis = a;
    picks.clear();
    ensureView().setAnalysis(a);
    const c = a.classification;
    const states = a.graph.nodes.length, paths = a.graph.edges.length;
    const what = c.labels.length ? c.labels.map(motifWords).join(' + ') : 'nothing periodic';
    status.textContent = `Reading: ${what}${c.period_s ? ` · period ${c.period_s.toFixed(2)} s` : ''}` +
      ` · ${states} state${states === 1 ? '' : 's'}, ${paths} path${paths === 1 ? '' : 's'}` +
      ` · symmetric poses ${(100 * c.symmetricFraction).toFixed(0)} %`;
    host.dataset.nodes = String(states);
    host.dataset.edges = String(paths);
    host.dataset.labels = c.labels.join(' ');
    exportsRow.hidden = false;
    if (readFrom) opts.onAnalysis?.(a, readFrom);
  }

  exportsRow.querySelector('button')!.addEventListener('click', () => {
    if (!analysis || !view) return;
    const name = `${opts.stem()}_motion_graph`;
    downloadBlob(new Blob([toDot(view.shownGraph() ?? analysis.graph, name, analysis.motifs)], { type: 'text/vnd.graphviz' }), `${name}.dot`);
  });

  return {
    async read(session) {
      if (!session || session.length < 4) { status.textContent = 'Record a few seconds first.'; return; }
      running?.abort();
      status.textContent = 'Reading the plot…';
      // Let the message paint before the recording's matrices are read on this thread.
      await new Promise((r) => setTimeout(r, 30));
      try {
        if ('graphInput' in session) {
          input = session.graphInput();
          readFrom = null;
        } else {
          input = recordingGraphInput(session);
          readFrom = session;
        }
      } catch (e) {
        status.textContent = `The motion graph could not be read: ${e instanceof Error ? e.message : String(e)}`;
        return;
      }
      await analyse(input);
    },
    destroy() {
      running?.abort();
      view?.destroy();
      host.innerHTML = '';
    },
  };
}
