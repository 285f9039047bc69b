//! One demonstration as a Rerun recording (`.rrd`, rerun 0.36.3), on the
//! timeline `time` (a duration from the demonstration's start):
//!
//! - `video`: the video as an `AssetVideo` (MP4) with a `VideoFrameReference`
//!   per frame on the frame clock;
//! - `streams/<name>`: each numeric stream as `Scalars`, one series per
//!   dimension, named by `SeriesLines`;
//! - `utterances` and `labels/<tier>`: `TextLog`s at their start times;
//! - `parse` and `model`: the newest parse tree and the model's And-Or graph
//!   as `GraphNodes`/`GraphEdges`, with positions from [`tree_layout`] (ours,
//!   so the viewer does not run a force layout on a tree).

use super::{DemoRecord, GraphSpec, slug};
use rerun::{
    AssetVideo, GraphEdges, GraphNodes, RecordingStream, RecordingStreamBuilder, Scalars,
    SeriesLines, TextLog, VideoFrameReference, components::VideoTimestamp,
};
use std::collections::HashMap;
use std::path::Path;
use std::time::Duration;

const TIMELINE: &str = "time";

/// Errors of the recording writer, boxed (the SDK has several error types).
pub type Error = Box<dyn std::error::Error + Send + Sync>;

/// Positions for a forest given each node's parent: leaves one unit apart
/// left to right in depth-first order, a parent centred over its children,
/// depth downwards. `spacing` is the unit.
pub fn tree_layout(parents: &[Option<usize>], spacing: f32) -> Vec<[f32; 2]> {
    let n = parents.len();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut roots = Vec::new();
    for (i, p) in parents.iter().enumerate() {
        match p {
            Some(p) if *p < n && *p != i => children[*p].push(i),
            _ => roots.push(i),
        }
    }
    let mut pos = vec![[0.0f32; 2]; n];
    let mut next_leaf = 0.0f32;
    // Iterative post-order, so a deep tree cannot overflow the stack.
    let mut seen = vec![false; n];
    for root in roots {
        let mut stack = vec![(root, 0usize, false)];
        while let Some((node, depth, expanded)) = stack.pop() {
            if expanded || children[node].is_empty() {
                let x = if children[node].is_empty() {
                    next_leaf += 1.0;
                    next_leaf - 1.0
                } else {
                    let xs: Vec<f32> = children[node]
                        .iter()
                        .map(|&c| pos[c][0] / spacing)
                        .collect();
                    (xs[0] + xs[xs.len() - 1]) / 2.0
                };
                pos[node] = [x * spacing, depth as f32 * spacing];
                continue;
            }
            if std::mem::replace(&mut seen[node], true) {
                continue;
            }
            stack.push((node, depth, true));
            for &c in children[node].iter().rev() {
                stack.push((c, depth + 1, false));
            }
        }
    }
    pos
}

/// Parents of a graph's nodes along a breadth-first spanning forest from the
/// nodes no edge enters (an And-Or graph shares subtrees; each is drawn
/// under its first parent).
fn spanning_parents(graph: &GraphSpec) -> Vec<Option<usize>> {
    let index: HashMap<&str, usize> = graph
        .nodes
        .iter()
        .enumerate()
        .map(|(i, (id, _))| (id.as_str(), i))
        .collect();
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); graph.nodes.len()];
    let mut entered = vec![false; graph.nodes.len()];
    for (a, b) in &graph.edges {
        if let (Some(&a), Some(&b)) = (index.get(a.as_str()), index.get(b.as_str())) {
            out[a].push(b);
            entered[b] = true;
        }
    }
    let mut parent = vec![None; graph.nodes.len()];
    let mut visited = vec![false; graph.nodes.len()];
    let starts: Vec<usize> = (0..graph.nodes.len())
        .filter(|&i| !entered[i])
        .chain(0..graph.nodes.len())
        .collect();
    for s in starts {
        if visited[s] {
            continue;
        }
        visited[s] = true;
        let mut queue = std::collections::VecDeque::from([s]);
        while let Some(a) = queue.pop_front() {
            for &b in &out[a] {
                if !visited[b] {
                    visited[b] = true;
                    parent[b] = Some(a);
                    queue.push_back(b);
                }
            }
        }
    }
    parent
}

fn log_graph(
    rec: &RecordingStream,
    path: &str,
    ids: &[String],
    labels: &[String],
    parents: &[Option<usize>],
    edges: &[(String, String)],
) -> rerun::RecordingStreamResult<()> {
    let positions = tree_layout(parents, 80.0);
    rec.log_static(
        path,
        &GraphNodes::new(ids.iter().map(String::as_str))
            .with_labels(labels.iter().map(String::as_str))
            .with_positions(positions),
    )?;
    rec.log_static(
        path,
        &GraphEdges::new(edges.iter().map(|(a, b)| (a.as_str(), b.as_str()))).with_directed_edges(),
    )
}

fn at(rec: &RecordingStream, ms: i64) {
    rec.set_time(TIMELINE, Duration::from_millis(ms.max(0) as u64));
}

/// Writes `d` to `out`. `video_mp4` is the demonstration's video as MP4 and
/// `fps` its frame rate (frames are referenced on that clock); `model` is
/// the graph of the model behind the parse, if any.
pub fn write(
    d: &DemoRecord,
    video_mp4: Option<&Path>,
    fps: Option<f64>,
    model: Option<&GraphSpec>,
    out: &Path,
) -> Result<(), Error> {
    let rec = RecordingStreamBuilder::new("taskstudio")
        .recording_name(d.name.clone())
        .save(out)?;
    if let Some(path) = video_mp4 {
        rec.log_static("video", &AssetVideo::from_file_path(path)?)?;
        let fps = fps.filter(|f| f.is_finite() && *f > 0.0).unwrap_or(30.0);
        let duration = d
            .video
            .as_ref()
            .and_then(|v| v.duration_ms)
            .unwrap_or(d.duration_ms());
        let frames = (duration as f64 * fps / 1000.0).round() as i64;
        for i in 0..frames {
            let nanos = (i as f64 * 1e9 / fps).round() as i64;
            rec.set_time(TIMELINE, Duration::from_nanos(nanos as u64));
            rec.log(
                "video",
                &VideoFrameReference::new(VideoTimestamp::from_nanos(nanos)),
            )?;
        }
    }
    for s in &d.streams {
        let path = format!("streams/{}", slug(&s.name));
        rec.log_static(
            path.as_str(),
            &SeriesLines::new().with_names(s.columns.iter().map(String::as_str)),
        )?;
        for (i, t) in s.samples.t_ms.iter().enumerate() {
            at(&rec, *t);
            let row = &s.samples.values[i * s.samples.dim..(i + 1) * s.samples.dim];
            rec.log(path.as_str(), &Scalars::new(row.iter().map(|&v| v as f64)))?;
        }
    }
    for u in &d.utterances {
        at(&rec, u.start_ms);
        let text = match (&u.speaker, &u.verb_frame) {
            (s, Some(f)) if !s.is_empty() => format!("{s}: {} [{f}]", u.text),
            (s, None) if !s.is_empty() => format!("{s}: {}", u.text),
            (_, Some(f)) => format!("{} [{f}]", u.text),
            _ => u.text.clone(),
        };
        rec.log("utterances", &TextLog::new(text).with_level("INFO"))?;
    }
    for l in &d.labels {
        at(&rec, l.start_ms);
        let path = format!("labels/{}", slug(&l.tier));
        rec.log(
            path.as_str(),
            &TextLog::new(format!("{} ({}–{} ms)", l.value, l.start_ms, l.end_ms)),
        )?;
    }
    if !d.parse.is_empty() {
        let ids: Vec<String> = (0..d.parse.len()).map(|i| format!("n{i}")).collect();
        let labels: Vec<String> = d.parse.iter().map(|p| p.label.clone()).collect();
        let parents: Vec<Option<usize>> = d.parse.iter().map(|p| p.parent).collect();
        let edges: Vec<(String, String)> = parents
            .iter()
            .enumerate()
            .filter_map(|(i, p)| Some((ids[(*p)?].clone(), ids[i].clone())))
            .collect();
        log_graph(&rec, "parse", &ids, &labels, &parents, &edges)?;
    }
    if let Some(graph) = model.filter(|g| !g.nodes.is_empty()) {
        let ids: Vec<String> = graph.nodes.iter().map(|(id, _)| id.clone()).collect();
        let labels: Vec<String> = graph.nodes.iter().map(|(_, l)| l.clone()).collect();
        log_graph(
            &rec,
            "model",
            &ids,
            &labels,
            &spanning_parents(graph),
            &graph.edges,
        )?;
    }
    rec.flush_blocking()?;
    Ok(())
}
