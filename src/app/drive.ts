/**
 * Driving the figure in the page (docs/synthesis.md §9): the synthesis model of a clip is built
 * from the clip and the motion graph the graph job found for it, the controller walks it toward
 * a target (or at random), and what it played is added to the page as a clip of its own, so the
 * figure, the plot and the timeline show it. DOM-free: the Drive panel reads its state.
 *
 *   const drive = new DriveJob(store, (parsed, show) => loader.addClip(parsed, show), onChange);
 *   const settings = readDriveSettings({ x: '3', z: '0', lengthScale: '0.5', seed: '1', maxTurn: '15' }, false);
 *   await drive.run(settings);         // recorded in chunks: the page keeps answering
 *   drive.state.text;                  // "reached target in 7.4 s (3 paths)"
 *   drive.exportFile('bvh');
 */
import { parseAsf } from '../mocap/asf';
import { InputError } from '../mocap/errors';
import { bodyState } from '../mocap/state';
import { prepareClip } from '../similarity/prepare';
import {
  buildSynthesisModel, createSynthesisController, DEFAULT_MARKOV, pathSequence, recordingInChunks, steeringReport, synthesisSource,
  writeAmc, writeBvh, type PathEntry, type SynthesisModel, type SynthesisRecording,
} from '../synthesis/index';
import type { MotionAnalysis } from '../graph/index';
import type { PageClip, ParsedClip } from './clipData';
import type { GraphResult } from './graphJob';
import { currentClip, type AppStore } from './store';

export interface DriveSettings {
  /** Floor point to walk to (x, z; metres), from the start at the origin facing +z. */
  target: [number, number];
  /** The Markov weights' length scale ℓ (β_m = 1/ℓ²), metres. */
  lengthScale_m: number;
  seed: number;
  maxTurnDeg: number;
  /** Random walk: no target, the whole time. */
  random: boolean;
  /** The longest it walks, seconds. */
  seconds: number;
}

export const DEFAULT_DRIVE: Readonly<DriveSettings> = Object.freeze({
  target: [3, 0] as [number, number], lengthScale_m: DEFAULT_MARKOV.lengthScale_m, seed: 1, maxTurnDeg: DEFAULT_MARKOV.maxTurnDeg, random: false, seconds: 30,
});

/** The form's fields as typed. */
export interface DriveFields {
  x: string;
  z: string;
  lengthScale: string;
  seed: string;
  maxTurn: string;
}

const FORM = 'Drive';

/** The settings of the form, or an InputError naming the field and what it expects. */
export function readDriveSettings(f: DriveFields, random: boolean): DriveSettings {
  const num = (label: string, v: string, ok: (x: number) => boolean, what: string): number => {
    const t = v.trim();
    const x = Number(t);
    if (t === '' || !Number.isFinite(x) || !ok(x)) throw new InputError(FORM, 0, `${label} expects ${what}, got "${v}"`);
    return x;
  };
  const metres = (x: number) => Math.abs(x) <= 1000;
  return {
    target: [num('target x', f.x, metres, 'metres (a number within ±1000)'), num('target z', f.z, metres, 'metres (a number within ±1000)')],
    lengthScale_m: num('β_m', f.lengthScale, (x) => x > 0 && x <= 1000, 'a length scale in metres > 0'),
    seed: num('seed', f.seed, (x) => Number.isInteger(x) && Math.abs(x) < 2 ** 31, 'a whole number'),
    maxTurnDeg: num('max turn', f.maxTurn, (x) => x >= 0 && x <= 180, 'degrees in [0, 180]'),
    random,
    seconds: DEFAULT_DRIVE.seconds,
  };
}

/** The name of a synthesized clip: where it went, e.g. `walking → (3.0, 0.0)`. */
export function drivenName(source: string, s: DriveSettings): string {
  return s.random ? `${source} → random walk (seed ${s.seed})` : `${source} → (${s.target[0].toFixed(1)}, ${s.target[1].toFixed(1)})`;
}

export interface DriveOutcome {
  source: PageClip;
  settings: DriveSettings;
  model: SynthesisModel;
  recording: SynthesisRecording;
  /** The clip added to the page. */
  clip: PageClip;
  /** Root on the floor at the last frame (x, z; metres). */
  root: [number, number];
  reached: boolean;
  paths: PathEntry[];
  /** P (n × n, row-major) where the figure would choose next at the end, and the row of the path it ended on. */
  transitions: { n: number; P: Float64Array; row: number };
  /** The source's motion graph the walk was made on (its paths are the racemised graph's). */
  analysis: MotionAnalysis;
}

export interface DriveState {
  phase: 'idle' | 'waiting' | 'running' | 'done' | 'stopped' | 'error';
  text: string;
  /** The graph cannot steer at the settings (and why), or null. */
  steering: string | null;
  last: DriveOutcome | null;
}

export type DriveExportKind = 'amc' | 'asf' | 'bvh' | 'paths-json';

/** Frames recorded between yields to the page. */
const CHUNK = 120;

const yieldToPage = () => new Promise<void>((r) => setTimeout(r, 0));

/** The ASF a clip's AMC was read with (a synthesised motion's generated one), or null (a BVH). */
export function sourceAsf(c: PageClip): { name: string; text: string } | null {
  return c.synth ? { name: `${c.synth.name}.asf`, text: c.synth.asf } : c.asf ?? null;
}

export class DriveJob {
  state: DriveState = { phase: 'idle', text: 'Drive: open a clip', steering: null, last: null };
  /** The last graph result of each clip, so a clip can be driven while another is shown. */
  private readonly results = new WeakMap<PageClip, GraphResult>();
  /** What each driven clip was made from: driving it again drives its source. */
  private readonly sources = new WeakMap<PageClip, PageClip>();
  private readonly models = new WeakMap<GraphResult, SynthesisModel>();
  private run_ = 0;
  /** Stop was pressed during the run under way: it ends at the next frame and keeps what it walked. */
  private stopping = false;

  constructor(
    private readonly store: AppStore,
    private readonly addClip: (parsed: ParsedClip, show: boolean) => PageClip,
    private readonly onChange: (s: DriveState) => void = () => {},
  ) {
    const now = store.state.graph.result;
    if (now) this.results.set(now.clip, now);
    store.subscribe((s, prev) => {
      const r = s.graph.result;
      if (r && r !== prev.graph.result) this.results.set(r.clip, r);
      if (this.state.phase === 'running') return;
      if (this.state.phase !== 'idle' && this.state.phase !== 'waiting') {
        // After a drive (done, stopped, refused) its words stay while its walk or its source is
        // shown; another clip shown says whether that one can be driven.
        const shown = currentClip(s);
        const last = this.state.last;
        if (s.currentId === prev.currentId || !shown || shown === last?.clip || shown === last?.source) return;
      }
      const next = this.readiness();
      if (next.text !== this.state.text) this.set(next);
    });
  }

  /** The clip a drive starts from: the shown clip, or the source of a driven clip shown. */
  sourceClip(): PageClip | null {
    const c = currentClip(this.store.state);
    return c ? (this.sources.get(c) ?? c) : null;
  }

  private readiness(): Partial<DriveState> {
    const src = this.sourceClip();
    if (!src) return { phase: 'idle', text: 'Drive: open a clip' };
    if (!this.results.get(src)) return { phase: 'waiting', text: `Drive: the motion graph of ${src.name} is not ready yet` };
    return { phase: 'idle', text: `Drive: ready to walk ${src.name} on its motion graph` };
  }

  private set(patch: Partial<DriveState>): void {
    this.state = { ...this.state, ...patch };
    this.onChange(this.state);
  }

  /** A clear message for settings that could not be read (nothing else changes). */
  refuse(err: unknown): void {
    this.set({ phase: 'error', text: `Drive: ${err instanceof InputError ? err.problem : err instanceof Error ? err.message : String(err)}` });
  }

  /** Stops a drive under way: the walk so far is added (and can be exported); nothing when it had not begun. */
  stop(): void {
    if (this.state.phase !== 'running') return;
    this.stopping = true;
  }

  private model(r: GraphResult): SynthesisModel {
    let m = this.models.get(r);
    if (!m) {
      const clip = r.clip.clip;
      m = buildSynthesisModel(synthesisSource(clip, bodyState(clip)), r.analysis.graph);
      this.models.set(r, m);
    }
    return m;
  }

  /** Walks the source clip's graph with `s`, adds the motion as a clip and shows it; null when it cannot (the state says why). */
  async run(s: DriveSettings): Promise<DriveOutcome | null> {
    const id = ++this.run_;
    this.stopping = false;
    const source = this.sourceClip();
    const result = source ? this.results.get(source) : undefined;
    if (!source || !result) { this.set({ ...this.readiness(), phase: 'waiting' }); return null; }
    this.set({ phase: 'running', text: `Drive: building the paths of ${source.name}…`, steering: null });
    await yieldToPage();
    if (id !== this.run_) return null;
    if (this.stopping) { this.set({ phase: 'stopped', text: 'Drive: stopped (nothing walked yet)' }); return null; }
    try {
      const model = this.model(result);
      const steering = steeringReport(model, s.maxTurnDeg, s.seconds);
      if (model.paths.length === 0) { this.set({ phase: 'error', text: `Drive: ${source.name} ${steering.message}`, steering: steering.message }); return null; }
      const c = createSynthesisController(model, { seed: s.seed, lengthScale_m: s.lengthScale_m, maxTurnDeg: s.maxTurnDeg, mode: s.random ? 'random' : 'target' });
      c.reset([0, 0], 0, s.seed);
      if (!s.random) c.setTarget(s.target[0], s.target[1]);
      const cannot = steering.canSteer ? null : steering.message;
      const steps = recordingInChunks(c, { seconds: s.seconds, stopWhenReached: !s.random, stop: () => this.stopping }, CHUNK);
      let r = steps.next();
      while (!r.done) {
        this.set({ text: `Drive: walking… ${(c.time_s).toFixed(1)} s, ${c.status().text}`, steering: cannot });
        await yieldToPage();
        if (id !== this.run_) return null;
        r = steps.next();
      }
      const recording = r.value;
      const trail = c.trail();
      const root: [number, number] = [trail[trail.length - 2] ?? 0, trail[trail.length - 1] ?? 0];
      const stopped = this.stopping;
      const name = `${drivenName(source.name, s)}${stopped ? ' (stopped)' : ''}`;
      const asf = sourceAsf(source);
      const parsed = {
        ...prepareClip({ ...recording.clip, name }, recording.clip.source, name, [],
          [`synthesized on the motion graph of ${source.name}: ${recording.played.length} paths`]),
        // The walk is on the source's skeleton: its ASF goes with it.
        ...(asf && recording.clip.source === 'amc' ? { asf } : {}),
      };
      const clip = this.addClip(parsed, true);
      this.sources.set(clip, source);
      const outcome: DriveOutcome = {
        source, settings: s, model, recording, clip, root, reached: recording.status.reached, paths: pathSequence(model, recording.played),
        transitions: { ...c.transitionMatrix(), row: c.currentPath()?.path.index ?? -1 },
        analysis: result.analysis,
      };
      const walked = `${c.time_s.toFixed(1)} s (${recording.played.length} path${recording.played.length === 1 ? '' : 's'})`;
      const text = stopped ? `stopped after ${walked}, ${recording.status.text}; the walk so far is added`
        : s.random ? `random walk: ${walked}` : recording.status.text;
      this.set({ phase: stopped ? 'stopped' : 'done', text: cannot ? `${text}; ${cannot}` : text, steering: cannot, last: outcome });
      return outcome;
    } catch (err) {
      if (id === this.run_) this.set({ phase: 'error', text: `Drive: ${err instanceof Error ? err.message : String(err)}` });
      return null;
    }
  }

  /** Whether an export of the last drive can be made (AMC needs the source's ASF skeleton). */
  canExport(kind: DriveExportKind): boolean {
    const o = this.state.last;
    if (!o) return false;
    return kind === 'amc' || kind === 'asf' ? sourceAsf(o.source) !== null && o.recording.clip.source === 'amc' : true;
  }

  /** The file of an export of the last drive, or null. */
  exportFile(kind: DriveExportKind): { name: string; mime: string; text: string } | null {
    const o = this.state.last;
    if (!o || !this.canExport(kind)) return null;
    const base = o.clip.name.replace(/[^\w.-]+/g, '_').replace(/^_+|_+$/g, '');
    switch (kind) {
      case 'asf': { const a = sourceAsf(o.source)!; return { name: a.name, mime: 'text/plain', text: a.text }; }
      case 'amc': { const a = sourceAsf(o.source)!; return { name: `${base}.amc`, mime: 'text/plain', text: writeAmc(o.recording.clip, parseAsf(a.text, a.name)) }; }
      case 'bvh': return { name: `${base}.bvh`, mime: 'text/plain', text: writeBvh(o.recording.clip) };
      case 'paths-json': return { name: `${base}-paths.json`, mime: 'application/json', text: JSON.stringify({ paths: o.paths }, null, 2) + '\n' };
    }
  }
}
