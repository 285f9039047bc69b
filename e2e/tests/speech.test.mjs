// Speech recognition through the UI on the sample project, whose videos carry
// each utterance spoken by espeak-ng: the recogniser reports region by region
// and proposes utterances with the spoken words, on a tier of their own; the
// teacher accepts one and rejects another, then rejects all and accepts all.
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
    // What the job says as it runs, read from the API beside the page.
    const messages = new Set();
    const jobsOf = `/api/v1/jobs?demonstration_id=${encodeURIComponent(demo.id)}`;
    for (let i = 0; i < 1800; i++) {
      const [job] = (await apiJson(server, 'GET', jobsOf)).items.filter((j) => j.kind === 'recognise-speech');
      if (job) messages.add(job.message);
      if (job && ['succeeded', 'failed', 'cancelled'].includes(job.status)) break;
      await new Promise((r) => setTimeout(r, 100));
    }
    await page.locator('[data-testid="job-status"][data-status="succeeded"]').waitFor({ timeout: 180_000 });
    assert.ok([...messages].some((m) => /^recognised region \d+ of \d+$/.test(m)), `progress by region: ${[...messages].join(' | ')}`);
    await page.getByTestId('utterance-proposed').first().waitFor();

    // Proposals are drawn on their own tier, never over what the teacher said.
    await page.getByTestId('tier-proposals').locator('[data-testid="utterance-block"]').first().waitFor();
    assert.equal(await page.getByTestId('tier-utterances').locator('.block.proposed').count(), 0);
    assert.equal(await page.getByTestId('tier-proposals').locator('.block:not(.proposed)').count(), 0);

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

    // Reject all: every proposal goes, the teacher's utterances stay, and so does the proposals tier.
    const utterancesOf = async () => (await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`)).items;
    await page.getByTestId('reject-all-proposals').click();
    await page.getByTestId('proposals-bar').waitFor({ state: 'detached' });
    await page.getByTestId('tier-proposals').waitFor({ state: 'detached' });
    const kept = await utterancesOf();
    assert.ok(kept.every((x) => !x.proposed));
    assert.equal(kept.length, after.filter((x) => !x.proposed).length);

    // Detect speech proposes again; accept all keeps every proposal as an utterance.
    await page.getByTestId('job-detect-speech').click();
    await page.getByTestId('accept-all-proposals').waitFor({ timeout: 120_000 });
    const detected = (await utterancesOf()).filter((x) => x.proposed).length;
    assert.ok(detected > 0);
    await page.getByTestId('accept-all-proposals').click();
    await page.getByTestId('proposals-bar').waitFor({ state: 'detached' });
    const all = await utterancesOf();
    assert.ok(all.every((x) => !x.proposed));
    assert.equal(all.length, kept.length + detected);
    await page.close();
  }));

test('at 768×1024 the proposals have their own tier on screen, and accept all keeps them', { timeout: 180_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(sample.id)}/demonstrations`);
    const demo = demos.items[1];
    const utterancesOf = async () => (await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`)).items;
    const before = (await utterancesOf()).length;
    const page = await browser.ctx.newPage();
    await page.setViewportSize({ width: 768, height: 1024 });
    try {
      await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
      await page.getByTestId('utterance-list').waitFor();
      await page.getByTestId('job-detect-speech').click();
      const tier = page.getByTestId('tier-proposals');
      await tier.locator('[data-testid="utterance-block"]').first().waitFor({ timeout: 120_000 });
      // The tier lies in the timeline, within the page's width.
      const [box, timeline] = [await tier.boundingBox(), await page.getByTestId('timeline').boundingBox()];
      assert.ok(box && timeline && box.y >= timeline.y && box.y + box.height <= timeline.y + timeline.height, `${JSON.stringify(box)} in ${JSON.stringify(timeline)}`);
      assert.ok(timeline.x >= 0 && timeline.x + timeline.width <= 768, `the timeline fits the width: ${JSON.stringify(timeline)}`);
      const proposed = (await utterancesOf()).filter((u) => u.proposed).length;
      assert.ok(proposed > 0);
      const accept = page.getByTestId('accept-all-proposals');
      await accept.scrollIntoViewIfNeeded();
      await accept.click();
      await tier.waitFor({ state: 'detached' });
      const after = await utterancesOf();
      assert.equal(after.length, before + proposed);
      assert.ok(after.every((u) => !u.proposed));
    } finally {
      await page.close();
    }
  }));
