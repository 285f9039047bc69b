//! A job's settings, read from its `config` and checked against their
//! documented ranges: once at the door (`POST /jobs` answers 400 naming the
//! field) and again when the job starts (a job queued by an older server).
//! A value outside its range is refused, never clamped, so what a job ran
//! with is what its config says.

use serde::de::DeserializeOwned;
use std::fmt::Display;

/// The largest `config` a job may carry, as JSON text.
pub const MAX_CONFIG_BYTES: usize = 64 * 1024;
/// The most jobs that may wait in the queue; `POST /jobs` answers 429 past it.
pub const MAX_QUEUED: i64 = 1_000;
/// The most demonstrations a job's `demonstration_ids` may list.
pub const MAX_SELECTED: usize = 10_000;

/// A job kind's settings.
pub(crate) trait Settings: DeserializeOwned {
    /// The first setting outside its range, as "field: what it must be".
    fn check(&self) -> Result<(), String>;
}

/// Reads and checks `config` (`null` is `{}`: every setting at its default).
pub(crate) fn read<T: Settings>(config: &serde_json::Value) -> Result<T, String> {
    let size = serde_json::to_string(config).map_or(usize::MAX, |s| s.len());
    if size > MAX_CONFIG_BYTES {
        return Err(format!(
            "config is {size} bytes of JSON; at most {MAX_CONFIG_BYTES} are taken"
        ));
    }
    let value = match config {
        serde_json::Value::Null => serde_json::json!({}),
        v => v.clone(),
    };
    let settings: T = serde_path_to_error::deserialize(value).map_err(|e| {
        let inner = e.inner().to_string();
        let path = e.path().to_string();
        // Name the setting: the path to a mistyped value, the name of an unknown one.
        let named = inner
            .strip_prefix("unknown field `")
            .or_else(|| inner.strip_prefix("missing field `"));
        let field = match named {
            Some(rest) => rest.split('`').next().unwrap_or_default().to_string(),
            None if path != "." => path,
            None => String::new(),
        };
        if field.is_empty() {
            format!("bad job config: {inner}")
        } else {
            format!("config.{field}: {inner}")
        }
    })?;
    settings.check()?;
    Ok(settings)
}

/// `field` (when given) must lie in `lo..=hi`.
pub(crate) fn range<T: PartialOrd + Display + Copy>(
    field: &str,
    value: Option<T>,
    lo: T,
    hi: T,
) -> Result<(), String> {
    match value {
        // Written so that NaN fails too.
        Some(v) if !(lo <= v && v <= hi) => Err(format!(
            "config.{field} must be between {lo} and {hi} (got {v})"
        )),
        _ => Ok(()),
    }
}

/// A selection of demonstrations must be short enough to look up.
pub(crate) fn selection(ids: &Option<Vec<String>>) -> Result<(), String> {
    match ids {
        Some(ids) if ids.len() > MAX_SELECTED => Err(format!(
            "config.demonstration_ids lists {} demonstrations; at most {MAX_SELECTED}",
            ids.len()
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Example {
        beam: Option<usize>,
        lambda: Option<f64>,
    }

    impl Settings for Example {
        fn check(&self) -> Result<(), String> {
            range("beam", self.beam, 1, 16)?;
            range("lambda", self.lambda, 0.0, 1.0)
        }
    }

    #[test]
    fn out_of_range_unknown_and_oversized_settings_are_refused() {
        assert!(read::<Example>(&serde_json::Value::Null).is_ok());
        assert!(read::<Example>(&serde_json::json!({"beam": 16, "lambda": 0.0})).is_ok());
        let e = read::<Example>(&serde_json::json!({"beam": 1000000})).unwrap_err();
        assert_eq!(e, "config.beam must be between 1 and 16 (got 1000000)");
        let e = read::<Example>(&serde_json::json!({"lambda": -0.5})).unwrap_err();
        assert!(e.starts_with("config.lambda"), "{e}");
        let e = read::<Example>(&serde_json::json!({"beams": 2})).unwrap_err();
        assert!(e.starts_with("config.beams: unknown field `beams`"), "{e}");
        let e = read::<Example>(&serde_json::json!({"beam": "wide"})).unwrap_err();
        assert!(e.starts_with("config.beam: invalid type"), "{e}");

        let big = serde_json::json!({"pad": "x".repeat(MAX_CONFIG_BYTES)});
        assert!(read::<Example>(&big).unwrap_err().contains("at most"));
        assert!(range("x", Some(f64::NAN), 0.0, 1.0).is_err());
    }
}
