// Runs a test body and, when it fails, adds the server's log and the pages' errors to the failure.
export async function withDiagnostics(server, browser, fn) {
  try {
    await fn();
  } catch (e) {
    const parts = [];
    if (browser?.pageErrors.length) parts.push(`--- browser errors ---\n${browser.pageErrors.join('\n')}`);
    if (server) parts.push(`--- server output (${server.baseUrl}) ---\n${server.logs().slice(-20_000)}`);
    process.stderr.write(`${parts.join('\n')}\n`);
    throw e;
  }
}

/**
 * Resolves once the <video> is on the page (the demonstration page renders it after
 * its data has loaded) and has its metadata; returns its duration in seconds.
 */
export async function videoDuration(page, selector = '[data-testid="video"]') {
  await page.locator(selector).waitFor({ state: 'attached', timeout: 30_000 });
  return page.evaluate(
    (sel) =>
      new Promise((resolve, reject) => {
        const v = document.querySelector(sel);
        if (!v) return reject(new Error(`no ${sel}`));
        if (v.readyState >= 1) return resolve(v.duration);
        const timer = setTimeout(() => reject(new Error('loadedmetadata did not fire within 15 s')), 15_000);
        v.addEventListener('loadedmetadata', () => {
          clearTimeout(timer);
          resolve(v.duration);
        }, { once: true });
        v.addEventListener('error', () => {
          clearTimeout(timer);
          reject(new Error(`video error ${v.error?.code}: ${v.error?.message}`));
        }, { once: true });
      }),
    selector,
  );
}

/** Sets currentTime in the page, waits for `seeked`, returns { currentTime, seekableEnd }. */
export function seekVideo(page, seconds, selector = '[data-testid="video"]') {
  return page.evaluate(
    ([sel, t]) =>
      new Promise((resolve, reject) => {
        const v = document.querySelector(sel);
        const timer = setTimeout(() => reject(new Error(`seeked did not fire within 15 s (currentTime ${v.currentTime})`)), 15_000);
        v.addEventListener('seeked', () => {
          clearTimeout(timer);
          resolve({ currentTime: v.currentTime, seekableEnd: v.seekable.length ? v.seekable.end(v.seekable.length - 1) : 0 });
        }, { once: true });
        v.currentTime = t;
      }),
    [selector, seconds],
  );
}
