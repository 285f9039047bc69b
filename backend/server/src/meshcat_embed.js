// Starts meshcat's viewer on the project's scene (see meshcat_embed.html)
// and tells the parent frame {source: "meshcat-embed", state, messages}.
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
  const project = new URLSearchParams(location.search).get('project') || '';
  const viewer = new MeshCat.Viewer(document.getElementById('meshcat-pane'));
  window.viewer = viewer;
  const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
  viewer.connect(`${scheme}://${location.host}/api/v1/projects/${encodeURIComponent(project)}/scene`);
  const socket = viewer.connection;
  if (socket) {
    socket.addEventListener('open', () => tell('open'));
    socket.addEventListener('close', () => {
      status.textContent = 'The scene is closed; reload the page to see it again.';
      status.hidden = false;
      tell('closed');
    });
  }
})();
