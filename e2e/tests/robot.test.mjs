// The robot page of the logic-words LSTM: a model trained from the page (a
// train-rnn job), then an instruction typed in moves the arms toward the
// answer, in the joint values shown and in meshcat's 3D scene; an unknown
// word is refused with its name; and a meshcat-python client
// (`meshcat.Visualizer(zmq_url=…)`) draws into the page's scene.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { runMeshcatClient, useMeshcatStudio } from '../lib/meshcat.mjs';

const studio = useMeshcatStudio();

/** The scene's frame, once meshcat's viewer there has its WebSocket open. */
async function sceneFrame(page) {
  const frame = page.frameLocator('[data-testid="meshcat-frame"]');
  await frame.locator('#meshcat-pane canvas').first().waitFor({ timeout: 30_000 });
  const handle = await page.locator('[data-testid="meshcat-frame"]').elementHandle();
  const content = await handle.contentFrame();
  await content.waitForFunction(() => window.viewer?.connection?.readyState === 1, null, { timeout: 30_000 });
  return content;
}

/** Where the scene's node at `segments` points its x axis, and where it is, in its parent's frame (meshcat's, z up). */
function node(frame, segments) {
  return frame.evaluate((p) => {
    const object = window.viewer.scene_tree.find(p).object;
    object.updateMatrix();
    const e = object.matrix.elements;
    const meshes = [];
    object.traverse((o) => {
      if (o.type === 'Mesh') meshes.push(o);
    });
    return { meshes: meshes.length, x: [e[0], e[1], e[2]], at: [e[12], e[13], e[14]] };
  }, segments);
}

for (const size of [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
]) {
  test(`at ${String(size.width)}×${String(size.height)} a trained robot raises the arm the instruction names, and refuses an unknown word`, { timeout: 300_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const project = await apiJson(server, 'POST', '/api/v1/projects', { name: `robot at ${String(size.width)}` });
      const page = await browser.ctx.newPage();
      await page.setViewportSize(size);
      try {
        await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(project.id)}`);
        await page.getByTestId('robot-link').click();
        await page.getByTestId('robot-model').getByText('No model yet').waitFor();
        await page.getByTestId('robot-train').click();
        await page.locator('[data-testid="job-status"][data-status="succeeded"]').waitFor({ timeout: 240_000 });
        await page.getByTestId('robot-model').getByText(/Version 1/).waitFor();
        const frame = await sceneFrame(page);

        // Red is in the left hand: "red up true" raises the left arm (UP 0.8) and leaves the right DOWN.
        await page.getByTestId('robot-flags').selectOption('red-blue');
        await page.getByTestId('robot-instruction').fill('red up true');
        const before = Number(await page.getByTestId('joint-left').textContent());
        await page.getByTestId('robot-run').click();
        await page.getByTestId('joint-traces').waitFor();
        await page.waitForFunction(() => Number(document.querySelector('[data-testid="joint-left"]').textContent) > 0.6, null, {
          timeout: 15_000,
        });
        const left = Number(await page.getByTestId('joint-left').textContent());
        const right = Number(await page.getByTestId('joint-right').textContent());
        assert.ok(Math.abs(left - 0.8) < Math.abs(before - 0.8), `the left arm moved toward UP: ${String(before)} → ${String(left)}`);
        assert.ok(Math.abs(right + 0.8) < 0.1, `the right arm stayed DOWN: ${String(right)}`);
        // In the scene the left arm points up (its x axis toward +z), the right one down.
        await frame.waitForFunction(() => {
          const o = window.viewer.scene_tree.find(['meshcat', 'robot', 'left_arm']).object;
          o.updateMatrix();
          return o.matrix.elements[2] > 0.8;
        }, null, { timeout: 10_000 });
        const rightArm = await node(frame, ['meshcat', 'robot', 'right_arm']);
        assert.ok(rightArm.x[2] < -0.8, `the right arm points down: ${JSON.stringify(rightArm)}`);

        await page.getByTestId('robot-instruction').fill('red sideways true');
        await page.getByTestId('robot-run').click();
        const error = page.getByRole('alert');
        await error.getByText(/unknown word "sideways"/).waitFor();
        assert.match(await error.textContent(), /red, green, blue, up, down, true, false, and, or/);
      } finally {
        await page.close();
      }
    }),
  );
}

test('a meshcat-python client sets an object and a transform, and the robot page shows them', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'meshcat client' });
    const page = await browser.ctx.newPage();
    try {
      await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(project.id)}/robot`);
      const frame = await sceneFrame(page);
      await page.getByTestId('meshcat-endpoint').getByText(studio.zmqUrl).waitFor();
      const stdout = await runMeshcatClient(
        [
          'import sys',
          'import meshcat, meshcat.geometry as g, meshcat.transformations as tf',
          'vis = meshcat.Visualizer(zmq_url=sys.argv[1])',
          'vis["box"].set_object(g.Box([0.2, 0.3, 0.4]), g.MeshLambertMaterial(color=0xff8800))',
          'vis["box"].set_transform(tf.translation_matrix([0.5, -0.25, 1.5]))',
          'print("sent")',
        ],
        studio.zmqUrl,
      );
      assert.match(stdout, /sent/);
      assert.match(stdout, new RegExp(`/projects/${project.id}/robot`), 'the client is told where the scene is shown');
      // meshcat's viewer keeps each node's object as a group holding the mesh.
      await frame.waitForFunction(() => window.viewer.scene_tree.find(['meshcat', 'box']).object.children.some((o) => o.type === 'Mesh'), null, {
        timeout: 10_000,
      });
      const box = await node(frame, ['meshcat', 'box']);
      assert.deepEqual(
        box.at.map((v) => Math.round(v * 100) / 100),
        [0.5, -0.25, 1.5],
      );
    } finally {
      await page.close();
    }
  }),
);
