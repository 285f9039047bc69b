// The tactile-glove studio in the browser, on the glove sample: segment the
// demonstrations and learn a T-AOG as jobs, open the grammar in the AoG
// inspector, see a demonstration's pose and force heat maps and the 3D hand
// follow the cursor, correct an inferred label (and undo it), and import
// jAOG's OpenBottle grammar and corpus.
import assert from 'node:assert/strict';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const openbottle = path.join(here, '..', '..', 'datasets', 'fixtures', 'openbottle');

const studio = useStudio();

async function labelValue(labelId, demoId) {
  const labels = await apiJson(studio.server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demoId)}/labels?limit=500`);
  return labels.items.find((l) => l.id === labelId)?.value;
}

test('segment, learn a T-AOG, inspect it, correct a label, import jAOG', { timeout: 240_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const glove = projects.items.find((p) => /Glove/.test(p.name));
    assert.ok(glove, `no glove sample in ${JSON.stringify(projects.items.map((p) => p.name))}`);
    const pid = encodeURIComponent(glove.id);
    const page = await browser.ctx.newPage();

    // Segmentation, then the grammar, as jobs.
    await page.goto(`${server.baseUrl}/projects/${pid}`);
    await page.getByTestId('taog-link').click();
    await page.getByText('None yet').waitFor();
    await page.getByTestId('segment-glove').click();
    await page.locator('[data-testid="taog-job"][data-status="succeeded"]').waitFor({ timeout: 120_000 });
    const segmented = await page.getByTestId('taog-job-message').textContent();
    assert.match(segmented, /segments in 9 demonstrations; \d+\.\d % of frames match the primitive tier/, segmented);
    await page.getByTestId('learn-taog').click();
    await page.getByTestId('taog-job-message').filter({ hasText: 'A T-AOG of' }).waitFor({ timeout: 120_000 });
    const learned = await page.getByTestId('taog-job-message').textContent();
    assert.match(learned, /from 9 label strings; annealing relabelled \d+ of \d+ segments; frame accuracy/, learned);
    await page.getByTestId('taog-models').getByText('induced').waitFor();

    // The grammar in the inspector: an And-Or graph, and as PCFG text.
    await page.getByTestId('open-learned').click();
    await page.getByTestId('model-title').filter({ hasText: '(taog)' }).waitFor();
    await page.getByTestId('node-list-item').first().waitFor();
    const nodes = await page.getByTestId('node-list-item').allTextContents();
    assert.ok(nodes.some((n) => /\be\d\b/.test(n)), `terminals e0… among ${JSON.stringify(nodes.slice(0, 8))}`);
    await page.getByTestId('tab-pcfg').click();
    await page.getByText(/ -> .*'e\d'/).first().waitFor();

    // A demonstration: heat maps, the hand following the cursor, the tiers.
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${pid}/demonstrations?limit=50`);
    const demo = demos.items[0];
    await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
    await page.getByTestId('glove-view').waitFor();
    await page.getByTestId('glove-pose-heatmap').waitFor();
    await page.getByTestId('glove-force-heatmap').waitFor();
    for (const tier of ['events_taog', 'events', 'primitive']) {
      await page.getByTestId(`glove-tier-${tier}`).locator('[data-testid="glove-segment"]').first().waitFor();
    }
    const hand = page.getByTestId('glove-hand');
    await hand.locator('canvas').waitFor({ timeout: 30_000 });
    assert.equal(await hand.getAttribute('data-frame'), '0');
    const heat = page.getByTestId('glove-force-heatmap').locator('canvas').first();
    const box = await heat.boundingBox();
    await page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2);
    await page.waitForFunction(() => Number(document.querySelector('[data-testid="glove-hand"]')?.getAttribute('data-frame')) > 0);

    // Correct the first inferred event, then undo it.
    const segment = page.getByTestId('glove-tier-events').locator('[data-testid="glove-segment"]').first();
    const labelId = await segment.getAttribute('data-label-id');
    const before = await segment.getAttribute('data-value');
    const target = before === 'e4' ? 'e3' : 'e4';
    await segment.click();
    await page.getByLabel('Label of the selected segment').selectOption(target);
    await page.getByTestId('glove-status').filter({ hasText: `relabelled ${before} → ${target}` }).waitFor();
    assert.equal(await labelValue(labelId, demo.id), target);
    await page.getByTestId('glove-tier-events').focus();
    await page.keyboard.press('Control+z');
    await page.waitForFunction(
      ([id, value]) => document.querySelector(`[data-label-id="${id}"]`)?.getAttribute('data-value') === value,
      [labelId, before],
    );
    assert.equal(await labelValue(labelId, demo.id), before);

    // jAOG's OpenBottle files, imported and scored.
    await page.goto(`${server.baseUrl}/projects/${pid}/taog`);
    const form = page.getByTestId('jaog-import');
    await form.locator('input[name="grammar"]').setInputFiles(path.join(openbottle, 'grammar.txt'));
    await form.locator('input[name="corpus"]').setInputFiles(path.join(openbottle, 'sentences.txt'));
    await form.locator('input[name="names"]').setInputFiles(path.join(openbottle, 'annotation_mapping_iros2017.txt'));
    await form.getByRole('button', { name: 'Import' }).click();
    await page.getByTestId('jaog-imported').filter({ hasText: 'version 2' }).waitFor();
    const row = page.getByTestId('taog-models').locator('tr', { hasText: 'jaog' });
    await row.waitFor();
    const cells = await row.locator('td').allTextContents();
    assert.equal(cells[2], '65 of 65');
    assert.equal(cells[3], '-176.888');
    assert.equal(cells[4], '12 / 25');
  }),
);
