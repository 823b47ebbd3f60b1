/**
 * Opening motion: files (opened or dropped) are paired into clips (src/mocap/pairing.ts), each
 * read by the parse worker, and added to the store; the built-in demo is synthesised there
 * too. Reading progress, pairing notes and failures go to the store. A failed file never takes
 * loaded work with it.
 *
 *   const loader = new Loader(store, actions);
 *   await loader.openFiles([...input.files]);   // ASF + AMCs, BVHs, in any order and batches
 *   await loader.openDemo('walking');
 */
import { checkAmcHead } from '../mocap/amc';
import { InputError } from '../mocap/errors';
import { planFiles } from '../mocap/pairing';
import type { ParsedClip } from '../mocap/parsedClip';
import type { Actions } from './actions';
import type { PageClip } from './clipData';
import { ParseJobs } from './jobs';
import { releaseClip } from './similarity';
import { showClipPatch, type AppState, type AppStore } from './store';

/** What the loader needs of the parse worker's client (ParseJobs; a test's fake fits). */
export interface ClipReader {
  clip(req: { type: 'amc'; asf: File; amc: File } | { type: 'bvh'; file: File } | { type: 'synth'; name: string }): Promise<ParsedClip>;
  skeleton(file: File): Promise<{ file: string; bones: number }>;
}

/** How much of an AMC waiting for its skeleton is read to check it (bytes). */
const AMC_HEAD_BYTES = 64 * 1024;

export class Loader {
  private readonly reader: ClipReader;
  private nextClip = 1;
  /** Skeletons opened so far, for AMCs that come in later batches. */
  private readonly knownSkeletons: File[] = [];
  /** AMCs still waiting for their skeleton. */
  private waitingAmcs: File[] = [];

  constructor(
    private readonly store: AppStore,
    private readonly actions: Pick<Actions, 'report'>,
    makeReader: (onProgress: (file: string, fraction: number) => void) => ClipReader = (p) => new ParseJobs(p),
    private readonly now: () => number = () => performance.now(),
  ) {
    this.reader = makeReader((file, fraction) => store.set({ reading: { file, fraction } }));
  }

  /** Adds a parsed clip to the store, and shows it when `show`. */
  addClip(parsed: ParsedClip, show: boolean): PageClip {
    const clip: PageClip = { ...parsed, id: `clip${this.nextClip++}` };
    const s = this.store.state;
    const patch: Partial<AppState> = { clips: [...s.clips, clip] };
    if (show) Object.assign(patch, showClipPatch(s, clip.id), { playing: false });
    this.store.set(patch);
    return clip;
  }

  /** Removes a clip; when it was shown, the last one left is shown instead. */
  removeClip(id: string): void {
    const s = this.store.state;
    const clip = s.clips.find((c) => c.id === id);
    if (!clip) return;
    releaseClip(clip);
    const clips = s.clips.filter((c) => c.id !== id);
    this.store.set({ clips, ...(s.currentId === id ? { ...showClipPatch(s, clips[clips.length - 1]?.id ?? null), playing: false } : {}) });
  }

  /** Shows the synthetic motion `name`, synthesising it the first time. */
  async openDemo(name: string): Promise<void> {
    const existing = this.store.state.clips.find((c) => c.origin === 'synth' && c.synth?.name === name);
    if (existing) { this.store.set(showClipPatch(this.store.state, existing.id)); return; }
    this.store.set({ reading: { file: `synthetic ${name}`, fraction: 0 } });
    try {
      this.store.set({ loadStartedAt: this.now() });
      this.addClip(await this.reader.clip({ type: 'synth', name }), true);
    } catch (err) {
      this.actions.report(err, name);
    } finally {
      this.store.set({ reading: null });
    }
  }

  /** Reads a batch of files; the first clip read is shown. */
  async openFiles(files: File[]): Promise<void> {
    if (files.length === 0) return;
    performance.mark('pp:files-chosen');
    this.store.set({ loadStartedAt: this.now() });
    let plan = planFiles(files, this.knownSkeletons, this.waitingAmcs);
    const bad = await this.badHeads(plan.waiting.filter((f) => !this.waitingAmcs.includes(f)));
    // Without them: a file that waited pairs with nothing, so the rest of the plan stays.
    if (bad.size > 0) plan = planFiles(files.filter((f) => !bad.has(f)), this.knownSkeletons, this.waitingAmcs);
    this.knownSkeletons.push(...plan.skeletons);
    this.waitingAmcs = plan.waiting;
    this.store.set({ notes: plan.notes });
    // A skeleton opened on its own is checked now, so a bad one is reported at once.
    const used = new Set(plan.jobs.flatMap((j) => (j.kind === 'amc' ? [j.asf] : [])));
    for (const asf of plan.skeletons.filter((f) => !used.has(f))) {
      try {
        const sk = await this.reader.skeleton(asf);
        if (this.waitingAmcs.length === 0 && plan.jobs.length === 0) {
          this.store.set({ notes: [...this.store.state.notes, `${sk.file}: skeleton with ${sk.bones} bones; open its .amc files`] });
        }
      } catch (err) {
        this.knownSkeletons.splice(this.knownSkeletons.indexOf(asf), 1);
        this.actions.report(err, asf.name);
      }
    }
    let shown = false;
    for (const job of plan.jobs) {
      const name = job.kind === 'amc' ? job.amc.name : job.file.name;
      this.store.set({ reading: { file: name, fraction: 0 } });
      try {
        const parsed = await this.reader.clip(job.kind === 'amc' ? { type: 'amc', asf: job.asf, amc: job.amc } : { type: 'bvh', file: job.file });
        this.addClip(parsed, !shown);
        shown = true;
      } catch (err) {
        this.actions.report(err, name);
        if (job.kind === 'amc' && err instanceof InputError && err.file === job.asf.name) {
          const k = this.knownSkeletons.indexOf(job.asf);
          if (k >= 0) this.knownSkeletons.splice(k, 1);
        }
      }
    }
    this.store.set({ reading: null });
  }

  /**
   * AMCs that must wait for their skeleton, checked as far as they can be without one: an
   * empty, binary or non-AMC file gets its own error at once instead of a request for a
   * skeleton. Returns the bad ones (reported).
   */
  private async badHeads(amcs: readonly File[]): Promise<Set<File>> {
    const bad = new Set<File>();
    for (const amc of amcs) {
      try {
        checkAmcHead(amc.name, await amc.slice(0, AMC_HEAD_BYTES).text(), amc.size <= AMC_HEAD_BYTES);
      } catch (err) {
        bad.add(amc);
        this.actions.report(err, amc.name);
      }
    }
    return bad;
  }
}
