/**
 * Semaphore templates (docs/gestures.md §7): each symbol of the alphabet rendered from the
 * Vitruvian model on a plain background and taken through the same pipeline as camera frames
 * (face detection included), so that templates and live states share every step.
 */
import { GESTURE_STATE_LENGTH, mirrorGestureState } from './particles';
import type { GesturePipeline, GesturePipelineOptions } from './pipeline';
import shipped from './semaphoreTemplates.json';
import { Raster, type Rgb } from './paint';
import { SEMAPHORE, type SemaphoreSymbol } from './semaphore';
import { bodyExtent, renderBody, VITRUVIAN, type VitruvianModel } from './vitruvian';

export interface SemaphoreTemplate {
  symbol: SemaphoreSymbol;
  psi: Float64Array;
  /** Ψ* of the template: a frame near it is this symbol seen in a mirror. */
  mirrored: Float64Array;
}

/**
 * Template renders need room for the raised arms: this size, whatever the camera's. The
 * shipped templates are the renders of a pipeline of this size with these options (and the
 * defaults otherwise).
 */
export const SHIPPED_TEMPLATE_SIZE = { width: 640, height: 480 } as const;
export const SHIPPED_TEMPLATE_OPTIONS: Partial<GesturePipelineOptions> = { detectEveryFrame: true };

/** Background of the template renders: a plain light grey. */
export const TEMPLATE_BACKGROUND: Rgb = [190, 195, 200];

/**
 * Renders every symbol (A–Z, numerals, cancel, rest) at the centre of a frame of the
 * pipeline's size, the head sized to fit the raised arms. Throws when a render yields no
 * state: the templates must be complete.
 */
export function buildSemaphoreTemplates(pipeline: GesturePipeline, model: VitruvianModel = VITRUVIAN): SemaphoreTemplate[] {
  const { width, height } = pipeline;
  const ext = bodyExtent(model);
  const head = Math.floor(Math.min((0.9 * height) / (ext.up + ext.down), (0.9 * width) / (2 * ext.half)));
  const raster = new Raster(width, height);
  const out: SemaphoreTemplate[] = [];
  for (const pose of SEMAPHORE) {
    raster.fill(TEMPLATE_BACKGROUND);
    renderBody(raster, model, { x: width / 2, y: height / 2 - ((ext.up - ext.down) / 2) * head, head, right: pose.right, left: pose.left });
    pipeline.reset();
    const frame = pipeline.process(raster.rgba);
    if (!frame.psi) throw new Error(`templates: the ${pose.symbol} render gave no state (${frame.message})`);
    const psi = Float64Array.from(frame.psi);
    out.push({ symbol: pose.symbol, psi, mirrored: mirrorGestureState(psi) });
  }
  pipeline.reset();
  return out;
}

/** Templates as plain numbers (to cache or send to another thread) and back. */
export function templatesToJson(t: readonly SemaphoreTemplate[]): { symbol: SemaphoreSymbol; psi: number[] }[] {
  return t.map((x) => ({ symbol: x.symbol, psi: Array.from(x.psi) }));
}

export function templatesFromJson(json: readonly { symbol: SemaphoreSymbol; psi: readonly number[] }[]): SemaphoreTemplate[] {
  return json.map((x) => {
    if (x.psi.length !== GESTURE_STATE_LENGTH) throw new RangeError(`templates: ${x.symbol} has ${x.psi.length} numbers, Ψ has ${GESTURE_STATE_LENGTH}`);
    const psi = Float64Array.from(x.psi);
    return { symbol: x.symbol, psi, mirrored: mirrorGestureState(psi) };
  });
}

/**
 * The templates of the default pipeline, rendered ahead of time by scripts/render-templates.ts
 * (a unit test renders them again and compares): a live session starts without rendering.
 */
export function shippedSemaphoreTemplates(): SemaphoreTemplate[] {
  return templatesFromJson(shipped.templates as { symbol: SemaphoreSymbol; psi: number[] }[]);
}
