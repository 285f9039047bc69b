//! A scene's command tree and its viewers, and the hub of every project's
//! scene (with the project meshcat clients draw into).

use bytes::Bytes;
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};
use tokio::sync::broadcast;

use super::record::Recorder;
use super::replay::transform_matrix;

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
    /// The recording under way, if any (locked after the tree).
    recording: Mutex<Option<Recorder>>,
}

/// What a recording under way has kept.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingState {
    pub demonstration_id: String,
    pub stream: String,
    pub started_at: chrono::DateTime<chrono::Utc>,
    pub elapsed_ms: i64,
    pub transforms: usize,
    pub dropped: usize,
}

impl RecordingState {
    fn of(r: &Recorder) -> Self {
        RecordingState {
            demonstration_id: r.demonstration_id.clone(),
            stream: r.stream.clone(),
            started_at: r.started_at,
            elapsed_ms: r.elapsed_ms(),
            transforms: r.transforms(),
            dropped: r.dropped,
        }
    }
}

fn joined(segments: &[String]) -> String {
    format!("/{}", segments.join("/"))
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
            recording: Mutex::default(),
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
                "set_transform" => {
                    if let Some(recorder) = self.recording.lock().expect("not poisoned").as_mut() {
                        recorder.transform(&joined(&key), transform_matrix(&data));
                    }
                    tree.entry(key).or_default().transform = Some(data.clone());
                }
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
        self.commands(true)
    }

    fn commands(&self, with_animations: bool) -> Vec<Bytes> {
        let tree = self.tree.lock().expect("not poisoned");
        let mut out = Vec::new();
        for node in tree.values() {
            out.extend(node.object.iter().cloned());
            out.extend(node.properties.iter().cloned());
            out.extend(node.transform.iter().cloned());
            if with_animations {
                out.extend(node.animation.iter().cloned());
            }
        }
        out
    }

    /// Starts recording the scene's transforms for `stream` of a
    /// demonstration; the recording under way, if one is, stays.
    pub fn start_recording(
        &self,
        demonstration_id: &str,
        stream: &str,
    ) -> Result<RecordingState, RecordingState> {
        let tree = self.tree.lock().expect("not poisoned");
        let mut recording = self.recording.lock().expect("not poisoned");
        if let Some(r) = recording.as_ref() {
            return Err(RecordingState::of(r));
        }
        let initial = tree
            .iter()
            .filter_map(|(k, n)| Some((joined(k), transform_matrix(n.transform.as_ref()?)?)))
            .collect();
        *recording = Some(Recorder::new(
            demonstration_id.to_string(),
            stream.to_string(),
            initial,
        ));
        Ok(recording
            .as_ref()
            .map(RecordingState::of)
            .expect("just set"))
    }

    /// The recording under way, if any.
    pub fn recording(&self) -> Option<RecordingState> {
        self.recording
            .lock()
            .expect("not poisoned")
            .as_ref()
            .map(RecordingState::of)
    }

    /// Ends the recording under way, if it is the one that started at
    /// `started_at`: it, and the scene's commands now (without animations,
    /// which the replay makes anew).
    pub fn stop_recording(
        &self,
        started_at: chrono::DateTime<chrono::Utc>,
    ) -> Option<(Recorder, Vec<Bytes>)> {
        let recorder = {
            let mut recording = self.recording.lock().expect("not poisoned");
            if recording.as_ref()?.started_at != started_at {
                return None;
            }
            recording.take()?
        };
        Some((recorder, self.commands(false)))
    }

    /// The paths that hold an object.
    pub fn object_paths(&self) -> Vec<String> {
        let tree = self.tree.lock().expect("not poisoned");
        tree.iter()
            .filter(|(_, n)| n.object.is_some())
            .map(|(k, _)| joined(k))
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
    fn a_recording_keeps_the_transforms_the_scene_takes_and_the_scene_without_animations() {
        use crate::meshcat::protocol::{set_transform, translation};
        let scene = Scene::default();
        let (kind, path, data) = set_transform("/meshcat/a", &translation([0.0, 0.0, 1.0]));
        scene.apply(kind, &path, data).unwrap();
        scene.start_recording("d1", "meshcat").unwrap();
        let busy = scene.start_recording("d2", "other").unwrap_err();
        assert_eq!(busy.demonstration_id, "d1");
        let (kind, path, data) = set_transform("/meshcat//a/", &translation([2.0, 0.0, 0.0]));
        scene.apply(kind, &path, data).unwrap();
        scene
            .apply("set_animation", "", Bytes::from_static(b"anim"))
            .unwrap();
        assert_eq!(scene.recording().unwrap().transforms, 1);
        let started = scene.recording().unwrap().started_at;
        assert!(
            scene
                .stop_recording(started - chrono::Duration::seconds(1))
                .is_none()
        );
        let (recorder, commands) = scene.stop_recording(started).unwrap();
        assert!(scene.recording().is_none());
        assert!(!commands.iter().any(|c| c.as_ref() == b"anim"));
        let recorded = recorder.finish(&commands).unwrap();
        assert_eq!(recorded.schema[0], "/meshcat/a[0]");
        // Sample 0 is the pose when the recording started.
        assert_eq!(recorded.samples.values[14], 1.0);
        assert_eq!(recorded.samples.values[16 + 12], 2.0);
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
