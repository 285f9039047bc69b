//! Verb frames: a verb with role-labelled arguments, the unit of language the
//! AoG paper aligns to state changes (`FOLD [PART: left sleeve] [POSITION: middle]`).
//!
//! The text form is the one the paper prints and the studio shows: an upper-case
//! verb followed by zero or more `[ROLE: value]` groups. [`VerbFrame::parse`] and
//! `Display` round-trip it.

use serde::{Deserialize, Serialize};
use std::fmt;

/// One semantic role of a frame, e.g. `PART` = `left sleeve`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FrameArg {
    pub role: String,
    pub value: String,
}

/// A verb and its role-labelled arguments, in the order they were given.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct VerbFrame {
    pub verb: String,
    pub args: Vec<FrameArg>,
}

/// Why a verb-frame text did not parse; `column` counts characters from 1.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VerbFrameError {
    pub column: usize,
    pub message: String,
}

impl fmt::Display for VerbFrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "column {}: {}", self.column, self.message)
    }
}

impl std::error::Error for VerbFrameError {}

impl VerbFrame {
    /// Parses `VERB [ROLE: value] [ROLE: value] …`. Verbs and roles are upper-cased;
    /// values are trimmed and kept as written.
    pub fn parse(text: &str) -> Result<Self, VerbFrameError> {
        let chars: Vec<char> = text.chars().collect();
        let err = |i: usize, m: &str| VerbFrameError {
            column: i + 1,
            message: m.to_string(),
        };
        let mut i = 0;
        let skip_ws = |i: &mut usize| {
            while *i < chars.len() && chars[*i].is_whitespace() {
                *i += 1;
            }
        };
        skip_ws(&mut i);
        let start = i;
        while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_' || chars[i] == '-')
        {
            i += 1;
        }
        if i == start {
            return Err(err(i, "expected a verb"));
        }
        let verb: String = chars[start..i].iter().collect::<String>().to_uppercase();
        let mut args = Vec::new();
        loop {
            skip_ws(&mut i);
            if i == chars.len() {
                break;
            }
            if chars[i] != '[' {
                return Err(err(i, "expected '[' to start an argument"));
            }
            let open = i;
            i += 1;
            let close = chars[i..]
                .iter()
                .position(|&c| c == ']')
                .map(|p| p + i)
                .ok_or_else(|| err(open, "unclosed '['"))?;
            let inner: String = chars[i..close].iter().collect();
            let (role, value) = inner
                .split_once(':')
                .ok_or_else(|| err(i, "expected 'ROLE: value' inside brackets"))?;
            let (role, value) = (role.trim(), value.trim());
            if role.is_empty() || !role.chars().all(|c| c.is_alphanumeric() || c == '_') {
                return Err(err(i, "a role is one word, e.g. PART"));
            }
            if value.is_empty() {
                return Err(err(close, "an argument needs a value"));
            }
            args.push(FrameArg {
                role: role.to_uppercase(),
                value: value.to_string(),
            });
            i = close + 1;
        }
        Ok(VerbFrame { verb, args })
    }

    /// The value of the first argument with this role, if any.
    pub fn arg(&self, role: &str) -> Option<&str> {
        self.args
            .iter()
            .find(|a| a.role.eq_ignore_ascii_case(role))
            .map(|a| a.value.as_str())
    }
}

impl fmt::Display for VerbFrame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.verb)?;
        for a in &self.args {
            write!(f, " [{}: {}]", a.role, a.value)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_papers_example_and_prints_it_back() {
        let f = VerbFrame::parse("fold [part: left sleeve] [POSITION:  middle ]").unwrap();
        assert_eq!(f.verb, "FOLD");
        assert_eq!(f.arg("part"), Some("left sleeve"));
        assert_eq!(f.arg("POSITION"), Some("middle"));
        assert_eq!(f.to_string(), "FOLD [PART: left sleeve] [POSITION: middle]");
        assert_eq!(VerbFrame::parse(&f.to_string()).unwrap(), f);
    }

    #[test]
    fn a_bare_verb_is_a_frame() {
        let f = VerbFrame::parse("  FLATTEN ").unwrap();
        assert_eq!(f.verb, "FLATTEN");
        assert!(f.args.is_empty());
    }

    #[test]
    fn errors_name_the_column() {
        assert_eq!(VerbFrame::parse("").unwrap_err().column, 1);
        let e = VerbFrame::parse("FOLD [PART left]").unwrap_err();
        assert_eq!(e.column, 7);
        let e = VerbFrame::parse("FOLD [PART: left").unwrap_err();
        assert_eq!((e.column, e.message.as_str()), (6, "unclosed '['"));
        let e = VerbFrame::parse("FOLD x").unwrap_err();
        assert_eq!(e.column, 6);
        assert!(VerbFrame::parse("FOLD [PART: ]").is_err());
    }

    #[test]
    fn serialises_as_verb_and_args() {
        let f = VerbFrame::parse("FOLD [PART: sleeve]").unwrap();
        let json = serde_json::to_value(&f).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"verb": "FOLD", "args": [{"role": "PART", "value": "sleeve"}]})
        );
    }
}
