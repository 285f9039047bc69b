// The learned And-Or graph in the inspector, at a laptop's and a tablet's
// size: it opens folded below depth 2 (at most 60 nodes drawn), Fit never
// draws labels smaller than 10 px, and the zoom buttons and keys step by a
// quarter.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const studio = useStudio({
  setUp: async (s) => {
    const projects = await apiJson(s.server, 'GET', '/api/v1/projects');
    const cloth = projects.items.find((p) => /T-shirt/i.test(p.name));
    const job = await apiJson(s.server, 'POST', '/api/v1/jobs', { kind: 'learn-aog', project_id: cloth.id });
    for (let i = 0; i < 360; i++) {
      const j = await apiJson(s.server, 'GET', `/api/v1/jobs/${job.id}`);
      if (j.status === 'succeeded') {
        s.modelId = j.model_id;
        return;
      }
      assert.ok(!['failed', 'cancelled'].includes(j.status), `learn-aog ${j.status}: ${j.error}`);
      await sleep(500);
    }
    throw new Error('learn-aog did not finish');
  },
});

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
