//! Live 3D scenes in the meshcat viewer's protocol, one per project: the
//! studio's robot page and any meshcat client (meshcat-python, Drake,
//! Pinocchio) draw into them, and every viewer of the project sees the same
//! scene.
//!
//! - [`scene`]: a scene's tree of commands (the last `set_object`,
//!   `set_transform` and properties at each path), replayed to a viewer
//!   that connects late, and the broadcast of new commands;
//! - [`protocol`]: building commands (msgpack maps, as meshcat-python sends
//!   them) and three.js object JSON for simple shapes;
//! - [`route`]: `GET /projects/{id}/scene`, the WebSocket a viewer opens;
//! - [`record`]: recording a scene's transforms into a demonstration's
//!   stream (`/projects/{id}/scene/recording`), kept with the scene's objects;
//! - [`replay`]: a stream of poses as meshcat's `set_animation`, which a
//!   demonstration's viewer seeks in step with the page;
//! - [`zmq`]: the ZeroMQ REP endpoint meshcat clients connect to
//!   (`serve --meshcat-zmq tcp://127.0.0.1:6000`).
//!
//! Commands are stored and forwarded as the bytes that came in: the server
//! reads their kind and path, and a recording the matrices of transforms.

pub mod protocol;
pub mod record;
pub mod recording;
pub mod replay;
pub mod route;
pub mod scene;
pub mod zmq;

pub use scene::{MeshcatHub, Scene};
