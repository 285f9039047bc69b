// The teaching loop in the browser on the sample project: learn a model from
// the UI and watch its progress bar finish; open the inspector, click a node
// and jump to an occurrence; parse a held-out demonstration (one made after
// the model); correct it in the dialogue with a relabel and a merge; reload
// and find the corrections as labels with their provenance; undo one. And
// at a tablet's size, the dialogue's questions and merges.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

/** A held-out demonstration: the first one's states, slightly moved, made after the model. */
async function heldOut(server, pid, name) {
  const demos = await apiJson(server, 'GET', `/api/v1/projects/${pid}/demonstrations`);
  const source = demos.items.find((d) => d.streams.some((s) => s.name === 'states'));
  const states = await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(source.id)}/streams/states`);
  const held = await apiJson(server, 'POST', `/api/v1/projects/${pid}/demonstrations`, { name, teacher: 'e2e' });
  const hid = encodeURIComponent(held.id);
  const moved = { ...states, values: states.values.map((row, i) => row.map((v) => v * (i % 2 === 0 ? 1.001 : 0.999))) };
  delete moved.name;
  await apiJson(server, 'PUT', `/api/v1/demonstrations/${hid}/streams/states`, moved);
  return hid;
}

/** Parses the demonstration with the model from its page, at primitive steps, and waits for the tree. */
async function parseInBrowser(page, server, hid, modelId) {
  await page.goto(`${server.baseUrl}/demonstrations/${hid}`);
  await page.getByTestId('parse-panel').waitFor();
  await page.getByTestId('parse-model').selectOption(modelId);
  await page.getByTestId('parse-granularity').selectOption('primitive');
  await page.getByTestId('parse-start').click();
  await page.getByTestId('parse-node').first().waitFor({ timeout: 60_000 });
}

/** The open dialogue's question is about a step of its list, never the whole demonstration. */
async function assertAsksAboutAStep(server, hid) {
  const [open] = (await apiJson(server, 'GET', `/api/v1/dialogues?demonstration_id=${hid}`)).items;
  if (!open.question) return;
  const span = JSON.stringify(open.question.state_span);
  assert.notEqual(span, JSON.stringify([0, open.parse.states.length - 1]), 'a question about the root span');
  assert.ok(open.steps.some((st) => JSON.stringify(st.state_span) === span), `the question's span ${span} is not a step in the list`);
}

test('learn, inspect, parse, correct in a dialogue, reload, undo', { timeout: 240_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    const pid = encodeURIComponent(sample.id);
    const page = await browser.ctx.newPage();

    // Learn from the UI.
    await page.goto(`${server.baseUrl}/projects/${pid}`);
    await page.getByTestId('models-link').click();
    await page.getByTestId('learn-submit').click();
    await page.getByTestId('job-progress').waitFor();
    await page.locator('[data-testid="job-status"][data-status="succeeded"]').waitFor({ timeout: 120_000 });
    const progress = await page.getByTestId('job-progress').getAttribute('value');
    assert.equal(Number(progress), 1, `the bar ends full, not at ${progress}`);
    await page.getByTestId('model-item').first().waitFor();
    const models = await apiJson(server, 'GET', `/api/v1/models?project_id=${pid}`);
    assert.equal(models.items.length, 1);
    const model = models.items[0];

    // The inspector: click a node with occurrences, jump to one.
    await page.getByTestId('model-link').first().click();
    await page.getByTestId('aog-graph').waitFor();
    const view = await apiJson(server, 'GET', `/api/v1/models/${encodeURIComponent(model.id)}`);
    const occurrence = view.occurrences.find((o) => view.nodes.some((n) => n.id === o.node && n.kind === 'terminal'));
    assert.ok(occurrence, 'the model knows where its terminals occur');
    await page.locator(`[data-testid="node-list-item"][data-node-id="${occurrence.node}"]`).click();
    const panel = page.getByTestId('node-panel');
    await panel.waitFor();
    assert.equal(await panel.getAttribute('data-node-id'), String(occurrence.node));
    await panel.getByTestId('occurrence-link').first().click();
    await page.waitForURL(/\/demonstrations\/.+\?start_ms=\d+/);
    await page.getByTestId('timeline-span').waitFor();

    // A held-out demonstration, parsed (a job) in the browser.
    const hid = await heldOut(server, pid, 'held-out fold');
    await parseInBrowser(page, server, hid, model.id);
    assert.ok((await page.getByTestId('parse-node').count()) >= 2);
    const parses = await apiJson(server, 'GET', `/api/v1/parses?demonstration_id=${hid}`);
    assert.equal(parses.items.length, 1);
    assert.equal(parses.items[0].model_id, model.id);

    // The dialogue: a relabel, then a merge.
    await page.getByTestId('dialogue-start').click();
    await page.locator('[data-testid="turn"][data-speaker="studio"]').first().waitFor();
    const firstTurn = await page.locator('[data-testid="turn"][data-speaker="studio"]').first().textContent();
    assert.match(firstTurn, /you/i);
    const steps = await page.getByTestId('step').count();
    assert.ok(steps >= 3, `${steps} steps`);
    const input = page.getByTestId('dialogue-input');
    await input.fill('no, that was fold the left sleeve');
    await input.press('Enter');
    await page.locator('[data-testid="edit"]').first().waitFor();
    assert.match(await page.locator('[data-testid="edit"]').first().textContent(), /relabel/i);
    await input.fill('steps 1 and 2 were one step');
    await input.press('Enter');
    await page.waitForFunction(
      (n) => document.querySelectorAll('[data-testid="step"]').length === n - 1,
      steps,
      { timeout: 20_000 },
    );
    // The merged step keeps a label (not "?"), and no question is ever about the whole demonstration.
    const merged = await page.getByTestId('step').first().locator('button').textContent();
    assert.doesNotMatch(merged, /^1\. \?$/, merged);
    await assertAsksAboutAStep(server, hid);
    const [open] = (await apiJson(server, 'GET', `/api/v1/dialogues?demonstration_id=${hid}`)).items;
    assert.ok(open.turns.length >= 5);

    // Reload: both corrections are labels with their provenance.
    await page.reload();
    const rows = page.locator('[data-testid="corrections"] [data-testid="correction"]');
    await rows.nth(1).waitFor();
    assert.equal(await rows.count(), 2);
    const texts = await rows.allTextContents();
    assert.ok(texts.every((t) => /from dialogue, turn \d+/.test(t)), texts.join(' | '));
    assert.ok(texts.some((t) => /left sleeve/i.test(t)), texts.join(' | '));
    const labels = await apiJson(server, 'GET', `/api/v1/demonstrations/${hid}/labels`);
    assert.equal(labels.items.filter((l) => l.source.startsWith('dialogue:')).length, 2);
    const history = await apiJson(server, 'GET', `/api/v1/demonstrations/${hid}/events`);
    assert.ok(history.items.some((e) => e.entity === 'label' && e.action === 'create'));

    // Undo one: the merge goes, the relabel stays.
    await page.getByTestId('corrections-undo').click();
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="corrections"] [data-testid="correction"]').length === 1);
    const left = await apiJson(server, 'GET', `/api/v1/demonstrations/${hid}/labels`);
    const kept = left.items.filter((l) => l.source.startsWith('dialogue:'));
    assert.deepEqual(kept.map((l) => l.tier), ['action']);
    await page.close();
  }),
);

test('at 768×1024 the dialogue asks about a step of its list and a merge keeps a label', { timeout: 240_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const pid = encodeURIComponent(projects.items.find((p) => /Sample/.test(p.name)).id);
    const job = await apiJson(server, 'POST', '/api/v1/jobs', { kind: 'learn-aog', project_id: decodeURIComponent(pid) });
    const learned = await waitForJob(server, job.id);
    const hid = await heldOut(server, pid, 'held-out fold on a tablet');
    const page = await browser.ctx.newPage();
    await page.setViewportSize({ width: 768, height: 1024 });
    try {
      await parseInBrowser(page, server, hid, learned.model_id);
      await page.getByTestId('dialogue-start').click();
      const question = page.locator('[data-testid="turn"][data-speaker="studio"]').first();
      await question.waitFor();
      await assertAsksAboutAStep(server, hid);
      const steps = await page.getByTestId('step').count();
      const input = page.getByTestId('dialogue-input');
      await input.scrollIntoViewIfNeeded();
      const box = await input.boundingBox();
      assert.ok(box && box.x >= 0 && box.x + box.width <= 768, `the answer box is on screen: ${JSON.stringify(box)}`);
      await input.fill('steps 1 and 2 were one step');
      await input.press('Enter');
      await page.waitForFunction((n) => document.querySelectorAll('[data-testid="step"]').length === n - 1, steps, { timeout: 20_000 });
      const merged = await page.getByTestId('step').first().locator('button').textContent();
      assert.doesNotMatch(merged, /^1\. \?$/, merged);
      await assertAsksAboutAStep(server, hid);
    } finally {
      await page.close();
    }
  }),
);

async function waitForJob(server, id) {
  for (let i = 0; i < 360; i++) {
    const j = await apiJson(server, 'GET', `/api/v1/jobs/${id}`);
    if (j.status === 'succeeded') return j;
    assert.ok(!['failed', 'cancelled'].includes(j.status), `job ${j.status}: ${j.error}`);
    await new Promise((r) => setTimeout(r, 500));
  }
  throw new Error(`job ${id} did not finish`);
}
