/**
 * Hosts the parsers so reading a 200 MB AMC never blocks the page. One request at a time
 * (the page queues them); progress goes out at most every 50 ms; every failure comes back as
 * file + line + problem.
 */
import { parseAsf, type AsfSkeleton } from '../src/mocap/asf';
import { AmcParser } from '../src/mocap/amc';
import { clipFromAmc } from '../src/mocap/clip';
import { parseBvh } from '../src/mocap/bvh';
import { InputError } from '../src/mocap/errors';
import { clipFromSynth, synthesize, SYNTH_MOTIONS } from '../src/mocap/synth';
import { clipTransfers, type ParsedClip } from '../src/mocap/parsedClip';
import type { ParseReply, ParseRequest } from '../src/mocap/messages';
import { prepareClip } from '../src/similarity/prepare';

declare const self: DedicatedWorkerGlobalScope;

const post = (m: ParseReply, transfer: Transferable[] = []) => self.postMessage(m, transfer);

/** Parsed skeletons by file identity, with the ASF's text (a clip keeps it to write AMC on): many AMCs share one ASF. */
const skeletons = new Map<string, { sk: AsfSkeleton; text: string }>();

async function skeleton(file: File): Promise<{ sk: AsfSkeleton; text: string }> {
  const key = `${file.name}:${file.size}:${file.lastModified}`;
  let entry = skeletons.get(key);
  if (!entry) {
    const text = await file.text();
    entry = { sk: parseAsf(text, file.name), text };
    skeletons.set(key, entry);
  }
  return entry;
}

function progress(id: number, file: string): (fraction: number) => void {
  let last = 0;
  return (fraction) => {
    const now = performance.now();
    if (now - last < 50 && fraction < 1) return;
    last = now;
    post({ type: 'progress', id, fraction, file });
  };
}

async function handle(req: ParseRequest): Promise<void> {
  switch (req.type) {
    case 'asf': {
      const { sk } = await skeleton(req.file);
      post({ type: 'skeleton', id: req.id, file: req.file.name, bones: sk.bones.length });
      return;
    }
    case 'amc': {
      const { sk, text: asfText } = await skeleton(req.asf);
      const report = progress(req.id, req.amc.name);
      const parser = new AmcParser(sk, req.amc.name, req.amc.size);
      const reader = req.amc.stream().pipeThrough(new TextDecoderStream()).getReader();
      let chars = 0;
      const total = Math.max(1, req.amc.size);
      for (;;) {
        const { done, value } = await reader.read();
        if (done) break;
        parser.push(value);
        chars += value.length;
        // Bytes ≈ characters for these ASCII files; reading is most of the work.
        report(Math.min(0.85, (chars / total) * 0.85));
      }
      const motion = parser.finish();
      const clip = clipFromAmc(sk, motion, req.amc.name);
      report(0.92);
      const parsed: ParsedClip = { ...prepareClip(clip, 'amc', req.amc.name, [req.asf.name, req.amc.name]), asf: { name: req.asf.name, text: asfText } };
      post({ type: 'clip', id: req.id, clip: parsed }, clipTransfers(parsed));
      return;
    }
    case 'bvh': {
      const report = progress(req.id, req.file.name);
      const text = await req.file.text();
      report(0.3);
      const r = parseBvh(text, req.file.name, { onProgress: (f) => report(0.3 + 0.55 * f) });
      const notes = r.trimmed > 0 ? [`${r.trimmed} leading rest-pose frame${r.trimmed > 1 ? 's' : ''} trimmed`] : [];
      const parsed = prepareClip(r.clip, 'bvh', req.file.name, [req.file.name], notes);
      post({ type: 'clip', id: req.id, clip: parsed }, clipTransfers(parsed));
      return;
    }
    case 'synth': {
      const info = SYNTH_MOTIONS.find((m) => m.name === req.name);
      if (!info) throw new InputError(req.name, 0, `no synthetic motion called "${req.name}"`);
      const s = synthesize(req.name);
      const clip = clipFromSynth(s);
      const parsed = prepareClip(clip, 'synth', req.name, [`${req.name}.asf`, `${req.name}.amc`]);
      parsed.synth = { name: info.name, title: info.title, motif: info.motif, reading: info.reading, asf: s.asf, amc: s.amc };
      post({ type: 'clip', id: req.id, clip: parsed }, clipTransfers(parsed));
      return;
    }
  }
}

let queue: Promise<void> = Promise.resolve();

self.onmessage = (ev: MessageEvent<ParseRequest>) => {
  const req = ev.data;
  queue = queue.then(() => handle(req)).catch((err: unknown) => {
    const file = req.type === 'amc' ? req.amc.name : req.type === 'synth' ? req.name : req.file.name;
    if (err instanceof InputError) {
      post({ type: 'error', id: req.id, file: err.file, line: err.line, problem: err.problem });
    } else {
      post({ type: 'error', id: req.id, file, line: 0, problem: err instanceof Error ? err.message : String(err) });
    }
  });
};
