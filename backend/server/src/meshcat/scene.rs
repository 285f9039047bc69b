//! A scene's command tree and its viewers, and the hub of every project's
//! scene (with the project meshcat clients draw into).

use bytes::Bytes;
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};
use tokio::sync::broadcast;

/// The commands meshcat clients may send (meshcat-python's list).
pub const COMMANDS: &[&str] = &[
    "set_object",
    "set_transform",
    "delete",
    "set_property",
    "set_animation",
];

/// What a path holds: its last object, its properties since, its transform.
#[derive(Debug, Default, Clone)]
struct Node {
    object: Option<Bytes>,
    properties: Vec<Bytes>,
    transform: Option<Bytes>,
    animation: Option<Bytes>,
}

/// One project's scene.
#[derive(Debug)]
pub struct Scene {
    // Keyed by path segments: a parent sorts before its children.
    tree: Mutex<BTreeMap<Vec<String>, Node>>,
    sender: broadcast::Sender<Bytes>,
    /// The studio's own animation playing in this scene, if any.
    animation: Mutex<Option<tokio::task::JoinHandle<()>>>,
}

/// `/meshcat/robot//arm/` → `["meshcat", "robot", "arm"]`.
pub fn segments(path: &str) -> Vec<String> {
    path.split('/')
        .filter(|s| !s.is_empty())
        .map(str::to_string)
        .collect()
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            tree: Mutex::default(),
            sender: broadcast::channel(1024).0,
            animation: Mutex::default(),
        }
    }
}

impl Scene {
    /// Stores a command (`kind` one of [`COMMANDS`]) and sends it to every viewer.
    pub fn apply(&self, kind: &str, path: &str, data: Bytes) -> Result<(), String> {
        let key = segments(path);
        // Sent while the tree is locked, so viewers see commands in the tree's order.
        let mut tree = self.tree.lock().expect("not poisoned");
        {
            match kind {
                "delete" => tree.retain(|k, _| !k.starts_with(&key)),
                "set_object" => {
                    let node = tree.entry(key).or_default();
                    if node.object.as_ref() == Some(&data) {
                        return Ok(()); // the same object again: nothing to redraw
                    }
                    node.object = Some(data.clone());
                    node.properties.clear();
                }
                "set_transform" => tree.entry(key).or_default().transform = Some(data.clone()),
                "set_property" => tree.entry(key).or_default().properties.push(data.clone()),
                "set_animation" => tree.entry(key).or_default().animation = Some(data.clone()),
                other => return Err(format!("unknown meshcat command {other:?}")),
            }
        }
        // No viewer is not an error: the tree keeps the command for the next.
        let _ = self.sender.send(data);
        drop(tree);
        Ok(())
    }

    /// Whether the node at `path` has properties set.
    pub fn has_properties(&self, path: &str) -> bool {
        let tree = self.tree.lock().expect("not poisoned");
        tree.get(&segments(path))
            .is_some_and(|n| !n.properties.is_empty())
    }

    /// Plays `frames` (each a set of commands) one every `step`, in place
    /// of any animation still playing.
    pub fn animate(
        self: &Arc<Self>,
        frames: Vec<Vec<super::protocol::Command>>,
        step: std::time::Duration,
    ) {
        let scene = Arc::clone(self);
        let task = tokio::spawn(async move {
            let mut tick = tokio::time::interval(step);
            for frame in frames {
                tick.tick().await;
                for (kind, path, data) in frame {
                    let _ = scene.apply(kind, &path, data);
                }
            }
        });
        if let Some(old) = self.animation.lock().expect("not poisoned").replace(task) {
            old.abort();
        }
    }

    /// Stops the animation playing, if one is.
    pub fn stop_animation(&self) {
        if let Some(old) = self.animation.lock().expect("not poisoned").take() {
            old.abort();
        }
    }

    /// Every stored command, parents first: what a new viewer is sent.
    pub fn snapshot(&self) -> Vec<Bytes> {
        let tree = self.tree.lock().expect("not poisoned");
        let mut out = Vec::new();
        for node in tree.values() {
            out.extend(node.object.iter().cloned());
            out.extend(node.properties.iter().cloned());
            out.extend(node.transform.iter().cloned());
            out.extend(node.animation.iter().cloned());
        }
        out
    }

    /// The paths that hold an object.
    pub fn object_paths(&self) -> Vec<String> {
        let tree = self.tree.lock().expect("not poisoned");
        tree.iter()
            .filter(|(_, n)| n.object.is_some())
            .map(|(k, _)| format!("/{}", k.join("/")))
            .collect()
    }

    pub fn subscribe(&self) -> broadcast::Receiver<Bytes> {
        self.sender.subscribe()
    }

    /// Viewers connected now.
    pub fn viewers(&self) -> usize {
        self.sender.receiver_count()
    }
}

/// Every project's scene, made on first use.
#[derive(Debug, Default)]
pub struct MeshcatHub {
    scenes: Mutex<HashMap<String, Arc<Scene>>>,
    /// Where meshcat clients draw: the project set at start, else the one
    /// whose robot a teacher drew last (a Teacher's act, not a viewer's).
    client_project: Mutex<Option<String>>,
    fixed_client_project: bool,
}

impl MeshcatHub {
    /// A hub whose meshcat clients always draw into `project` (when given).
    pub fn new(client_project: Option<String>) -> MeshcatHub {
        MeshcatHub {
            fixed_client_project: client_project.is_some(),
            client_project: Mutex::new(client_project),
            scenes: Mutex::default(),
        }
    }

    pub fn scene(&self, project_id: &str) -> Arc<Scene> {
        let mut scenes = self.scenes.lock().expect("not poisoned");
        scenes.entry(project_id.to_string()).or_default().clone()
    }

    /// A teacher drew `project_id`'s robot: meshcat clients draw there now.
    pub fn viewed(&self, project_id: &str) {
        if !self.fixed_client_project {
            *self.client_project.lock().expect("not poisoned") = Some(project_id.to_string());
        }
    }

    /// The project meshcat clients draw into now, if any.
    pub fn client_project(&self) -> Option<String> {
        self.client_project.lock().expect("not poisoned").clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_late_viewer_gets_the_tree_parents_first_without_what_was_deleted() {
        let scene = Scene::default();
        let b = |s: &'static str| Bytes::from_static(s.as_bytes());
        scene.apply("set_object", "/meshcat/a/b", b("ab")).unwrap();
        scene.apply("set_object", "/meshcat/a", b("a")).unwrap();
        scene.apply("set_transform", "/meshcat/a", b("a@")).unwrap();
        scene.apply("set_object", "/meshcat/c", b("c")).unwrap();
        scene.apply("set_property", "/meshcat/c", b("c!")).unwrap();
        assert_eq!(
            scene.snapshot(),
            [b("a"), b("a@"), b("ab"), b("c"), b("c!")]
        );
        scene.apply("delete", "/meshcat/a", b("-a")).unwrap();
        assert_eq!(scene.object_paths(), ["/meshcat/c"]);
        // A new object at a path drops the old one's properties.
        scene.apply("set_object", "/meshcat/c", b("c2")).unwrap();
        assert_eq!(scene.snapshot(), [b("c2")]);
        assert!(scene.apply("capture_image", "/", b("")).is_err());
        scene.apply("delete", "/", b("-")).unwrap();
        assert!(scene.snapshot().is_empty());
    }

    #[test]
    fn clients_draw_where_a_viewer_looked_last_unless_fixed() {
        let hub = MeshcatHub::new(None);
        assert_eq!(hub.client_project(), None);
        hub.viewed("p1");
        hub.viewed("p2");
        assert_eq!(hub.client_project().as_deref(), Some("p2"));
        let fixed = MeshcatHub::new(Some("p0".into()));
        fixed.viewed("p2");
        assert_eq!(fixed.client_project().as_deref(), Some("p0"));
    }
}
