/**
 * Live gestures end to end in headless Chromium (docs/gestures.md §15): Chromium's fake webcam
 * plays .y4m files rendered with the project's Vitruvian model (src/gestures/vitruvian.ts,
 * painted by src/gestures/paint.ts; written by tests/e2e/fixtureClips.ts) on a plain wall with
 * sensor noise (clutter is covered by the Node session test and the gestures bench) — the model spelling HELLO in flag semaphore, holding each letter; an empty scene; two
 * people of different sizes — and the camera panel's Gestures mode must read them: the letter
 * strip reads HELLO, the empty scene says there is no face and records no state, the two
 * people are told apart and the larger face is used. A video file of the same footage (then
 * an H seen in a mirror) is read frame by frame to exactly HELLO, the mirrored H shown as such.
 * A denied camera leaves a clear message and a usable page. No speed is asserted: the test waits for frames, however long they take.
 */
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { beforeAll, describe, expect, inject, it } from 'vitest';
import { HELLO_AT, HELLO_WORD as WORD, CLIP_WIDTH as W } from '../../bench/gestureClips';
import { headBox, VITRUVIAN } from '../../src/gestures/vitruvian';
import { writeWebm } from '../webm';
import { closeSession, openBrowser, shot, type Session } from './browser';
import { fixtureClipsReady, TWO_PEOPLE } from './fixtureClips';

const site = inject('site');
const { large: LARGE } = TWO_PEOPLE;

let clips = { hello: '', empty: '', two: '', mirrored: '' };
let mirroredFrames = 0;

// The clips are rendered by the e2e setup's own process while the site builds (tests/e2e/fixtureClips.ts).
beforeAll(async () => {
  const dir = join(inject('fixtureClips'), 'gestures');
  const done = await fixtureClipsReady(inject('fixtureClips'), 'gestures', 30_000);
  console.log(`[gestures e2e] clips rendered in ${done.ms} ms ${done.writtenHere ? 'by the test (the setup\'s process was starved)' : 'in the setup\'s process'} (the test waited ${done.waited} ms)`);
  clips = { hello: join(dir, 'hello.y4m'), empty: join(dir, 'empty.y4m'), two: join(dir, 'two.y4m'), mirrored: join(dir, 'mirrored.y4m') };
  mirroredFrames = done.mirroredFrames!;
}, 900_000);

const fakeCamera = (y4m: string) => ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${y4m}`];

const panelData = (page: Page) => page.evaluate(() => ({ ...document.querySelector<HTMLElement>('[data-testid="gesture-panel"]')!.dataset }));

/** Waits until the gesture panel's data attribute `key` passes `test` (generous: the machine may be loaded). */
async function waitData(page: Page, key: string, test: string, timeout = 180_000): Promise<void> {
  await page.waitForFunction(([k, f]) => {
    const v = document.querySelector<HTMLElement>('[data-testid="gesture-panel"]')?.dataset[k];
    return v !== undefined && (new Function('v', `return (${f})`) as (v: string) => boolean)(v);
  }, [key, test] as const, { timeout, polling: 100 });
}

/** The page in the camera panel's Gestures mode, the webcam on and the reader started. */
async function startGestures(y4m: string): Promise<Session> {
  const s = await openBrowser({ width: 1280, height: 900 }, { args: fakeCamera(y4m) });
  await s.page.goto(site.isolated);
  await s.page.check('[data-testid="camera-mode-gestures"]');
  await s.page.click('[data-testid="gesture-start"]');
  await waitData(s.page, 'ready', 'v === "true"');
  return s;
}

describe('the Gestures mode with the fake webcam', () => {
  it('reads HELLO spelled by the Vitruvian model, with the face box, the ellipses, α⃗ and η⃗ drawn', { timeout: 600_000 }, async () => {
    const s = await startGestures(clips.hello);
    const { page } = s;
    try {
      // The clip loops and the reader may start in the middle of a word: clear the strip in a
      // rest after an O (the word's end), then one whole HELLO must be read. The webcam is live:
      // on a starved machine a letter's frames can all be dropped, so a word read short is
      // read again on the next loop (at most three), and only the last must be exact.
      await waitData(page, 'frames', 'Number(v) >= 5');
      const words: string[] = [];
      for (let attempt = 0; attempt < 3 && words.at(-1) !== 'HELLO'; attempt++) {
        await page.waitForFunction(() => {
          const d = document.querySelector<HTMLElement>('[data-testid="gesture-panel"]')!.dataset;
          return d.text!.endsWith('O') && d.symbol === 'rest';
        }, undefined, { timeout: 240_000, polling: 50 });
        const before = (await panelData(page)).text!;
        // Whatever was read before the clear was HELLO's letters: none that is not in it.
        expect(before).toMatch(/^[HELO]+$/);
        if (attempt === 0) expect('HELLO'.repeat(4)).toContain(before);
        await page.click('[data-testid="gesture-clear"]');
        await waitData(page, 'text', 'v === ""', 10_000);
        await waitData(page, 'text', 'v.length >= 5', 240_000);
        words.push((await panelData(page)).text!);
      }
      if (words.length > 1) console.log(`[gestures e2e] words read before HELLO (frames dropped on a busy machine): ${words.slice(0, -1).join(', ')}`);
      const d = await panelData(page);
      expect(d.text).toBe('HELLO');
      expect(await page.textContent('[data-testid="gesture-letters"]')).toBe('HELLO');
      const chips = await page.$$eval('[data-testid="gesture-symbols"] li', (ls) => ls.map((l) => `${l.textContent}${(l as HTMLElement).dataset.mirrored === 'true' ? '*' : ''}`));
      expect(chips).toEqual(['H', 'E', 'L', 'L', 'O']);
      expect(await page.isEnabled('[data-testid="gesture-copy"]')).toBe(true);
      // One face (the model's), found where it was drawn.
      expect(d.faces).toBe('1');
      const [fx, fy, fw, fh] = d.face!.split(',').map(Number) as [number, number, number, number];
      const head = headBox(VITRUVIAN, { ...HELLO_AT, ...WORD.at(0) });
      expect(Math.abs(fx + fw / 2 - (head.x + head.width / 2))).toBeLessThan(0.25 * head.width);
      expect(Math.abs(fy + fh / 2 - (head.y + head.height / 2))).toBeLessThan(0.25 * head.height);
      // The overlay shows the face box, the ellipses and the vectors: its colours are on the canvas.
      await waitData(page, 'status', 'v === "ok"', 60_000);
      const colours = await page.evaluate(() => {
        const c = document.querySelector<HTMLCanvasElement>('[data-testid="gesture-overlay"]')!;
        const px = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
        const seen = new Set<string>();
        for (let q = 0; q < px.length; q += 4) if (px[q + 3] === 255) seen.add(`${px[q]},${px[q + 1]},${px[q + 2]}`);
        return { width: c.width, height: c.height, seen: [...seen] };
      });
      expect(colours.width).toBe(W);
      expect(colours.seen).toEqual(expect.arrayContaining(['40,220,90', '255,210,40', '240,70,200', '60,200,255']));
      // The live Z/Z* plot of the gesture states has been drawn.
      expect(Number(d.states)).toBeGreaterThan(10);
      expect(Number(await page.getAttribute('[data-testid="gesture-live-plot"]', 'data-end'))).toBeGreaterThan(10);
      await shot(page, 'gestures-hello');
      const timings = ['fps', 'msFace', 'msSkin', 'msBlobs', 'msParticles', 'msRecogniser', 'msWorker', 'dropped'].map((k) => `${k} ${d[k]}`).join(', ');
      console.log(`[measure] gestures live ${d.source}: ${timings}`);
      await page.click('[data-testid="gesture-stop"]');
      await waitData(page, 'state', 'v === "idle"', 20_000);
      expect(await page.textContent('[data-testid="gesture-message"]')).toMatch(/Stopped after \d+ frames \(\d+ dropped/);
      // The text stays after Stop.
      expect(await page.textContent('[data-testid="gesture-letters"]')).toBe('HELLO');
      // The motion graph of the gesture states, read in the graph worker: the held signs and
      // the rest between them are states of their own.
      await page.click('[data-testid="gesture-graph"]');
      await page.waitForFunction(() => Number(document.querySelector<HTMLElement>('[data-testid="gesture-graph-result"]')?.dataset.nodes) >= 1, undefined, { timeout: 120_000, polling: 100 });
      expect(Number(await page.getAttribute('[data-testid="gesture-graph-result"]', 'data-nodes'))).toBeGreaterThanOrEqual(2);
      expect(await page.textContent('[data-testid="gesture-graph-result"]')).toMatch(/Reading: .* states?/);
    } finally {
      await closeSession(s);
    }
  });

  it('says there is no face in an empty scene, and the particles wait', { timeout: 600_000 }, async () => {
    const s = await startGestures(clips.empty);
    const { page } = s;
    try {
      await waitData(page, 'frames', 'Number(v) >= 10');
      const d = await panelData(page);
      expect(d.status).toBe('no-face');
      expect(d.states).toBe('0');
      expect(d.text).toBe('');
      expect(await page.textContent('[data-testid="gesture-status"]')).toMatch(/no face in view: the particles wait/);
      expect(await page.textContent('[data-testid="gesture-reading"]')).toMatch(/wait/);
    } finally {
      await closeSession(s);
    }
  });

  it('with two people, uses the larger face and says so', { timeout: 600_000 }, async () => {
    const s = await startGestures(clips.two);
    const { page } = s;
    try {
      await waitData(page, 'faces', 'v === "2"');
      const d = await panelData(page);
      expect(await page.textContent('[data-testid="gesture-status"]')).toMatch(/2 faces: using the larger/);
      const [fx, , fw] = d.face!.split(',').map(Number) as [number, number, number];
      const large = headBox(VITRUVIAN, { ...LARGE, ...WORD.at(0) });
      expect(Math.abs(fx + fw / 2 - (large.x + large.width / 2))).toBeLessThan(0.25 * large.width);
      await shot(page, 'gestures-two-people');
    } finally {
      await closeSession(s);
    }
  });

  it('a video file is read frame by frame: HELLO, and an H seen in a mirror shown as such and not spelled', { timeout: 600_000 }, async () => {
    const s = await openBrowser({ width: 1280, height: 900 });
    const { page } = s;
    try {
      // The footage, encoded in the page (VP8, WebCodecs) from the .y4m frames and wrapped in WebM.
      await page.goto(site.isolated);
      // The .y4m reaches the page as a chosen file (an input of the test's own, outside the app).
      await page.evaluate(() => {
        const input = document.createElement('input');
        input.type = 'file';
        input.id = 'test-clip';
        input.hidden = true;
        document.body.appendChild(input);
      });
      await page.setInputFiles('#test-clip', clips.mirrored);
      const chunks = await page.evaluate(async () => {
        const input = document.querySelector<HTMLInputElement>('#test-clip')!;
        const buf = new Uint8Array(await input.files![0]!.arrayBuffer());
        input.remove();
        const end = buf.indexOf(10);
        const header = new TextDecoder().decode(buf.subarray(0, end));
        const w = Number(/ W(\d+)/.exec(header)![1]), h = Number(/ H(\d+)/.exec(header)![1]), fps = Number(/ F(\d+):1/.exec(header)![1]);
        const out: { data: string; timestamp: number; key: boolean }[] = [];
        let failure: unknown = null;
        const enc = new VideoEncoder({
          output: (chunk) => {
            const b = new Uint8Array(chunk.byteLength);
            chunk.copyTo(b);
            let bin = '';
            for (let k = 0; k < b.length; k += 0x8000) bin += String.fromCharCode(...b.subarray(k, k + 0x8000));
            out.push({ data: btoa(bin), timestamp: chunk.timestamp, key: chunk.type === 'key' });
          },
          error: (e) => { failure = e; },
        });
        enc.configure({ codec: 'vp8', width: w, height: h, bitrate: 6_000_000, framerate: fps });
        const bytes = (w * h * 3) / 2;
        for (let p = end + 1, k = 0; p + 6 + bytes <= buf.length; p += 6 + bytes, k++) {
          const f = new VideoFrame(buf.subarray(p + 6, p + 6 + bytes), { format: 'I420', codedWidth: w, codedHeight: h, timestamp: Math.round((k * 1e6) / fps), duration: Math.round(1e6 / fps) });
          enc.encode(f, { keyFrame: k % fps === 0 });
          f.close();
          while (enc.encodeQueueSize > 8) await new Promise((r) => setTimeout(r, 5));
        }
        await enc.flush();
        enc.close();
        if (failure) throw new Error(String(failure));
        return out;
      });
      expect(chunks).toHaveLength(mirroredFrames);
      const webm = writeWebm(chunks.map((c) => ({ data: new Uint8Array(Buffer.from(c.data, 'base64')), timestamp: c.timestamp, key: c.key })), { width: W, height: 480 });
      await page.check('[data-testid="camera-mode-gestures"]');
      await page.setInputFiles('[data-testid="gesture-video-file"]', { name: 'hello-mirrored.webm', mimeType: 'video/webm', buffer: Buffer.from(webm) });
      await waitData(page, 'videoDone', 'v === "true"', 400_000);
      const d = await panelData(page);
      // Every frame of the file was read, none dropped.
      expect(Number(d.frames)).toBe(mirroredFrames);
      expect(await page.textContent('[data-testid="gesture-stats"]')).toMatch(/every frame read/);
      expect(d.text).toBe('HELLO');
      expect(await page.textContent('[data-testid="gesture-letters"]')).toBe('HELLO');
      const chips = await page.$$eval('[data-testid="gesture-symbols"] li', (ls) => ls.map((l) => `${l.textContent}${(l as HTMLElement).dataset.mirrored === 'true' ? '*' : ''}`));
      expect(chips).toEqual(['H', 'E', 'L', 'L', 'O', 'H*']);
      expect(await page.getAttribute('[data-testid="gesture-symbols"] li:last-child', 'aria-label')).toBe('letter H, mirrored');
      await shot(page, 'gestures-file-mirrored');
    } finally {
      await closeSession(s);
    }
  });

  it('a denied camera: a clear message, and the page keeps working', { timeout: 300_000 }, async () => {
    // No --use-fake-ui-for-media-stream: the permission request is refused.
    const s = await openBrowser({ width: 1280, height: 900 }, { args: ['--use-fake-device-for-media-stream'] });
    const { page } = s;
    try {
      await page.goto(site.isolated);
      await page.check('[data-testid="camera-mode-gestures"]');
      await page.click('[data-testid="gesture-start"]');
      await waitData(page, 'state', 'v === "denied"', 60_000);
      expect(await page.textContent('[data-testid="gesture-message"]')).toMatch(/permission was denied/i);
      // Still usable: the buttons are there, and the body-image mode comes back.
      expect(await page.isVisible('[data-testid="gesture-start"]')).toBe(true);
      expect(await page.isEnabled('[data-testid="gesture-video-file"]')).toBe(true);
      await page.check('[data-testid="camera-mode-body"]');
      expect(await page.isVisible('[data-testid="camera-start"]')).toBe(true);
      expect(await page.isVisible('[data-testid="gesture-panel"]')).toBe(false);
    } finally {
      await closeSession(s);
    }
  });
});
