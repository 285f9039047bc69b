// The embed page's script (kept out of the page so the Content-Security-Policy
// allows no inline script): starts the Rerun viewer and opens ?url=.
(function () {
  const status = document.getElementById('status');
  const url = new URLSearchParams(location.search).get('url');
  const tell = (message) => {
    if (window.parent !== window) window.parent.postMessage({ source: 'rerun-embed', ...message }, location.origin);
  };
  const fail = (what) => {
    status.hidden = false;
    status.textContent = what;
    window.rerunError = what;
    tell({ state: 'error', error: what });
  };
  if (typeof wasm_bindgen === 'undefined') {
    fail('The Rerun viewer is not installed on this server (run make rerun-viewer).');
    return;
  }
  (async () => {
    await wasm_bindgen({ module_or_path: '/rerun/re_viewer_bg.wasm' });
    const handle = new wasm_bindgen.WebHandle({
      render_backend: 'webgl',
      hide_welcome_screen: true,
      enable_history: false,
      notebook: false,
      persist: false,
    });
    window.rerunHandle = handle;
    await handle.start(document.getElementById('the_canvas_id'));
    status.hidden = true;
    tell({ state: 'started' });
    if (!url) return;
    handle.add_receiver(url);
    const watch = setInterval(() => {
      if (handle.has_panicked()) {
        clearInterval(watch);
        fail('The viewer crashed: ' + handle.panic_message());
        return;
      }
      const recording = handle.get_active_recording_id();
      if (recording) {
        clearInterval(watch);
        tell({ state: 'open', recording });
      }
    }, 250);
  })().catch((e) => fail('The viewer could not start: ' + e));
})();
