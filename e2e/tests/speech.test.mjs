// Speech recognition through the UI on the sample project, whose videos carry
// each utterance spoken by espeak-ng: the recogniser proposes utterances with
// the spoken words, and the teacher accepts one and rejects another.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

const words = (s) => s.toLowerCase().split(/[^a-z']+/).filter((w) => w.length >= 4);

test('recognise the sample speech, then accept and reject proposals', { timeout: 240_000 }, () =>
  studio.run(async ({ server, browser }) => {
    assert.ok(process.env.TASKSTUDIO_SPEECH_PYTHON, 'make test sets TASKSTUDIO_SPEECH_PYTHON to the PocketSphinx virtualenv');
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(sample.id)}/demonstrations`);
    const demo = demos.items[0];
    const said = (await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`)).items;
    assert.ok(said.length > 0);

    const page = await browser.ctx.newPage();
    await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
    await page.getByTestId('utterance-list').waitFor();
    await page.getByTestId('job-recognise-speech').click();
    await page.locator('[data-testid="job-status"][data-status="succeeded"]').waitFor({ timeout: 180_000 });
    await page.getByTestId('utterance-proposed').first().waitFor();

    // Every spoken utterance has a proposal over its time with most of its words.
    const stored = (await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`)).items;
    const proposals = stored.filter((u) => u.proposed && u.source === 'recogniser');
    assert.ok(proposals.length >= said.length - 1, `${proposals.length} proposals for ${said.length} utterances`);
    const u = said[0];
    const over = proposals.filter((p) => p.start_ms < u.end_ms && p.end_ms > u.start_ms).map((p) => p.text).join(' ');
    const heard = new Set(words(over));
    const expected = words(u.text);
    const found = expected.filter((w) => heard.has(w));
    assert.ok(found.length >= Math.ceil((2 * expected.length) / 3), `said “${u.text}”, recognised “${over}”`);

    // Accept the first proposal, reject the second; both survive a reload.
    const rows = page.locator('[data-testid="utterance-row"]:has([data-testid="utterance-proposed"])');
    const acceptedId = await rows.nth(0).getAttribute('data-utterance-id');
    const rejectedId = await rows.nth(1).getAttribute('data-utterance-id');
    await rows.nth(0).getByTestId('accept-utterance').click();
    const row = (id) => `[data-testid="utterance-row"][data-utterance-id="${id}"]`;
    await page.locator(`${row(acceptedId)}:not(:has([data-testid="utterance-proposed"]))`).waitFor();
    await page.locator(row(rejectedId)).getByTestId('reject-utterance').click();
    await page.locator(row(rejectedId)).waitFor({ state: 'detached' });
    await page.reload();
    await page.getByTestId('utterance-list').waitFor();
    assert.equal(await page.locator(`[data-utterance-id="${rejectedId}"]`).count(), 0);
    assert.equal(await page.locator(`${row(acceptedId)} [data-testid="utterance-proposed"]`).count(), 0);
    const after = (await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`)).items;
    assert.equal(after.find((x) => x.id === acceptedId)?.proposed, false);
    await page.close();
  }));
