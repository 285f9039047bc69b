// A demonstration in meshcat's 3D view, in step with the page's time: its
// joints stream poses the flag robot; and what a meshcat-python client draws
// while the robot page records becomes a demonstration that replays it.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { runMeshcatClient, useMeshcatStudio } from '../lib/meshcat.mjs';

const studio = useMeshcatStudio();

/** The replay's frame, once meshcat's viewer there has loaded the replay's animation. */
async function replayFrame(page) {
  await page.getByTestId('replay-frame').waitFor();
  const handle = await page.locator('[data-testid="replay-frame"]').elementHandle();
  const content = await handle.contentFrame();
  await content.waitForFunction(() => typeof window.replayMs === 'number', null, { timeout: 30_000 });
  return content;
}

/** The node's matrix column `column` (0: where its x axis points; 3: where it is). */
function column(frame, segments, column) {
  return frame.evaluate(
    ([p, c]) => {
      const o = window.viewer.scene_tree.find(p).object;
      o.updateMatrix();
      return Array.from(o.matrix.elements.slice(4 * c, 4 * c + 3));
    },
    [segments, column],
  );
}

async function seekTo(page, frame, ms) {
  await page.getByTestId('replay-time').fill(String(ms));
  await frame.waitForFunction((t) => window.replayMs === t, ms, { timeout: 10_000 });
}

test("a demonstration's joints stream poses the robot in meshcat's view at the page's time", { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'joints replay' });
    const demo = await apiJson(server, 'POST', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations`, { name: 'red up true' });
    const t = [0, 250, 500, 750, 1000];
    await apiJson(server, 'PUT', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/streams/joints`, {
      t_ms: t,
      values: t.map((_, k) => [-0.8 + (1.6 * k) / 4, -0.8]),
    });
    const page = await browser.ctx.newPage();
    try {
      await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
      const frame = await replayFrame(page);
      // At 0 s the left arm is DOWN: its x axis points below level.
      const down = await column(frame, ['meshcat', 'robot', 'left_arm'], 0);
      assert.ok(down[2] < -0.8, `the left arm starts down: ${JSON.stringify(down)}`);
      assert.equal(await page.getByTestId('replay-left').textContent(), '-0.80');
      // At the end it is UP, and the right arm stayed down.
      await seekTo(page, frame, 1000);
      const up = await column(frame, ['meshcat', 'robot', 'left_arm'], 0);
      assert.ok(up[2] > 0.8, `the left arm ends up: ${JSON.stringify(up)}`);
      const right = await column(frame, ['meshcat', 'robot', 'right_arm'], 0);
      assert.ok(right[2] < -0.8, `the right arm stays down: ${JSON.stringify(right)}`);
      assert.equal(await page.getByTestId('replay-left').textContent(), '0.80');
      // Halfway, level; the shoulder stays where it is.
      await seekTo(page, frame, 500);
      const level = await column(frame, ['meshcat', 'robot', 'left_arm'], 0);
      assert.ok(Math.abs(level[2]) < 0.05, `level at 0.5 s: ${JSON.stringify(level)}`);
      const shoulder = await column(frame, ['meshcat', 'robot', 'left_arm'], 3);
      assert.deepEqual(
        shoulder.map((v) => Math.round(v * 100) / 100),
        [0, 0.24, 0.6],
      );
    } finally {
      await page.close();
    }
  }),
);

test("a meshcat-python client's motion, recorded from the robot page, replays on its demonstration's page", { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'meshcat recording' });
    const page = await browser.ctx.newPage();
    try {
      await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(project.id)}/robot`);
      await page.getByTestId('recording-start').click();
      await page.getByTestId('recording-status').getByText(/Recording into meshcat recording/).waitFor();
      // The client draws a box, then lifts it from z 0 to z 1 in ten steps of 50 ms.
      const stdout = await runMeshcatClient(
        [
          'import sys, time',
          'import meshcat, meshcat.geometry as g, meshcat.transformations as tf',
          'vis = meshcat.Visualizer(zmq_url=sys.argv[1])',
          'vis["box"].set_object(g.Box([0.2, 0.2, 0.2]), g.MeshLambertMaterial(color=0x22aa66))',
          'for k in range(11):',
          '    vis["box"].set_transform(tf.translation_matrix([0.3, 0.0, k / 10]))',
          '    time.sleep(0.05)',
          'print("sent")',
        ],
        studio.zmqUrl,
      );
      assert.match(stdout, /sent/);
      await page.getByTestId('recording-status').getByText(/11 transforms/).waitFor({ timeout: 10_000 });
      await page.getByTestId('recording-stop').click();
      const stored = page.getByTestId('recording-stored');
      await stored.getByText(/1 moving part as stream meshcat/).waitFor();
      await stored.getByRole('link').click();

      const frame = await replayFrame(page);
      await frame.waitForFunction(() => window.viewer.scene_tree.find(['meshcat', 'box']).object.children.some((o) => o.type === 'Mesh'), null, {
        timeout: 10_000,
      });
      assert.match(await page.getByTestId('replay-readout').textContent(), /1 moving part/);
      const at = async () => (await column(frame, ['meshcat', 'box'], 3)).map((v) => Math.round(v * 100) / 100);
      await seekTo(page, frame, 0);
      assert.deepEqual(await at(), [0.3, 0, 0]);
      const end = Number(await page.getByTestId('replay-time').getAttribute('max'));
      // CI once read the box still at z 0 here after the seek had been applied
      // (a late rebinding of the animation, we think; not reproduced locally).
      // Seek again a few times before failing, and say when it took more than one.
      let pose = [];
      let tries = 0;
      for (; tries < 8; tries += 1) {
        await seekTo(page, frame, tries % 2 === 0 ? end : 0);
        if (tries % 2 === 1) continue;
        pose = await at();
        if (pose[2] === 1) break;
        await page.waitForTimeout(250);
      }
      if (tries > 0) console.log(`replay: the end pose took ${tries + 1} seeks`);
      assert.deepEqual(pose, [0.3, 0, 1]);
    } finally {
      await page.close();
    }
  }),
);
