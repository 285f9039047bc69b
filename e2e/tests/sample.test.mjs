// The samples of a first start: the server loads its sample projects into an empty data directory (once per binary, for every file; see lib/server.mjs) and the UI lists them.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

test('the project list shows the sample project', { timeout: 60_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    assert.ok(sample, `no project named like "Sample" in ${JSON.stringify(projects.items.map((p) => p.name))}`);

    const page = await browser.ctx.newPage();
    await page.goto(`${server.baseUrl}/`);
    const item = page.getByTestId('project-item').filter({ hasText: /Sample/ });
    await item.waitFor();
    assert.match(await item.getByRole('link').textContent(), /Sample/);
    assert.match(await item.getByTestId('project-demonstration-count').textContent(), new RegExp(`^${sample.demonstration_count} demonstration`));

    // The server answers index.html for a UI path (browser history routing).
    await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(sample.id)}`);
    await page.getByTestId('project-title').filter({ hasText: sample.name }).waitFor();
    await page.close();
  }));
