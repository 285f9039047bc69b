// The demonstration page's layout at a laptop's, a desktop's, a tablet's and
// a phone's size: the timeline across the width and above the fold with the
// dialogue open beside the video, tier names in their own gutter, the video
// resizable, the drawer of panels folding away, nothing wider than a phone.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { videoDuration } from '../lib/harness.mjs';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

async function sampleDemonstration(server) {
  const projects = await apiJson(server, 'GET', '/api/v1/projects');
  const sample = projects.items.find((p) => /Sample/.test(p.name));
  const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(sample.id)}/demonstrations`);
  return demos.items.find((d) => d.video);
}

async function open(browser, server, demo, size) {
  const page = await browser.ctx.newPage();
  await page.setViewportSize(size);
  await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
  await page.getByTestId('timeline').waitFor();
  await videoDuration(page);
  await page.getByTestId('utterance-block').first().waitFor();
  return page;
}

const box = (page, selector) =>
  page.evaluate((s) => {
    const r = document.querySelector(s)?.getBoundingClientRect();
    return r ? { left: r.left, top: r.top, right: r.right, bottom: r.bottom, width: r.width, height: r.height } : null;
  }, selector);

for (const size of [
  { width: 1280, height: 720 },
  { width: 1440, height: 900 },
  { width: 768, height: 1024 },
]) {
  test(`at ${String(size.width)}×${String(size.height)} the timeline spans the page above the fold`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const demo = await sampleDemonstration(server);
      const page = await open(browser, server, demo, size);
      try {
        await page.getByTestId('dialogue-panel').waitFor();
        const timeline = await box(page, '[data-testid="timeline"]');
        const content = await box(page, '.demo-layout');
        assert.ok(timeline.top < size.height - 80, `the timeline starts at ${String(timeline.top)} px, below the fold`);
        assert.ok(timeline.width >= 0.9 * content.width, `the timeline is ${String(timeline.width)} of ${String(content.width)} px wide`);
        // The dialogue is open and on the page (beside the video on a wide screen, under the timeline on a tablet).
        const dialogue = await box(page, '[data-testid="dialogue-panel"]');
        assert.ok(dialogue.height > 0);
        if (size.width > 1000) {
          const drawer = await box(page, '[data-testid="demo-drawer"]');
          assert.ok(drawer.bottom <= timeline.top, 'the drawer ends above the timeline');
          assert.ok(dialogue.top < size.height, 'the dialogue is in view');
        }
        // Tier names have their own gutter: none covers what a tier draws at time 0.
        const gutter = await page.evaluate(() =>
          Math.max(...[...document.querySelectorAll('[data-testid="tracks"] .tier-name')].map((n) => n.getBoundingClientRect().right)),
        );
        const firstBlock = await page.evaluate(() =>
          Math.min(...[...document.querySelectorAll('[data-testid="utterance-block"]')].map((b) => b.getBoundingClientRect().left)),
        );
        assert.ok(firstBlock >= gutter - 0.5, `the first utterance (${String(firstBlock)}) starts right of the names (${String(gutter)})`);
        assert.equal(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), true, 'no sideways scroll');
      } finally {
        await page.close();
      }
    }),
  );
}

test('the video is resizable and the drawer folds away, remembered after a reload', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const demo = await sampleDemonstration(server);
    const page = await open(browser, server, demo, { width: 1280, height: 720 });
    try {
      const video = async () => (await box(page, '[data-testid="video"]')).height;
      const before = await video();
      await page.getByTestId('video-resizer').focus();
      await page.keyboard.press('ArrowUp');
      await page.keyboard.press('ArrowUp');
      assert.equal(Math.round(before - (await video())), 80, 'two steps up make it 80 px shorter');

      const stageBefore = (await box(page, '.demo-stage')).width;
      await page.getByTestId('drawer-toggle').click();
      assert.equal(await page.getByTestId('demo-drawer').isVisible(), false);
      assert.ok((await box(page, '.demo-stage')).width > stageBefore + 200, 'the video takes the drawer\'s width');
      await page.reload();
      await page.getByTestId('timeline').waitFor();
      assert.equal(await page.getByTestId('demo-drawer').isVisible(), false, 'still folded after a reload');
      assert.equal(Math.round(await video()), Math.round(before - 80), 'the height is kept too');
      await page.getByTestId('drawer-toggle').click();
      await page.getByTestId('dialogue-panel').waitFor();
    } finally {
      await page.close();
    }
  }),
);

test('on a phone the page fits its width and the teacher can play, review and reach the dialogue', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const demo = await sampleDemonstration(server);
    const page = await open(browser, server, demo, { width: 390, height: 844 });
    try {
      const widest = await page.evaluate(() => {
        let worst = { right: 0, what: '' };
        for (const el of document.querySelectorAll('.card, video, [data-testid="timeline"]')) {
          const r = el.getBoundingClientRect();
          if (r.right > worst.right) worst = { right: r.right, what: `${el.tagName}.${el.className}` };
        }
        return worst;
      });
      assert.ok(widest.right <= 390 + 0.5, `${widest.what} reaches ${String(widest.right)} px on a 390 px screen`);
      assert.equal(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), true, 'no sideways scroll');
      // The browser's own controls play and seek; the video fits the screen.
      assert.equal(await page.getByTestId('video').getAttribute('controls'), '');
      const video = await box(page, '[data-testid="video"]');
      assert.ok(video.left >= 0 && video.right <= 390.5);
      await page.getByTestId('dialogue-panel').scrollIntoViewIfNeeded();
      assert.ok(await page.getByTestId('dialogue-panel').isVisible());
    } finally {
      await page.close();
    }
  }),
);
