// Starts meshcat's viewer on a project's live scene (?project=ID) or on a
// demonstration's replay (?demonstration=ID; see meshcat_embed.html) and
// tells the parent frame {source: "meshcat-embed", state, messages}. In a
// replay the parent moves the time: it posts {source: "taskstudio", seekMs}
// and the viewer shows the replay's paused animation at that time.
(function () {
  const status = document.getElementById('status');
  const tell = (state, extra) =>
    window.parent.postMessage(Object.assign({ source: 'meshcat-embed', state }, extra || {}), location.origin);
  if (typeof MeshCat === 'undefined') {
    status.textContent = "meshcat's viewer is not installed here (make meshcat-viewer).";
    status.hidden = false;
    tell('error', { reason: 'viewer missing' });
    return;
  }
  const query = new URLSearchParams(location.search);
  const demonstration = query.get('demonstration');
  const viewer = new MeshCat.Viewer(document.getElementById('meshcat-pane'));
  window.viewer = viewer;
  const path = demonstration
    ? `/api/v1/demonstrations/${encodeURIComponent(demonstration)}/scene`
    : `/api/v1/projects/${encodeURIComponent(query.get('project') || '')}/scene`;

  // The replay's time: applied once the animation has come, and on every seek.
  let seekMs = 0;
  let animated = false;
  const applySeek = () => {
    if (!animated) return;
    const animator = viewer.animator;
    // play() enables the clips' actions, pause() stops the clock: seek then holds.
    animator.play();
    animator.pause();
    animator.seek(seekMs / 1000);
    window.replayMs = seekMs;
  };
  if (demonstration) {
    const handle = viewer.handle_command.bind(viewer);
    viewer.handle_command = (command) => {
      handle(command);
      if (command.type === 'set_animation') {
        animated = true;
        applySeek();
        tell('replay-ready');
      }
    };
    window.addEventListener('message', (event) => {
      if (event.origin !== location.origin || !event.data || event.data.source !== 'taskstudio') return;
      if (typeof event.data.seekMs === 'number' && Number.isFinite(event.data.seekMs)) {
        seekMs = Math.max(0, event.data.seekMs);
        applySeek();
      }
    });
  }

  const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
  viewer.connect(`${scheme}://${location.host}${path}`);
  const socket = viewer.connection;
  if (socket) {
    socket.addEventListener('open', () => tell('open'));
    socket.addEventListener('close', () => {
      // A replay has all it needs once its animation came.
      if (animated) return;
      status.textContent = demonstration
        ? 'This demonstration has nothing to show in 3D.'
        : 'The scene is closed; reload the page to see it again.';
      status.hidden = false;
      tell('closed');
    });
  }
})();
