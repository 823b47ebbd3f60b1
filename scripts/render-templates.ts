/**
 * Writes src/gestures/semaphoreTemplates.json: the flag-semaphore templates of the default
 * pipeline (docs/gestures.md §7), rendered once here so that a live session does not spend its
 * first seconds rendering them. A unit test renders them again and fails when this file is stale
 * (after a change to the pipeline, the model or the alphabet): run `npm run templates` then.
 */
import { writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { loadFaceCascade } from '../src/gestures/faces';
import { loadOpencvNode, readFaceCascade } from '../src/node/gesturesNode';
import { GesturePipeline } from '../src/gestures/pipeline';
import { buildSemaphoreTemplates, SHIPPED_TEMPLATE_OPTIONS, SHIPPED_TEMPLATE_SIZE, templatesToJson } from '../src/gestures/templates';

const { cv } = await loadOpencvNode();
const pipeline = new GesturePipeline(cv, loadFaceCascade(cv, readFaceCascade()), SHIPPED_TEMPLATE_SIZE.width, SHIPPED_TEMPLATE_SIZE.height, SHIPPED_TEMPLATE_OPTIONS);
const templates = buildSemaphoreTemplates(pipeline);
pipeline.delete();
const out = fileURLToPath(new URL('../src/gestures/semaphoreTemplates.json', import.meta.url));
// One template per line, so that a change shows as a readable diff.
const lines = templatesToJson(templates).map((t) => '  ' + JSON.stringify(t));
writeFileSync(out, `{"width": ${SHIPPED_TEMPLATE_SIZE.width}, "height": ${SHIPPED_TEMPLATE_SIZE.height}, "templates": [\n${lines.join(',\n')}\n]}\n`);
console.log(`templates: ${templates.length} symbols at ${SHIPPED_TEMPLATE_SIZE.width} × ${SHIPPED_TEMPLATE_SIZE.height} written to ${out}`);
