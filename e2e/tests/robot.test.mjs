// The robot page of the logic-words LSTM: a model trained from the page (a
// train-rnn job), then an instruction typed in moves the arms toward the
// answer, in the joint values shown and in meshcat's 3D scene, for the flag
// task (at 1280×720) and the bell task (at 768×1024); an unknown word is
// refused with its name; and a meshcat-python client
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

/** How far the tip of the hand of `arm` (left_arm, right_arm) is from each bell, in the viewer's world. */
function handToBells(frame, arm) {
  return frame.evaluate((armName) => {
    const find = (p) => window.viewer.scene_tree.find(['meshcat', 'robot', ...p]).object;
    find([]).updateMatrixWorld(true);
    // The hand's tip: 0.08 along its −z (bell_robot.rs's HAND).
    const e = find([armName, 'forearm', 'hand']).matrixWorld.elements;
    const tip = [e[12] - 0.08 * e[8], e[13] - 0.08 * e[9], e[14] - 0.08 * e[10]];
    const out = {};
    for (const place of ['left', 'centre', 'right']) {
      let mesh = null;
      find(['bells', place]).traverse((o) => {
        if (o.type === 'Mesh') mesh = o;
      });
      const b = mesh.matrixWorld.elements;
      out[place] = Math.hypot(tip[0] - b[12], tip[1] - b[13], tip[2] - b[14]);
    }
    return out;
  }, arm);
}

test('at 1280×720 a trained robot raises the arm the instruction names, and refuses an unknown word', { timeout: 300_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'flag robot' });
    const page = await browser.ctx.newPage();
    await page.setViewportSize({ width: 1280, height: 720 });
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

test('at 768×1024 a trained bell robot hits the bell the instruction names, and refuses a flag word', { timeout: 420_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'bell robot' });
    const page = await browser.ctx.newPage();
    await page.setViewportSize({ width: 768, height: 1024 });
    try {
      await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(project.id)}/robot`);
      await page.getByTestId('robot-task-bell').check();
      await page.getByTestId('robot-model').getByText('No model yet').waitFor();
      const frame = await sceneFrame(page);
      // The bell robot stands before its three bells (red, green, blue from its left).
      await frame.waitForFunction(() => window.viewer.scene_tree.find(['meshcat', 'robot', 'bells', 'centre']).object.children.length > 0, null, {
        timeout: 10_000,
      });
      await page.getByTestId('robot-train').click();
      await page.locator('[data-testid="job-status"][data-status="succeeded"]').waitFor({ timeout: 280_000 });
      await page.getByTestId('robot-model').getByText(/Version 1/).waitFor();
      const atHome = await handToBells(frame, 'left_arm');
      assert.ok(atHome.left > 0.3, `the left hand starts away from the bells: ${JSON.stringify(atHome)}`);

      // Red stands on the left: "hit red quickly" brings the left hand down on it, and back.
      await page.getByTestId('robot-bells').selectOption('red-green-blue');
      await page.getByTestId('robot-instruction').fill('hit red quickly');
      await page.getByTestId('robot-run').click();
      // The readout's left shoulder pitch rises toward the hit (0.55), while the scene is watched.
      const rose = page
        .waitForFunction(() => Number(document.querySelector('[data-testid="bell-left-0"]').textContent) > 0.3, null, { timeout: 15_000 })
        .then(
          () => null,
          (e) => e,
        );
      await page.getByTestId('joint-traces-action').waitFor();
      // Followed in the scene as it plays (a step is 100 ms): at its nearest the tip is at the red bell.
      let nearest = { left: Infinity };
      const deadline = Date.now() + 10_000;
      while (nearest.left >= 0.15 && Date.now() < deadline) {
        const now = await handToBells(frame, 'left_arm');
        if (now.left < nearest.left) nearest = now;
        await new Promise((r) => setTimeout(r, 40));
      }
      assert.ok(nearest.left < 0.15, `the left hand reached the red bell: ${JSON.stringify(nearest)}`);
      assert.ok(nearest.centre > nearest.left + 0.1, `and not the green one: ${JSON.stringify(nearest)}`);
      const readout = await rose;
      if (readout) throw readout;
      const right = Number(await page.getByTestId('bell-right-0').textContent());
      assert.ok(Math.abs(right) < 0.1, `the right arm stays home: ${String(right)}`);

      await page.getByTestId('robot-instruction').fill('hit red up');
      await page.getByTestId('robot-run').click();
      const error = page.getByRole('alert');
      await error.getByText(/unknown word "up"/).waitFor();
      assert.match(await error.textContent(), /hit, point, red, green, blue, slowly, quickly, and, or, not/);
    } finally {
      await page.close();
    }
  }),
);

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
