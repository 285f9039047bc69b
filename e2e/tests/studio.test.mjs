// Through the UI: create a project, upload a demonstration (video, states, transcript),
// play and seek the video, edit an utterance and find the edit after a reload; then two
// tabs editing the same utterance get a conflict instead of a silent overwrite.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { makeFixtures, TRANSCRIPT } from '../lib/fixtures.mjs';
import { seekVideo, videoDuration } from '../lib/harness.mjs';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

describe('the studio in a browser', () => {
  let fixtures;
  const studio = useStudio({
    setUp: () => {
      fixtures = makeFixtures();
    },
    tearDown: () => {
      fixtures?.cleanup();
    },
  });

  test('upload a demonstration, play it, seek it, edit an utterance and keep the edit', { timeout: 180_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const page = await browser.ctx.newPage();
      const projectName = `Folding e2e ${Date.now()}`;

      await page.goto(`${server.baseUrl}/`);
      await page.getByTestId('project-form').getByLabel('Name').fill(projectName);
      await page.getByLabel('Description').fill('made by the e2e test');
      await page.getByRole('button', { name: 'Create project' }).click();
      await page.getByRole('link', { name: projectName }).click();
      await page.waitForURL(/\/projects\/[^/]+$/);
      await page.getByTestId('project-title').filter({ hasText: projectName }).waitFor();

      // Upload: create, video (with progress), states, one utterance per transcript line.
      await page.locator('#demo-name').fill('first fold');
      await page.locator('#demo-teacher').fill('ann');
      await page.locator('#demo-video').setInputFiles(fixtures.video);
      await page.locator('#demo-states').setInputFiles(fixtures.states);
      await page.locator('#demo-transcript').setInputFiles(fixtures.transcript);
      await page.getByTestId('upload-submit').click();
      await page.getByTestId('upload-done').waitFor();
      assert.equal(await page.getByTestId('upload-error').count(), 0);

      const item = page.getByTestId('demonstration-item').filter({ hasText: 'first fold' });
      await item.waitFor();
      assert.equal(await item.getByTestId('demonstration-has-video').textContent(), 'yes');
      assert.equal(await item.getByTestId('demonstration-utterance-count').textContent(), String(TRANSCRIPT.length));
      assert.match(await item.getByTestId('demonstration-streams').textContent(), /states.*2-d.*5 samples/);

      // The list survives a reload (it came from the server, not just from local state).
      await page.reload();
      await page.getByTestId('demonstration-item').filter({ hasText: 'first fold' }).getByRole('link', { name: 'first fold' }).click();
      await page.waitForURL(/\/demonstrations\/[^/]+$/);
      const demoId = decodeURIComponent(new URL(page.url()).pathname.split('/').pop());

      // The video: metadata, duration, seeking through HTTP ranges.
      const duration = await videoDuration(page);
      assert.ok(duration > 0, `video.duration = ${duration}`);
      assert.ok(Math.abs(duration - 6) < 0.5, `a 6 s clip, got ${duration}`);
      await page.waitForFunction(() => Number(document.querySelector('[data-testid="duration-ms"]')?.textContent) > 0);
      const seeked = await seekVideo(page, 3);
      assert.ok(Math.abs(seeked.currentTime - 3) < 0.2, `currentTime after seeking to 3: ${seeked.currentTime}`);
      assert.ok(seeked.seekableEnd > 3, `video.seekable.end(0) = ${seeked.seekableEnd}`);
      await page.waitForFunction(() => Math.abs(Number(document.querySelector('[data-testid="current-ms"]')?.textContent) - 3000) < 200);

      // Streams and utterances as stored.
      assert.match(await page.getByTestId('stream-list').textContent(), /states/);
      const rows = page.getByTestId('utterance-row');
      assert.equal(await rows.count(), TRANSCRIPT.length);
      assert.deepEqual(await page.getByTestId('utterance-text').allTextContents(), TRANSCRIPT.map((u) => u.text));

      // Clicking a row seeks to its start; → steps one second.
      const target = rows.filter({ hasText: 'fold the left sleeve' });
      const utteranceId = await target.getAttribute('data-utterance-id');
      await target.getByTestId('utterance-text').click();
      await page.waitForFunction(() => Math.abs(document.querySelector('[data-testid="video"]').currentTime - 1.5) < 0.2);
      await page.locator('h1').click();
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => Math.abs(document.querySelector('[data-testid="video"]').currentTime - 2.5) < 0.2);

      // Edit the text inline and save.
      const row = page.locator(`[data-testid="utterance-row"][data-utterance-id="${utteranceId}"]`);
      await row.getByTestId('edit-utterance').click();
      await row.getByLabel('Text').fill('fold the left sleeve to the middle');
      await row.getByTestId('save-utterance').click();
      await row.getByTestId('utterance-text').filter({ hasText: 'fold the left sleeve to the middle' }).waitFor();

      // Reload: the edit is on the server.
      await page.reload();
      await page.getByTestId('utterance-list').waitFor();
      assert.equal(
        await page.locator(`[data-utterance-id="${utteranceId}"] [data-testid="utterance-text"]`).textContent(),
        'fold the left sleeve to the middle',
      );
      const stored = await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demoId)}/utterances`);
      assert.equal(stored.items.find((u) => u.id === utteranceId)?.text, 'fold the left sleeve to the middle');
      await page.close();
    }));

  test('two tabs saving the same utterance: the second gets a conflict, nothing is overwritten', { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const project = await apiJson(server, 'POST', '/api/v1/projects', { name: `Conflicts ${Date.now()}`, description: '' });
      const demo = await apiJson(server, 'POST', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations`, { name: 'two tabs', teacher: 'ann' });
      const utterancesPath = `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`;
      const original = await apiJson(server, 'POST', utterancesPath, { start_ms: 0, end_ms: 1000, text: 'the original text' });
      const url = `${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`;
      const rowOf = (page) => page.locator(`[data-testid="utterance-row"][data-utterance-id="${original.id}"]`);

      const first = await browser.ctx.newPage();
      const second = await browser.ctx.newPage();
      for (const page of [first, second]) {
        await page.goto(url);
        await rowOf(page).getByTestId('edit-utterance').click();
      }

      await rowOf(first).getByLabel('Text').fill('text from the first tab');
      await rowOf(first).getByTestId('save-utterance').click();
      await rowOf(first).getByTestId('utterance-text').filter({ hasText: 'text from the first tab' }).waitFor();

      await rowOf(second).getByLabel('Text').fill('text from the second tab');
      await rowOf(second).getByTestId('save-utterance').click();
      const conflict = rowOf(second).getByTestId('conflict-message');
      await conflict.waitFor();
      assert.match(await conflict.textContent(), /changed elsewhere/);
      assert.equal(await rowOf(second).getByTestId('server-version-text').textContent(), 'text from the first tab');
      assert.equal(await rowOf(second).getByLabel('Text').inputValue(), 'text from the second tab', 'the user keeps their text');

      let stored = await apiJson(server, 'GET', utterancesPath);
      assert.equal(stored.items.find((u) => u.id === original.id)?.text, 'text from the first tab');

      // After a reload the second tab edits the current revision and wins.
      await second.reload();
      await rowOf(second).getByTestId('edit-utterance').click();
      await rowOf(second).getByLabel('Text').fill('text from the second tab');
      await rowOf(second).getByTestId('save-utterance').click();
      await rowOf(second).getByTestId('utterance-text').filter({ hasText: 'text from the second tab' }).waitFor();
      stored = await apiJson(server, 'GET', utterancesPath);
      const now = stored.items.find((u) => u.id === original.id);
      assert.equal(now?.text, 'text from the second tab');
      assert.ok(now.revision >= original.revision + 2, `two saves, revision ${original.revision} → ${now.revision}`);
      await first.close();
      await second.close();
    }));
});
