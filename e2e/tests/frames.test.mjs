// Verb frames in the UI: the sample's utterances show their frames, and the
// project's frame grammar is edited with live errors and tried on a sentence
// (one without its verb and with a word no filler is not parsed).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

test('frames on utterances, and the grammar editor', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(sample.id)}/demonstrations`);
    const page = await browser.ctx.newPage();
    await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demos.items[0].id)}`);
    await page.getByTestId('utterance-frame').first().waitFor();
    assert.match(await page.getByTestId('utterance-frame').first().textContent(), /^FOLD \[/);

    await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(sample.id)}`);
    const check = page.getByTestId('grammar-check');
    await check.filter({ hasText: 'Parses' }).waitFor();
    await page.getByTestId('grammar-sentence').fill('okay now fold the left sleeve over to the middle');
    await page.getByTestId('grammar-tried').filter({ hasText: 'FOLD [PART: left sleeve] [POSITION: middle]' }).waitFor();
    // Without its verb, a frame skips only fillers: "pick" is none.
    await page.getByTestId('grammar-sentence').fill('pick up the shirt');
    await page.getByTestId('grammar-tried').filter({ hasText: 'not parsed' }).waitFor();
    const text = await page.getByTestId('grammar-text').inputValue();
    await page.getByTestId('grammar-text').fill(`${text}\n[Broken]\n  (unclosed\n`);
    await check.filter({ hasText: /^Line \d+, column \d+/ }).waitFor();
    assert.equal(await page.getByTestId('grammar-save').isDisabled(), true);
    await page.close();
  }));
