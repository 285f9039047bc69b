//! The speech recogniser as a child process: `recognise.py` (PocketSphinx,
//! its bundled en-us model, a word-loop grammar over a vocabulary) run by a
//! Python the server is given, reading a 16 kHz mono WAV and the speech
//! regions, printing what it heard region by region. The `recognise-speech`
//! job and `taskstudio bench speech` both drive it through [`Recogniser`].

use serde::Deserialize;
use std::path::{Path, PathBuf};
use tokio::io::{AsyncBufReadExt, AsyncReadExt, BufReader, Lines};
use tokio::process::{Child, ChildStdout, Command};

/// The sample rate the recogniser reads.
pub const RATE: u32 = 16_000;

/// The words heard in one speech region.
#[derive(Debug, Clone, Deserialize)]
pub struct RegionWords {
    pub start_ms: i64,
    pub end_ms: i64,
    pub words: Vec<Word>,
}

/// One recognised word.
#[derive(Debug, Clone, Deserialize)]
pub struct Word {
    pub word: String,
}

impl RegionWords {
    /// The words as one line of text.
    pub fn text(&self) -> String {
        let words: Vec<&str> = self.words.iter().map(|w| w.word.as_str()).collect();
        words.join(" ")
    }
}

/// One region recognised: the `done`th of `total` (1-based), with its words.
#[derive(Debug)]
pub struct Heard {
    pub done: usize,
    pub total: usize,
    pub words: RegionWords,
}

/// A running recogniser.
#[derive(Debug)]
pub struct Recogniser {
    child: Child,
    lines: Lines<BufReader<ChildStdout>>,
    total: usize,
    done: usize,
    python: PathBuf,
    // The script and its inputs live here until the child is done.
    _dir: tempfile::TempDir,
}

/// The words of `text` in the form the recogniser's grammar takes:
/// lower case, split at anything but letters and apostrophes.
pub fn words_of(text: &str) -> impl Iterator<Item = String> + '_ {
    text.split(|c: char| !c.is_alphabetic() && c != '\'')
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
}

impl Recogniser {
    /// Starts `python recognise.py` on `wav` (16 kHz mono) over `regions`
    /// (`[start_ms, end_ms]`), limited to `vocabulary` (PocketSphinx's
    /// general language model when empty).
    pub fn start(
        python: &Path,
        wav: &Path,
        regions: &[[i64; 2]],
        vocabulary: &[String],
    ) -> Result<Recogniser, String> {
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let write = |name: &str, body: &str| -> Result<PathBuf, String> {
            let p = dir.path().join(name);
            std::fs::write(&p, body).map_err(|e| e.to_string())?;
            Ok(p)
        };
        let script = write("recognise.py", include_str!("recognise.py"))?;
        let regions_file = write(
            "regions.json",
            &serde_json::to_string(regions).unwrap_or_default(),
        )?;
        let vocabulary_file = write("vocabulary.txt", &vocabulary.join("\n"))?;
        let mut child = Command::new(python)
            .arg(&script)
            .arg(wav)
            .arg(&regions_file)
            .arg(&vocabulary_file)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .kill_on_drop(true)
            .spawn()
            .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
        let lines = BufReader::new(child.stdout.take().expect("piped")).lines();
        Ok(Recogniser {
            child,
            lines,
            total: regions.len(),
            done: 0,
            python: python.to_path_buf(),
            _dir: dir,
        })
    }

    /// The next region heard; `None` once the recogniser has said everything.
    pub async fn next(&mut self) -> Result<Option<Heard>, String> {
        let Some(line) = self.lines.next_line().await.map_err(|e| e.to_string())? else {
            return Ok(None);
        };
        let words = serde_json::from_str::<RegionWords>(&line)
            .map_err(|e| format!("the recogniser printed {line:?}: {e}"))?;
        self.done += 1;
        Ok(Some(Heard {
            done: self.done,
            total: self.total,
            words,
        }))
    }

    /// Waits for the process to end: an error with its stderr (and a hint
    /// when PocketSphinx is missing) unless it exited cleanly.
    pub async fn finish(mut self) -> Result<(), String> {
        let status = self.child.wait().await.map_err(|e| e.to_string())?;
        if status.success() {
            return Ok(());
        }
        let mut err = String::new();
        if let Some(mut e) = self.child.stderr.take() {
            let _ = e.read_to_string(&mut err).await;
        }
        let hint = if err.contains("No module named 'pocketsphinx'") {
            format!(
                " (pocketsphinx is not installed in {}: pip install pocketsphinx==5.1.1)",
                self.python.display()
            )
        } else {
            String::new()
        };
        Err(format!("the recogniser failed{hint}: {}", err.trim()))
    }
}
