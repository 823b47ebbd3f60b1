/**
 * A live gesture session (docs/gestures.md §13): frames in time order through the pipeline with
 * face tracking, each state read by the semaphore recogniser, the held symbols spelled into
 * text. Built for the vision worker (one per camera size); DOM-free, so Node tests run it on
 * rendered footage. The templates are rendered once, at the session's start, by the same
 * pipeline.
 */
import type { CascadeClassifier, GesturesCv as Cv } from './opencvGestures';
import { GesturePipeline, type GestureFrame, type GesturePipelineOptions } from './pipeline';
import { SemaphoreRecogniser, type RecogniserOptions, type RecogniserUpdate, type SemaphoreEvent } from './recogniser';
import { spellSemaphore } from './semaphore';
import { buildSemaphoreTemplates, SHIPPED_TEMPLATE_OPTIONS, SHIPPED_TEMPLATE_SIZE, type SemaphoreTemplate } from './templates';

export interface GestureStep {
  frame: GestureFrame;
  reading: RecogniserUpdate;
  /** The text spelled so far. */
  text: string;
}

export class GestureSession {
  readonly pipeline: GesturePipeline;
  readonly templates: readonly SemaphoreTemplate[];
  readonly recogniser: SemaphoreRecogniser;

  /**
   * `templates`, when given, are used as they are (the shipped ones, for the default
   * pipeline); otherwise they are rendered here through a pipeline with these options.
   */
  constructor(cv: Cv, classifier: CascadeClassifier, width: number, height: number, options: Partial<GesturePipelineOptions> = {}, recogniser: Partial<RecogniserOptions> = {}, templates?: readonly SemaphoreTemplate[]) {
    if (templates) {
      this.templates = templates;
    } else {
      const renderer = new GesturePipeline(cv, classifier, SHIPPED_TEMPLATE_SIZE.width, SHIPPED_TEMPLATE_SIZE.height, { ...options, ...SHIPPED_TEMPLATE_OPTIONS });
      try {
        this.templates = buildSemaphoreTemplates(renderer);
      } finally {
        renderer.delete();
      }
    }
    this.pipeline = new GesturePipeline(cv, classifier, width, height, options);
    this.recogniser = new SemaphoreRecogniser(this.templates, recogniser);
  }

  /** The symbols read so far (mirrored ones included, flagged). */
  get events(): readonly SemaphoreEvent[] {
    return this.recogniser.events;
  }

  /** Text from the symbols read so far; mirrored readings are not spelled. */
  get text(): string {
    return spellSemaphore(this.recogniser.events.filter((e) => !e.mirrored).map((e) => e.symbol));
  }

  /** One camera frame (RGBA, rows down) at a time in ms. */
  step(rgba: ArrayLike<number>, timeMs: number): GestureStep {
    const frame = this.pipeline.process(rgba);
    const reading = this.recogniser.update(frame.psi, timeMs);
    return { frame, reading, text: this.text };
  }

  /** Start again: forget the tracked face and the text. */
  reset(): void {
    this.pipeline.reset();
    this.recogniser.reset();
  }

  delete(): void {
    this.pipeline.delete();
  }
}
