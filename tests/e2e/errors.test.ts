/**
 * Bad files as a new user opens them: an AMC with no subject number in its name that is empty,
 * binary or not AMC gets its own error at once (not a request for its skeleton), and many
 * failures make one list, newest first, collapsed to the newest, with "dismiss all".
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { seriousViolations } from './axe';
import { openBrowser, shot, waitStatus, type Session } from './browser';

const site = inject('site');

type Upload = { name: string; mimeType: string; buffer: Buffer };
const text = (name: string, body: string): Upload => ({ name, mimeType: 'text/plain', buffer: Buffer.from(body) });

async function choose(page: Page, files: Upload[]): Promise<void> {
  await page.setInputFiles('[data-testid="open-files"]', files);
}

async function errorTexts(page: Page): Promise<string[]> {
  return page.$$eval('[data-testid="errors"] li .msg', (ls) => ls.map((l) => l.textContent ?? ''));
}

/** How many of the list's entries take up room on the page. */
async function visibleErrors(page: Page): Promise<number> {
  return page.$$eval('[data-testid="errors"] li', (ls) => ls.filter((l) => l.getBoundingClientRect().height > 0).length);
}

describe('bad files', () => {
  let s: Session;

  beforeAll(async () => {
    s = await openBrowser({ width: 1280, height: 800 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — .* ready$/);
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('an empty, binary or non-AMC file with no subject number gets its real error at once', async () => {
    const status = await s.page.textContent('[data-testid="status"]');
    await choose(s.page, [
      text('empty.amc', ''),
      { name: 'noise.amc', mimeType: 'application/octet-stream', buffer: Buffer.from(Array.from({ length: 3000 }, (_, k) => (k * 37 + 1) % 256)) },
      text('diary.amc', 'Dear diary,\n\ntoday I walked.\n'),
    ]);
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="errors"] li').length === 3);
    // Newest first: in the order the files were read, reversed.
    expect(await errorTexts(s.page)).toEqual([
      'diary.amc:1: "Dear" before any frame: not an AMC file?',
      expect.stringMatching(/^noise\.amc:\d+: binary data/),
      'empty.amc: the file is empty',
    ]);
    expect(await s.page.textContent('[data-testid="notes"]')).not.toMatch(/needs its skeleton/);
    // Nothing loaded was lost.
    expect(await s.page.textContent('[data-testid="status"]')).toBe(status);
    await shot(s.page, '14-bad-amc-without-skeleton');
  });

  it('many failures make one collapsed list: the newest shows, all on demand, dismissed at once', async () => {
    const box = s.page.locator('[data-testid="error-box"]');
    const one = (await s.page.$$eval('[data-testid="errors"] li', (ls) => ls[0]!.getBoundingClientRect().height));
    await choose(s.page, [
      text('broken.bvh', 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition\n'),
      text('nonsense.asf', 'this is not a skeleton\n'),
      text('blank.bvh', ''),
    ]);
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="errors"] li').length === 6);
    const errors = await errorTexts(s.page);
    expect(errors).toHaveLength(6);
    expect(errors[0]).toBe('blank.bvh: the file is empty');
    // The skeleton is checked before the clips are read.
    expect(errors[1]).toMatch(/^broken\.bvh:\d+: /);
    expect(errors[2]).toMatch(/^nonsense\.asf: no :bonedata section/);
    expect(errors.slice(3)).toEqual([
      'diary.amc:1: "Dear" before any frame: not an AMC file?',
      expect.stringMatching(/^noise\.amc:\d+: binary data/),
      'empty.amc: the file is empty',
    ]);
    // Collapsed: the newest alone, and the whole box about one banner and a row of buttons high.
    expect(await visibleErrors(s.page)).toBe(1);
    const closed = (await box.boundingBox())!.height;
    expect(closed).toBeLessThan(one * 2 + 40);
    const toggle = s.page.locator('[data-testid="errors-toggle"]');
    expect(await toggle.textContent()).toBe('Show all 6 problems');
    expect(await toggle.getAttribute('aria-expanded')).toBe('false');
    // The screen reader hears the newest.
    expect(await s.page.textContent('[data-testid="error-announce"]')).toBe(errors[0]);
    // The list passes axe-core (a list is no alert; the live region beside it is).
    expect(await seriousViolations(s.page)).toEqual([]);
    await shot(s.page, '15-errors-collapsed');

    // Opened by keyboard: every failure shows.
    await toggle.focus();
    await s.page.keyboard.press('Enter');
    expect(await toggle.getAttribute('aria-expanded')).toBe('true');
    expect(await visibleErrors(s.page)).toBe(6);
    await shot(s.page, '16-errors-open');

    // One dismissed, then all.
    await s.page.locator('[data-testid="errors"] li').nth(1).locator('.dismiss').click();
    expect(await errorTexts(s.page)).toEqual([errors[0], ...errors.slice(2)]);
    await s.page.click('[data-testid="errors-dismiss-all"]');
    expect(await errorTexts(s.page)).toEqual([]);
    expect(await box.isHidden()).toBe(true);
    await shot(s.page, '17-errors-dismissed');
  });
});
