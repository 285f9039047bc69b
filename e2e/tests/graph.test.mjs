// The learned And-Or graph in the inspector, at a laptop's and a tablet's
// size: it opens folded below depth 2 (at most 60 nodes drawn), Fit never
// draws labels smaller than 10 px, and the zoom buttons and keys step by a
// quarter; the same on the compare page, and for generated grammars of
// about 10, 50, 200 and 1,000 nodes.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function learn(server, projectId, config) {
  const job = await apiJson(server, 'POST', '/api/v1/jobs', { kind: 'learn-aog', project_id: projectId, config });
  for (let i = 0; i < 360; i++) {
    const j = await apiJson(server, 'GET', `/api/v1/jobs/${job.id}`);
    if (j.status === 'succeeded') return j.model_id;
    assert.ok(!['failed', 'cancelled'].includes(j.status), `learn-aog ${j.status}: ${j.error}`);
    await sleep(500);
  }
  throw new Error('learn-aog did not finish');
}

const studio = useStudio({
  setUp: async (s) => {
    const projects = await apiJson(s.server, 'GET', '/api/v1/projects');
    const cloth = projects.items.find((p) => /T-shirt/i.test(p.name));
    s.modelId = await learn(s.server, cloth.id, {});
    s.otherId = await learn(s.server, cloth.id, { lambda: 0 });
  },
});

/**
 * An action grammar drawn with exactly 3k nodes: nonterminal N_i chooses
 * between its children in a binary tree followed by t_i (an And-node) and
 * t_i alone; a leaf chooses between t_i and s_i.
 */
function generatedGrammar(k) {
  const lines = [];
  for (let i = 0; i < k; i++) {
    const children = [2 * i + 1, 2 * i + 2].filter((c) => c < k).map((c) => `N${String(c)}`);
    lines.push(
      children.length
        ? `N${String(i)} -> ${children.join(' ')} t${String(i)} [0.7] | t${String(i)} [0.3]`
        : `N${String(i)} -> t${String(i)} [0.7] | s${String(i)} [0.3]`,
    );
  }
  return `${lines.join('\n')}\n`;
}

const scale = (page) =>
  page.getByTestId('aog-graph').evaluate((el) => ({ zoom: Number(el.dataset.zoom), labelPx: Number(el.dataset.labelPx), nodes: Number(el.dataset.nodes) }));

for (const size of [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
]) {
  test(`at ${String(size.width)}×${String(size.height)} the graph opens readable and folded`, { timeout: 300_000 }, () =>
    studio.run(async ({ server, browser, modelId }) => {
      const model = await apiJson(server, 'GET', `/api/v1/models/${encodeURIComponent(modelId)}`);
      const total = model.nodes.length;
      const page = await browser.ctx.newPage();
      await page.setViewportSize(size);
      try {
        await page.goto(`${server.baseUrl}/models/${encodeURIComponent(modelId)}`);
        await page.waitForFunction(() => document.querySelector('[data-testid="aog-graph"]')?.dataset.labelPx);
        const first = await scale(page);
        assert.ok(first.nodes <= 60, `${String(first.nodes)} nodes drawn at first`);
        if (total > 25) assert.ok(first.nodes < total, `folded: ${String(first.nodes)} of ${String(total)} drawn`);
        assert.ok(first.labelPx >= 10, `labels at ${String(first.labelPx)} px`);

        // Zoom by a button and by the keys, a quarter each step.
        await page.getByTestId('zoom-in').click();
        const zoomed = await scale(page);
        assert.ok(Math.abs(zoomed.zoom / first.zoom - 1.25) < 0.01, `zoom ${String(first.zoom)} → ${String(zoomed.zoom)}`);
        await page.locator('h1').click();
        await page.keyboard.press('-');
        await page.keyboard.press('-');
        const out = await scale(page);
        assert.ok(Math.abs(out.zoom / zoomed.zoom - 0.64) < 0.01, `zoom ${String(zoomed.zoom)} → ${String(out.zoom)}`);

        // The whole graph, fitted: still readable.
        await page.getByTestId('expand-all').click();
        await page.waitForFunction((n) => Number(document.querySelector('[data-testid="aog-graph"]').dataset.nodes) === n, total);
        await page.keyboard.press('f');
        const whole = await scale(page);
        assert.ok(whole.labelPx >= 10, `labels at ${String(whole.labelPx)} px with every node drawn`);
      } finally {
        await page.close();
      }
    }),
  );
}

for (const size of [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
]) {
  test(`at ${String(size.width)}×${String(size.height)} both sides of the compare page open folded, readable and zoomable`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser, modelId, otherId }) => {
      const page = await browser.ctx.newPage();
      await page.setViewportSize(size);
      try {
        await page.goto(`${server.baseUrl}/models/${encodeURIComponent(otherId)}/compare/${encodeURIComponent(modelId)}`);
        for (const side of ['aog-graph-before', 'aog-graph-after']) {
          await page.waitForFunction((id) => document.querySelector(`[data-testid="${id}"]`)?.dataset.labelPx, side);
          const at = (id) =>
            page.getByTestId(id).evaluate((el) => ({ zoom: Number(el.dataset.zoom), labelPx: Number(el.dataset.labelPx), nodes: Number(el.dataset.nodes) }));
          const first = await at(side);
          assert.ok(first.nodes <= 60, `${side}: ${String(first.nodes)} nodes drawn at first`);
          assert.ok(first.labelPx >= 10, `${side}: labels at ${String(first.labelPx)} px`);
          await page.getByTestId(`${side}-zoom-in`).click();
          const zoomed = await at(side);
          assert.ok(Math.abs(zoomed.zoom / first.zoom - 1.25) < 0.01, `${side}: zoom ${String(first.zoom)} → ${String(zoomed.zoom)}`);
          await page.getByTestId(`${side}-fit`).click();
          assert.ok((await at(side)).labelPx >= 10);
        }
      } finally {
        await page.close();
      }
    }),
  );
}

// Generated grammars: 3k nodes each (12, 51, 201 and 1,002).
for (const k of [4, 17, 67, 334]) {
  test(`a generated graph of ${String(3 * k)} nodes opens with at most 60 drawn, every label ≥ 10 px, at both sizes`, { timeout: 180_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const project = await apiJson(server, 'POST', '/api/v1/projects', { name: `graph of ${String(3 * k)} nodes` });
      const model = await apiJson(server, 'POST', `/api/v1/projects/${encodeURIComponent(project.id)}/grammars`, { text: generatedGrammar(k) });
      const view = await apiJson(server, 'GET', `/api/v1/models/${encodeURIComponent(model.id)}`);
      assert.equal(view.nodes.length, 3 * k);
      const page = await browser.ctx.newPage();
      try {
        for (const size of [
          { width: 1280, height: 720 },
          { width: 768, height: 1024 },
        ]) {
          await page.setViewportSize(size);
          await page.goto(`${server.baseUrl}/models/${encodeURIComponent(model.id)}`);
          await page.waitForFunction(() => document.querySelector('[data-testid="aog-graph"]')?.dataset.labelPx);
          const first = await scale(page);
          const at = `${String(3 * k)} nodes at ${String(size.width)}×${String(size.height)}`;
          assert.ok(first.nodes <= 60, `${at}: ${String(first.nodes)} drawn at first`);
          if (3 * k <= 25) assert.equal(first.nodes, 3 * k, `${at}: a small graph opens whole`);
          assert.ok(first.labelPx >= 10, `${at}: labels at ${String(first.labelPx)} px`);
        }
      } finally {
        await page.close();
      }
    }),
  );
}
