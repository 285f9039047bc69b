// The timeline editor on a sample demonstration: a new utterance typed with
// the keyboard while the video plays, its end edge dragged onto a key state
// (it snaps), aligned to the states it covers and the bracket's end dragged,
// then undo and redo, also
// after a reload; the help overlay and the thumbnail strip.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { videoDuration } from '../lib/harness.mjs';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

test('keyboard segmentation, snapping, aligning, undo and redo', { timeout: 180_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(sample.id)}/demonstrations`);
    const demo = demos.items[1];
    const base = `/api/v1/demonstrations/${encodeURIComponent(demo.id)}`;
    const utterancesNow = async () => (await apiJson(server, 'GET', `${base}/utterances`)).items;
    const before = await utterancesNow();
    const states = (await apiJson(server, 'GET', `${base}/streams/states`)).t_ms;

    const page = await browser.ctx.newPage();
    await page.setViewportSize({ width: 1400, height: 1000 });
    await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
    await page.getByTestId('timeline').waitFor();
    await videoDuration(page);
    await page.getByTestId('key-state').nth(states.length - 1).waitFor();

    // Segmentation while playing: S starts a segment, S again ends it (both
    // ends moved back by the reaction lag, so the length is the time between).
    await page.locator('h1').click();
    await page.keyboard.press(' ');
    await page.waitForFunction(() => document.querySelector('[data-testid="video"]').currentTime > 1.0, null, { timeout: 20_000 });
    await page.keyboard.press('s');
    await page.getByTestId('segment-recording').waitFor();
    await sleep(1500);
    await page.keyboard.press('s');
    await page.keyboard.press(' '); // pause
    let created;
    for (let i = 0; i < 50 && !created; i++) {
      await sleep(100);
      created = (await utterancesNow()).find((u) => !before.some((b) => b.id === u.id));
    }
    assert.ok(created, 'the keyboard made an utterance');
    const length = created.end_ms - created.start_ms;
    assert.ok(length > 1000 && length < 2200, `a segment of about 1.5 s, got ${length} ms`);
    assert.ok(created.start_ms >= 700, `it started after a second of playback, less the lag: ${created.start_ms}`);
    assert.equal(created.text, '');

    // Drag its end edge to a few pixels past a key state beyond it: it snaps there.
    const target = states.find((t) => t > created.end_ms + 300) ?? states[states.length - 1];
    const block = page.locator(`[data-testid="utterance-block"][data-utterance-id="${created.id}"]`);
    await block.waitFor();
    await page.getByTestId('tier-utterances').scrollIntoViewIfNeeded();
    const edge = await block.getByTestId('edge-end').boundingBox();
    const tick = await page.locator(`[data-testid="key-state"][data-ms="${target}"]`).boundingBox();
    await page.mouse.move(edge.x + edge.width / 2, edge.y + edge.height / 2);
    await page.mouse.down();
    await page.mouse.move(tick.x + tick.width / 2 + 4, edge.y + edge.height / 2, { steps: 8 });
    await page.mouse.up();
    await page.locator(`[data-testid="utterance-block"][data-utterance-id="${created.id}"][data-end-ms="${target}"]`).waitFor();
    let stored = (await utterancesNow()).find((u) => u.id === created.id);
    for (let i = 0; i < 30 && stored.end_ms !== target; i++) {
      await sleep(100);
      stored = (await utterancesNow()).find((u) => u.id === created.id);
    }
    assert.equal(stored.end_ms, target, 'the edge snapped exactly onto the key state');

    // Align it to the states it covers (A on the selected utterance).
    await page.keyboard.press('a');
    const bracket = page.locator(`[data-testid="alignment-bracket"][data-utterance-id="${created.id}"]`);
    await bracket.waitFor();
    const end = states.indexOf(target);
    assert.equal(Number(await bracket.getAttribute('data-end-index')), end);

    // Drag the bracket's end one state further.
    const endHandle = await bracket.getByTestId('bracket-end').boundingBox();
    const next = await page.locator(`[data-testid="key-state"][data-ms="${states[end + 1]}"]`).boundingBox();
    await page.mouse.move(endHandle.x + endHandle.width / 2, endHandle.y + endHandle.height / 2);
    await page.mouse.down();
    await page.mouse.move(next.x + next.width / 2, endHandle.y + endHandle.height / 2, { steps: 6 });
    await page.mouse.up();
    await page.locator(`[data-testid="alignment-bracket"][data-utterance-id="${created.id}"][data-end-index="${end + 1}"]`).waitFor();
    let aligned;
    for (let i = 0; i < 30 && aligned?.end_index !== end + 1; i++) {
      await sleep(100);
      aligned = (await apiJson(server, 'GET', `${base}/alignments`)).items.find((a) => a.utterance_id === created.id);
    }
    assert.equal(aligned.end_index, end + 1, 'the bracket end moved on the server');

    // Undo the bracket move, the alignment, then the drag; redo the drag.
    await page.keyboard.press('Control+z');
    await page.locator(`[data-testid="alignment-bracket"][data-utterance-id="${created.id}"][data-end-index="${end}"]`).waitFor();
    await page.keyboard.press('Control+z');
    await bracket.waitFor({ state: 'detached' });
    await page.keyboard.press('Control+z');
    await page.locator(`[data-testid="utterance-block"][data-utterance-id="${created.id}"][data-end-ms="${created.end_ms}"]`).waitFor();
    await page.keyboard.press('Control+Shift+z');
    await page.locator(`[data-testid="utterance-block"][data-utterance-id="${created.id}"][data-end-ms="${target}"]`).waitFor();

    // Reload: everything is as left, and undo still knows the history.
    await page.reload();
    await page.locator(`[data-testid="utterance-block"][data-utterance-id="${created.id}"][data-end-ms="${target}"]`).waitFor();
    assert.equal(await page.locator(`[data-testid="alignment-bracket"][data-utterance-id="${created.id}"]`).count(), 0);
    await page.locator('h1').click();
    await page.keyboard.press('Control+z');
    await page.locator(`[data-testid="utterance-block"][data-utterance-id="${created.id}"][data-end-ms="${created.end_ms}"]`).waitFor();
    assert.equal((await utterancesNow()).find((u) => u.id === created.id).end_ms, created.end_ms);

    // The help overlay lists the shortcuts.
    await page.keyboard.press('?');
    await page.getByTestId('help-overlay').getByText('undo your last edit').waitFor();
    await page.keyboard.press('Escape');
    await page.getByTestId('help-overlay').waitFor({ state: 'detached' });
    await page.locator('h1').click();

    // Zoomed in, the key states get thumbnails of the video (made by the server).
    await page.keyboard.press('+');
    await page.keyboard.press('+');
    const thumb = page.getByTestId('key-state-thumbnail').first();
    await thumb.waitFor();
    await page.waitForFunction(() => {
      const img = document.querySelector('[data-testid="key-state-thumbnail"]');
      return img && img.complete && img.naturalWidth > 0;
    });
    await page.close();
  }));
