// The setup every browser test file shares: a real server (on its own data
// directory, a copy of a first start with the samples) and a headless Chromium, started before the
// file's tests and stopped after them. `studio.run(fn)` runs a test body
// with them, adding the server's log and the pages' errors to a failure.
import { after, before } from 'node:test';
import { launchBrowser } from './browser.mjs';
import { withDiagnostics } from './harness.mjs';
import { startServer } from './server.mjs';

/**
 * Registers the file's before/after hooks; `server` and `browser` are set
 * once `before` has run. `setUp` and `tearDown` add a file's own steps
 * (after the start, before the stop); `serverArgs` more of `serve`'s options.
 */
export function useStudio({ setUp, tearDown, serverArgs } = {}) {
  const studio = {
    server: null,
    browser: null,
    run: (fn) => withDiagnostics(studio.server, studio.browser, () => fn(studio)),
  };
  before(async () => {
    studio.server = await startServer({ args: (await serverArgs?.()) ?? [] });
    studio.browser = await launchBrowser();
    await setUp?.(studio);
  });
  after(async () => {
    await tearDown?.(studio);
    await studio.browser?.close();
    await studio.server?.stop();
  });
  return studio;
}
