//! The taskstudio bundle: one self-describing format for a demonstration or a
//! whole project.
//!
//! ```text
//! manifest.json            {"format": "taskstudio-bundle", "version": 1, "project": {...}, "demonstrations": [...]}
//! media/<sha256>.<ext>     video and audio files named by the manifest
//! streams/<demo>/<name>.csv  one CSV per stream (header t_ms,<dims…>)
//! streams/<demo>/<name>.scene  a recorded stream's meshcat scene (see [`crate::scene`])
//! ```
//!
//! Either a directory or a `.tar` of one. [`read`] checks everything — JSON,
//! paths (no `..`, nothing absolute, no links), that every named file exists,
//! unique ids, consistent times and references, every stream CSV — and reports
//! every problem it finds with where it is, before anything is imported.
//! Ids in a bundle only tie its parts together; an import gives new ids.

use crate::streams::{FormatError, ParsedStream, parse_csv};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::fmt;
use std::path::{Component, Path, PathBuf};
use taskstudio_learn::VerbFrame;

pub const FORMAT: &str = "taskstudio-bundle";
pub const VERSION: u32 = 1;
pub const MANIFEST: &str = "manifest.json";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub format: String,
    pub version: u32,
    pub project: ProjectEntry,
    #[serde(default)]
    pub demonstrations: Vec<DemonstrationEntry>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProjectEntry {
    #[serde(default)]
    pub id: Option<String>,
    pub name: String,
    #[serde(default)]
    pub description: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemonstrationEntry {
    pub id: String,
    pub name: String,
    #[serde(default)]
    pub teacher: String,
    #[serde(default)]
    pub notes: String,
    #[serde(default)]
    pub video: Option<MediaEntry>,
    #[serde(default)]
    pub audio: Option<MediaEntry>,
    #[serde(default)]
    pub streams: Vec<StreamEntry>,
    #[serde(default)]
    pub utterances: Vec<UtteranceEntry>,
    #[serde(default)]
    pub alignments: Vec<AlignmentEntry>,
    #[serde(default)]
    pub labels: Vec<LabelEntry>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediaEntry {
    pub path: String,
    pub media_type: String,
    /// When given, the import checks the file against it.
    #[serde(default)]
    pub sha256: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StreamEntry {
    pub name: String,
    pub kind: String,
    pub path: String,
    /// The meshcat scene kept with a stream recorded from one (see
    /// [`crate::scene`]): a file of length-prefixed msgpack commands.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<String>,
}

fn typed() -> String {
    "typed".into()
}

fn states() -> String {
    "states".into()
}

fn ms() -> String {
    "ms".into()
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UtteranceEntry {
    pub id: String,
    pub start_ms: i64,
    pub end_ms: i64,
    pub text: String,
    #[serde(default)]
    pub speaker: String,
    #[serde(default = "typed")]
    pub source: String,
    #[serde(default)]
    pub verb_frame: Option<VerbFrame>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlignmentEntry {
    pub id: String,
    pub utterance_id: String,
    #[serde(default = "states")]
    pub stream: String,
    pub start_index: i64,
    pub end_index: i64,
    #[serde(default = "typed")]
    pub source: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelEntry {
    pub id: String,
    pub tier: String,
    #[serde(default = "ms")]
    pub unit: String,
    pub start: i64,
    pub end: i64,
    pub value: String,
    #[serde(default = "typed")]
    pub source: String,
}

impl LabelEntry {
    /// A simulator's ground-truth label in milliseconds.
    pub fn ground_truth(id: String, tier: &str, start: i64, end: i64, value: &str) -> LabelEntry {
        LabelEntry {
            id,
            tier: tier.into(),
            unit: "ms".into(),
            start,
            end,
            value: value.into(),
            source: "ground_truth".into(),
        }
    }

    /// One ground-truth label per run of equal values in `truth` (one per
    /// frame), ids `{prefix}0`, `{prefix}1`…; `time(i)` is where frame i
    /// starts and `time(truth.len())` where the last one ends.
    pub fn ground_truth_runs(
        prefix: &str,
        tier: &str,
        truth: &[&str],
        time: impl Fn(usize) -> i64,
    ) -> Vec<LabelEntry> {
        let mut out = Vec::new();
        let mut start = 0;
        for i in 1..=truth.len() {
            if i == truth.len() || truth[i] != truth[start] {
                let id = format!("{prefix}{}", out.len());
                out.push(LabelEntry::ground_truth(
                    id,
                    tier,
                    time(start),
                    time(i),
                    truth[start],
                ));
                start = i;
            }
        }
        out
    }
}

pub const UTTERANCE_SOURCES: [&str; 4] = ["typed", "imported", "speech_detector", "recogniser"];

/// One thing wrong with a bundle, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// A file, a manifest path such as `demonstrations[1].utterances[0].end_ms`, or both.
    pub location: String,
    pub line: Option<u64>,
    pub column: Option<u64>,
    pub message: String,
}

/// The most problems one error lists; past it they are counted, not kept
/// (a hostile tar of a million bad entries once made a 189 MB error).
pub const MAX_PROBLEMS: usize = 100;

/// Problems as they are found: the first [`MAX_PROBLEMS`] kept, the rest counted.
#[derive(Debug, Default)]
struct Problems {
    kept: Vec<Problem>,
    more: usize,
}

impl Problems {
    fn push(&mut self, p: Problem) {
        if self.kept.len() < MAX_PROBLEMS {
            self.kept.push(p);
        } else {
            self.more += 1;
        }
    }

    fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }

    fn into_error(mut self) -> BundleError {
        if self.more > 0 {
            self.kept.push(Problem {
                location: "bundle".into(),
                line: None,
                column: None,
                message: format!("and {} more problems, not listed", self.more),
            });
        }
        BundleError {
            problems: self.kept,
        }
    }
}

/// A file's name for messages: its last part, not the folder it sits in
/// (for an upload that is the server's temporary folder).
fn shown(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().to_string(),
    )
}

/// Everything wrong with a bundle (never empty).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BundleError {
    pub problems: Vec<Problem>,
}

impl fmt::Display for BundleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                f.write_str("; ")?;
            }
            f.write_str(&p.location)?;
            if let Some(l) = p.line {
                write!(f, " line {l}")?;
                if let Some(c) = p.column {
                    write!(f, " column {c}")?;
                }
            }
            write!(f, ": {}", p.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for BundleError {}

impl BundleError {
    /// One problem at `location`.
    pub fn one(location: impl Into<String>, message: impl Into<String>) -> Self {
        BundleError {
            problems: vec![Problem {
                location: location.into(),
                line: None,
                column: None,
                message: message.into(),
            }],
        }
    }
}

/// A bundle that passed every check, ready to import.
#[derive(Debug)]
pub struct Bundle {
    root: PathBuf,
    _unpacked: Option<tempfile::TempDir>,
    pub manifest: Manifest,
    /// The parsed streams, `streams[d][s]` for `manifest.demonstrations[d].streams[s]`.
    pub streams: Vec<Vec<ParsedStream>>,
    /// Their scenes, where the manifest names one, indexed as `streams`.
    pub scenes: Vec<Vec<Option<Vec<u8>>>>,
}

impl Bundle {
    /// The file a manifest path names (already checked to stay inside the bundle).
    pub fn file(&self, relative: &str) -> PathBuf {
        self.root.join(relative)
    }
}

/// Checks that a path from a manifest or a tar stays inside the bundle.
pub fn safe_relative_path(p: &str) -> Result<PathBuf, String> {
    if p.is_empty() {
        return Err("an empty path".into());
    }
    if p.contains('\\') {
        return Err(format!("{p:?}: use / to separate path parts"));
    }
    let path = Path::new(p);
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            Component::ParentDir => return Err(format!("{p:?} leaves the bundle (..)")),
            Component::RootDir | Component::Prefix(_) => return Err(format!("{p:?} is absolute")),
        }
    }
    if out.as_os_str().is_empty() {
        return Err(format!("{p:?} names no file"));
    }
    Ok(out)
}

/// The one way to open a file that an uploaded file names: `relative` must
/// pass [`safe_relative_path`], no part of it below `root` may be a link,
/// and the file, once canonicalised, must still be under `root`. A path
/// that does not exist yet is returned as it is (the caller says "missing").
pub fn confine(root: &Path, relative: &str) -> Result<PathBuf, String> {
    let rel = safe_relative_path(relative)?;
    let mut at = root.to_path_buf();
    for part in rel.components() {
        at.push(part);
        match std::fs::symlink_metadata(&at) {
            Ok(meta) if meta.file_type().is_symlink() => {
                return Err(format!("{relative:?} goes through a link"));
            }
            Ok(_) => {}
            Err(_) => return Ok(at),
        }
    }
    let base = root
        .canonicalize()
        .map_err(|e| format!("the upload's folder cannot be read: {e}"))?;
    match at.canonicalize() {
        Ok(real) if !real.starts_with(&base) => Err(format!("{relative:?} leaves the upload")),
        _ => Ok(at),
    }
}

/// Reads and checks a bundle directory or `.tar` file.
pub fn read(path: &Path) -> Result<Bundle, BundleError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| BundleError::one(shown(path), format!("cannot open: {e}")))?;
    let (root, unpacked) = if meta.is_dir() {
        (path.to_path_buf(), None)
    } else {
        let dir = unpack_tar(path)?;
        (dir.path().to_path_buf(), Some(dir))
    };
    let manifest_path = root.join(MANIFEST);
    let text = std::fs::read(&manifest_path)
        .map_err(|e| BundleError::one(MANIFEST, format!("cannot read: {e}")))?;
    let de = &mut serde_json::Deserializer::from_slice(&text);
    let manifest: Manifest = serde_path_to_error::deserialize(de).map_err(|e| {
        let f = FormatError::from_json(e);
        BundleError {
            problems: vec![Problem {
                location: match &f.field {
                    Some(field) => format!("{MANIFEST} {field}"),
                    None => MANIFEST.into(),
                },
                line: f.line,
                column: f.column,
                message: f.message,
            }],
        }
    })?;
    let mut checker = Checker {
        root: &root,
        problems: Problems::default(),
    };
    let (streams, scenes) = checker.check(&manifest);
    if !checker.problems.is_empty() {
        return Err(checker.problems.into_error());
    }
    Ok(Bundle {
        root,
        _unpacked: unpacked,
        manifest,
        streams,
        scenes,
    })
}

/// Unpacks a `.tar` into a temporary folder, refusing links, devices and
/// paths that leave it.
pub fn unpack_tar(path: &Path) -> Result<tempfile::TempDir, BundleError> {
    let loc = shown(path);
    let file = std::fs::File::open(path)
        .map_err(|e| BundleError::one(&loc, format!("cannot open: {e}")))?;
    let dir = tempfile::tempdir()
        .map_err(|e| BundleError::one(&loc, format!("no temporary space: {e}")))?;
    let mut archive = tar::Archive::new(file);
    let entries = archive
        .entries()
        .map_err(|e| BundleError::one(&loc, format!("not a tar file: {e}")))?;
    let mut problems = Problems::default();
    for entry in entries {
        let mut entry = entry.map_err(|e| BundleError::one(&loc, format!("corrupt tar: {e}")))?;
        let name = String::from_utf8_lossy(&entry.path_bytes()).to_string();
        let kind = entry.header().entry_type();
        let rel = match safe_relative_path(&name) {
            Ok(rel) => rel,
            Err(m) => {
                problems.push(Problem {
                    location: format!("{loc}: {name}"),
                    line: None,
                    column: None,
                    message: m,
                });
                continue;
            }
        };
        let target = dir.path().join(&rel);
        let result = if kind.is_dir() {
            std::fs::create_dir_all(&target)
        } else if kind.is_file() {
            target
                .parent()
                .map(std::fs::create_dir_all)
                .unwrap_or(Ok(()))
                .and_then(|_| std::fs::File::create(&target))
                .and_then(|mut out| std::io::copy(&mut entry, &mut out).map(|_| ()))
        } else {
            problems.push(Problem {
                location: format!("{loc}: {name}"),
                line: None,
                column: None,
                message: "only plain files and directories are allowed (no links or devices)"
                    .into(),
            });
            continue;
        };
        result.map_err(|e| {
            BundleError::one(format!("{loc}: {name}"), format!("cannot unpack: {e}"))
        })?;
    }
    if problems.is_empty() {
        Ok(dir)
    } else {
        Err(problems.into_error())
    }
}

struct Checker<'a> {
    root: &'a Path,
    problems: Problems,
}

impl Checker<'_> {
    fn problem(&mut self, location: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem {
            location: location.into(),
            line: None,
            column: None,
            message: message.into(),
        });
    }

    /// Checks a manifest path and that the file exists; returns the file.
    fn file(&mut self, location: &str, relative: &str) -> Option<PathBuf> {
        match confine(self.root, relative) {
            Err(m) => {
                self.problem(location, m);
                None
            }
            Ok(full) => {
                if full.is_file() {
                    Some(full)
                } else {
                    self.problem(location, format!("{relative:?} is missing from the bundle"));
                    None
                }
            }
        }
    }

    /// Checks `at.{start_field}` ≥ 0 and `at.{end_field}` ≥ it, naming the
    /// field that is wrong.
    fn span(&mut self, at: &str, (start_field, end_field): (&str, &str), start: i64, end: i64) {
        if start < 0 {
            self.problem(
                format!("{at}.{start_field}"),
                format!("starts at {start}, before 0"),
            );
        } else if end < start {
            self.problem(
                format!("{at}.{end_field}"),
                format!("ends at {end}, before its start {start}"),
            );
        }
    }

    /// Every stream's samples and scene (when it has one), by demonstration.
    #[allow(clippy::type_complexity)]
    fn check(&mut self, m: &Manifest) -> (Vec<Vec<ParsedStream>>, Vec<Vec<Option<Vec<u8>>>>) {
        if m.format != FORMAT {
            self.problem(
                "manifest.json format",
                format!("is {:?}, expected {FORMAT:?}", m.format),
            );
        }
        if m.version != VERSION {
            self.problem(
                "manifest.json version",
                format!(
                    "{} is not supported (this studio reads {VERSION})",
                    m.version
                ),
            );
        }
        if m.project.name.trim().is_empty() {
            self.problem("manifest.json project.name", "must not be empty");
        }
        let mut ids = HashSet::new();
        let mut all_streams = Vec::new();
        let mut all_scenes = Vec::new();
        for (d, demo) in m.demonstrations.iter().enumerate() {
            let at = format!("demonstrations[{d}]");
            if !ids.insert(demo.id.clone()) {
                self.problem(format!("{at}.id"), format!("duplicate id {:?}", demo.id));
            }
            if demo.name.trim().is_empty() {
                self.problem(format!("{at}.name"), "must not be empty");
            }
            for (slot, media, prefix) in [
                ("video", &demo.video, "video/"),
                ("audio", &demo.audio, "audio/"),
            ] {
                if let Some(media) = media {
                    self.file(&format!("{at}.{slot}.path"), &media.path);
                    if !media.media_type.starts_with(prefix) {
                        self.problem(
                            format!("{at}.{slot}.media_type"),
                            format!("{:?} is not {prefix}*", media.media_type),
                        );
                    }
                }
            }
            let mut parsed = Vec::new();
            let mut scenes = Vec::new();
            let mut stream_lengths = std::collections::HashMap::new();
            for (s, stream) in demo.streams.iter().enumerate() {
                let sat = format!("{at}.streams[{s}]");
                if stream_lengths.contains_key(&stream.name) {
                    self.problem(
                        format!("{sat}.name"),
                        format!("duplicate stream {:?}", stream.name),
                    );
                }
                let Some(file) = self.file(&format!("{sat}.path"), &stream.path) else {
                    continue;
                };
                match std::fs::read(&file)
                    .map_err(|e| FormatError::at_line(0, e.to_string()))
                    .and_then(|b| parse_csv(&b))
                {
                    Ok(p) => {
                        stream_lengths.insert(stream.name.clone(), p.samples.len() as i64);
                        parsed.push(p);
                        scenes.push(self.scene(&sat, stream.scene.as_deref()));
                    }
                    Err(e) => self.problems.push(Problem {
                        location: stream.path.clone(),
                        line: e.line,
                        column: e.column,
                        message: e.message,
                    }),
                }
            }
            all_streams.push(parsed);
            all_scenes.push(scenes);
            let mut utterance_ids = HashSet::new();
            for (u, utt) in demo.utterances.iter().enumerate() {
                let uat = format!("{at}.utterances[{u}]");
                if !ids.insert(utt.id.clone()) {
                    self.problem(format!("{uat}.id"), format!("duplicate id {:?}", utt.id));
                }
                utterance_ids.insert(utt.id.as_str());
                self.span(&uat, ("start_ms", "end_ms"), utt.start_ms, utt.end_ms);
                if !UTTERANCE_SOURCES.contains(&utt.source.as_str()) {
                    self.problem(
                        format!("{uat}.source"),
                        format!("{:?} is not one of {UTTERANCE_SOURCES:?}", utt.source),
                    );
                }
            }
            for (a, al) in demo.alignments.iter().enumerate() {
                let aat = format!("{at}.alignments[{a}]");
                if !ids.insert(al.id.clone()) {
                    self.problem(format!("{aat}.id"), format!("duplicate id {:?}", al.id));
                }
                if !utterance_ids.contains(al.utterance_id.as_str()) {
                    self.problem(
                        format!("{aat}.utterance_id"),
                        format!(
                            "{:?} is not an utterance of this demonstration",
                            al.utterance_id
                        ),
                    );
                }
                self.span(
                    &aat,
                    ("start_index", "end_index"),
                    al.start_index,
                    al.end_index,
                );
                if let Some(&n) = stream_lengths.get(&al.stream)
                    && al.end_index >= n
                {
                    self.problem(
                        format!("{aat}.end_index"),
                        format!("stream {:?} has only {n} samples", al.stream),
                    );
                }
            }
            for (l, label) in demo.labels.iter().enumerate() {
                let lat = format!("{at}.labels[{l}]");
                if !ids.insert(label.id.clone()) {
                    self.problem(format!("{lat}.id"), format!("duplicate id {:?}", label.id));
                }
                if label.tier.trim().is_empty() {
                    self.problem(format!("{lat}.tier"), "must not be empty");
                }
                if label.unit != "ms" && label.unit != "state" {
                    self.problem(
                        format!("{lat}.unit"),
                        format!("{:?} is neither \"ms\" nor \"state\"", label.unit),
                    );
                }
                self.span(&lat, ("start", "end"), label.start, label.end);
            }
        }
        (all_streams, all_scenes)
    }

    /// A stream's scene file, read and checked to hold whole commands.
    fn scene(&mut self, at: &str, relative: Option<&str>) -> Option<Vec<u8>> {
        let file = self.file(&format!("{at}.scene"), relative?)?;
        let bytes = match std::fs::read(&file) {
            Ok(b) => b,
            Err(e) => {
                self.problem(relative.unwrap_or_default(), format!("cannot read: {e}"));
                return None;
            }
        };
        if crate::scene::unpack_commands(&bytes).is_none() {
            self.problem(
                relative.unwrap_or_default(),
                "is cut short: its commands' lengths run past its end",
            );
            return None;
        }
        Some(bytes)
    }
}

/// Writes a bundle directory: files first, the manifest last.
#[derive(Debug)]
pub struct BundleWriter {
    root: PathBuf,
    /// Demonstration entries pushed so far: the scratch file and their count.
    pending: Option<(std::io::BufWriter<std::fs::File>, usize)>,
}

/// The scratch file of pushed demonstration entries (gone after finishing).
const PENDING: &str = ".demonstrations.json.part";

impl BundleWriter {
    /// Starts a bundle in `root`, which must not exist or be empty.
    pub fn create(root: &Path) -> std::io::Result<BundleWriter> {
        if root.exists() && std::fs::read_dir(root)?.next().is_some() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::AlreadyExists,
                format!("{} exists and is not empty", root.display()),
            ));
        }
        std::fs::create_dir_all(root)?;
        Ok(BundleWriter {
            root: root.to_path_buf(),
            pending: None,
        })
    }

    fn target(&self, relative: &str) -> std::io::Result<PathBuf> {
        let rel = safe_relative_path(relative)
            .map_err(|m| std::io::Error::new(std::io::ErrorKind::InvalidInput, m))?;
        let target = self.root.join(rel);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        Ok(target)
    }

    pub fn write_file(&self, relative: &str, bytes: &[u8]) -> std::io::Result<()> {
        std::fs::write(self.target(relative)?, bytes)
    }

    pub fn copy_file(&self, relative: &str, source: &Path) -> std::io::Result<()> {
        std::fs::copy(source, self.target(relative)?).map(|_| ())
    }

    /// Adds one demonstration's entry for [`BundleWriter::finish_streamed`],
    /// kept on disk rather than in memory (a project of any size exports in
    /// the memory of one demonstration).
    pub fn push_demonstration(&mut self, entry: &DemonstrationEntry) -> std::io::Result<()> {
        use std::io::Write;
        if self.pending.is_none() {
            let file = std::fs::File::create(self.root.join(PENDING))?;
            self.pending = Some((std::io::BufWriter::new(file), 0));
        }
        let (out, count) = self.pending.as_mut().expect("just opened");
        if *count > 0 {
            out.write_all(b",\n")?;
        }
        serde_json::to_writer(&mut *out, entry)?;
        *count += 1;
        Ok(())
    }

    /// Writes the manifest of `project` with the pushed demonstrations,
    /// streaming them from disk; returns the root and how many there were.
    pub fn finish_streamed(mut self, project: &ProjectEntry) -> std::io::Result<(PathBuf, usize)> {
        use std::io::Write;
        let head = serde_json::json!({"format": FORMAT, "version": VERSION, "project": project});
        let head = serde_json::to_string(&head)?;
        let mut manifest =
            std::io::BufWriter::new(std::fs::File::create(self.root.join(MANIFEST))?);
        // `{…,"project":{…}` then `,"demonstrations":[…]}`.
        manifest.write_all(&head.as_bytes()[..head.len() - 1])?;
        manifest.write_all(b",\"demonstrations\":[\n")?;
        let count = match self.pending.take() {
            Some((out, count)) => {
                out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
                let pending = self.root.join(PENDING);
                std::io::copy(&mut std::fs::File::open(&pending)?, &mut manifest)?;
                std::fs::remove_file(pending)?;
                count
            }
            None => 0,
        };
        manifest.write_all(b"\n]}\n")?;
        manifest.flush()?;
        Ok((self.root, count))
    }

    pub fn finish(self, manifest: &Manifest) -> std::io::Result<PathBuf> {
        let json = serde_json::to_vec_pretty(manifest)?;
        std::fs::write(self.root.join(MANIFEST), json)?;
        Ok(self.root)
    }
}

/// Packs a bundle directory into a `.tar` (manifest first, then the files in
/// sorted order, so the same bundle always packs the same way).
pub fn pack_tar(dir: &Path, tar_path: &Path) -> std::io::Result<()> {
    let mut builder = tar::Builder::new(std::fs::File::create(tar_path)?);
    builder.mode(tar::HeaderMode::Deterministic);
    builder.append_path_with_name(dir.join(MANIFEST), MANIFEST)?;
    let mut files = Vec::new();
    collect_files(dir, dir, &mut files)?;
    files.sort();
    for rel in files {
        if rel != Path::new(MANIFEST) {
            builder.append_path_with_name(dir.join(&rel), &rel)?;
        }
    }
    builder.into_inner()?.sync_all()
}

fn collect_files(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let path = entry.path();
        if entry.file_type()?.is_dir() {
            collect_files(root, &path, out)?;
        } else if let Ok(rel) = path.strip_prefix(root) {
            out.push(rel.to_path_buf());
        }
    }
    Ok(())
}

/// The file extension to give a media file in a bundle.
pub fn extension_for(media_type: &str) -> &'static str {
    match media_type {
        "video/webm" | "audio/webm" => "webm",
        "video/mp4" => "mp4",
        "audio/mp4" => "m4a",
        "video/ogg" | "audio/ogg" => "ogg",
        "audio/wav" | "audio/x-wav" | "audio/wave" => "wav",
        "audio/mpeg" => "mp3",
        "audio/flac" => "flac",
        _ => "bin",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest(demos: serde_json::Value) -> String {
        serde_json::json!({"format": FORMAT, "version": 1, "project": {"name": "P"}, "demonstrations": demos}).to_string()
    }

    fn bundle_dir(manifest: &str, files: &[(&str, &str)]) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(MANIFEST), manifest).unwrap();
        for (p, body) in files {
            let path = dir.path().join(p);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, body).unwrap();
        }
        dir
    }

    #[test]
    fn a_good_bundle_reads() {
        let m = manifest(serde_json::json!([{
            "id": "d1", "name": "demo",
            "video": {"path": "media/v.webm", "media_type": "video/webm"},
            "streams": [{"name": "states", "kind": "states", "path": "streams/d1/states.csv"}],
            "utterances": [{"id": "u1", "start_ms": 0, "end_ms": 900, "text": "fold", "verb_frame": {"verb": "FOLD", "args": []}}],
            "alignments": [{"id": "a1", "utterance_id": "u1", "start_index": 0, "end_index": 1}],
            "labels": [{"id": "l1", "tier": "primitive", "start": 0, "end": 900, "value": "fold"}]
        }]));
        let dir = bundle_dir(
            &m,
            &[
                ("media/v.webm", "x"),
                ("streams/d1/states.csv", "t_ms,a\n0,1\n10,2\n"),
            ],
        );
        let b = read(dir.path()).unwrap();
        assert_eq!(b.streams[0][0].samples.len(), 2);
        assert_eq!(b.manifest.demonstrations[0].labels[0].unit, "ms");
    }

    #[test]
    fn a_stream_s_scene_reads_whole_and_a_cut_or_missing_one_is_reported() {
        let stream = |scene: &str| {
            manifest(serde_json::json!([{"id": "d1", "name": "demo", "streams": [
                {"name": "meshcat", "kind": "meshcat_poses", "path": "s.csv", "scene": scene}]}]))
        };
        let whole = String::from_utf8(crate::scene::pack_commands(&[b"ab"])).unwrap();
        let csv = "t_ms,a\n0,1\n";
        let dir = bundle_dir(&stream("s.scene"), &[("s.csv", csv), ("s.scene", &whole)]);
        let b = read(dir.path()).unwrap();
        assert_eq!(b.scenes[0][0].as_deref(), Some(whole.as_bytes()));
        let cut = &whole[..whole.len() - 1];
        let dir = bundle_dir(&stream("s.scene"), &[("s.csv", csv), ("s.scene", cut)]);
        let text = read(dir.path()).unwrap_err().to_string();
        assert!(text.contains("s.scene: is cut short"), "{text}");
        let dir = bundle_dir(&stream("gone.scene"), &[("s.csv", csv)]);
        let text = read(dir.path()).unwrap_err().to_string();
        assert!(
            text.contains("streams[0].scene: \"gone.scene\" is missing"),
            "{text}"
        );
    }

    #[test]
    fn every_problem_is_reported_with_its_place() {
        let m = manifest(serde_json::json!([{
            "id": "d1", "name": "demo",
            "video": {"path": "../outside.webm", "media_type": "video/webm"},
            "audio": {"path": "media/missing.wav", "media_type": "audio/wav"},
            "streams": [{"name": "states", "kind": "states", "path": "s.csv"}],
            "utterances": [{"id": "u1", "start_ms": 500, "end_ms": 100, "text": "x"}, {"id": "u1", "start_ms": 0, "end_ms": 1, "text": "y"}],
            "alignments": [{"id": "a1", "utterance_id": "nope", "start_index": 0, "end_index": 5}]
        }]));
        let dir = bundle_dir(&m, &[("s.csv", "t_ms,a\n0,1\n10,oops\n")]);
        let e = read(dir.path()).unwrap_err();
        let text = e.to_string();
        for needle in [
            "demonstrations[0].video.path: \"../outside.webm\" leaves the bundle",
            "demonstrations[0].audio.path: \"media/missing.wav\" is missing",
            "s.csv line 3: column a",
            "demonstrations[0].utterances[0].end_ms: ends at 100, before its start 500",
            "demonstrations[0].utterances[1].id: duplicate id",
            "demonstrations[0].alignments[0].utterance_id",
        ] {
            assert!(text.contains(needle), "{needle:?} not in {text}");
        }
    }

    #[test]
    fn a_bundle_folder_may_not_link_out() {
        let outside = tempfile::tempdir().unwrap();
        std::fs::write(outside.path().join("secret.db"), "x").unwrap();
        let m = manifest(serde_json::json!([{
            "id": "d1", "name": "demo",
            "video": {"path": "media/v.webm", "media_type": "video/webm"},
            "audio": {"path": "linked/a.wav", "media_type": "audio/wav"}
        }]));
        let dir = bundle_dir(&m, &[]);
        std::fs::create_dir(dir.path().join("media")).unwrap();
        let secret = outside.path().join("secret.db");
        std::os::unix::fs::symlink(&secret, dir.path().join("media/v.webm")).unwrap();
        std::fs::write(outside.path().join("a.wav"), "x").unwrap();
        std::os::unix::fs::symlink(outside.path(), dir.path().join("linked")).unwrap();
        let text = read(dir.path()).unwrap_err().to_string();
        for needle in [
            "video.path: \"media/v.webm\" goes through a link",
            "audio.path: \"linked/a.wav\" goes through a link",
        ] {
            assert!(text.contains(needle), "{needle:?} not in {text}");
        }
    }

    #[test]
    fn bad_json_names_line_and_column() {
        let dir = bundle_dir(
            "{\n \"format\": \"taskstudio-bundle\",\n \"version\": 1,\n \"project\": {\"name\": 3}}",
            &[],
        );
        let e = read(dir.path()).unwrap_err();
        assert_eq!(e.problems[0].line, Some(4));
        assert!(e.problems[0].location.contains("project.name"), "{e}");
    }

    #[test]
    fn tar_entries_may_not_escape() {
        let dir = tempfile::tempdir().unwrap();
        let tar_path = dir.path().join("b.tar");
        let mut builder = tar::Builder::new(std::fs::File::create(&tar_path).unwrap());
        let body = manifest(serde_json::json!([]));
        let mut header = tar::Header::new_gnu();
        header.set_size(body.len() as u64);
        header.set_cksum();
        builder
            .append_data(&mut header, MANIFEST, body.as_bytes())
            .unwrap();
        let mut header = tar::Header::new_gnu();
        header.set_size(1);
        // set_path refuses "..", so write the name bytes directly, as a hostile tool would.
        header.as_old_mut().name[..12].copy_from_slice(b"../evil.webm");
        header.set_cksum();
        builder.append(&header, &b"x"[..]).unwrap();
        builder.finish().unwrap();
        drop(builder);
        let e = read(&tar_path).unwrap_err();
        assert!(e.to_string().contains("leaves the bundle"), "{e}");
        assert!(!dir.path().join("evil.webm").exists());
    }

    /// A tar of many bad entries gets an error of bounded size that names
    /// the archive by its file name, not the folder it was uploaded to.
    #[test]
    fn a_tar_of_many_bad_entries_lists_a_bounded_number() {
        let dir = tempfile::tempdir().unwrap();
        let tar_path = dir.path().join("b.tar");
        let mut builder = tar::Builder::new(std::fs::File::create(&tar_path).unwrap());
        for i in 0..1000 {
            let mut header = tar::Header::new_gnu();
            header.set_size(1);
            let name = format!("../evil{i:04}.webm");
            header.as_old_mut().name[..name.len()].copy_from_slice(name.as_bytes());
            header.set_cksum();
            builder.append(&header, &b"x"[..]).unwrap();
        }
        builder.finish().unwrap();
        drop(builder);
        let e = read(&tar_path).unwrap_err();
        assert_eq!(e.problems.len(), MAX_PROBLEMS + 1);
        assert_eq!(
            e.problems.last().unwrap().message,
            format!("and {} more problems, not listed", 1000 - MAX_PROBLEMS)
        );
        let text = e.to_string();
        assert!(text.starts_with("b.tar: ../evil0000.webm"), "{text}");
        assert!(!text.contains(&dir.path().display().to_string()), "{text}");
    }

    #[test]
    fn written_bundles_read_back_from_tar() {
        let dir = tempfile::tempdir().unwrap();
        let w = BundleWriter::create(&dir.path().join("b")).unwrap();
        w.write_file("streams/d/states.csv", b"t_ms,a\n0,1\n")
            .unwrap();
        let m: Manifest = serde_json::from_str(&manifest(serde_json::json!([{
            "id": "d", "name": "demo", "streams": [{"name": "states", "kind": "states", "path": "streams/d/states.csv"}]
        }])))
        .unwrap();
        let root = w.finish(&m).unwrap();
        pack_tar(&root, &dir.path().join("b.tar")).unwrap();
        let b = read(&dir.path().join("b.tar")).unwrap();
        assert_eq!(b.manifest, m);
        assert!(safe_relative_path("/etc/passwd").is_err());
        assert!(safe_relative_path("a/./b").is_ok());
    }
}
