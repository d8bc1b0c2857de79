//! JSON paths (`strokes[3].points[17][2]`) built without allocating until an error needs one.

use crate::error::ImportError;
use serde_json::{Map, Value};
use std::fmt;

/// One step from the document root to a value.
#[derive(Clone, Copy)]
enum Step<'a> {
    Root,
    Key(&'a str),
    Index(usize),
}

/// A path into a JSON document, as a linked list on the stack.
#[derive(Clone, Copy)]
pub struct JPath<'a> {
    parent: Option<&'a JPath<'a>>,
    step: Step<'a>,
}

impl<'a> JPath<'a> {
    /// The document itself.
    pub const ROOT: JPath<'static> = JPath { parent: None, step: Step::Root };

    /// The member `key` of this object.
    #[must_use]
    pub fn key(&'a self, key: &'a str) -> JPath<'a> {
        JPath { parent: Some(self), step: Step::Key(key) }
    }

    /// Element `i` of this array.
    #[must_use]
    pub fn index(&'a self, i: usize) -> JPath<'a> {
        JPath { parent: Some(self), step: Step::Index(i) }
    }

    /// An error at this path.
    pub fn error(&self, message: impl Into<String>) -> ImportError {
        ImportError::Json { path: self.to_string(), message: message.into() }
    }

    /// This value as an object.
    pub fn object<'v>(&self, v: &'v Value) -> Result<&'v Map<String, Value>, ImportError> {
        v.as_object().ok_or_else(|| self.expected("an object", v))
    }

    /// This value as an array.
    pub fn array<'v>(&self, v: &'v Value) -> Result<&'v [Value], ImportError> {
        v.as_array().map(Vec::as_slice).ok_or_else(|| self.expected("an array", v))
    }

    /// This value as a number.
    pub fn number(&self, v: &Value) -> Result<f64, ImportError> {
        v.as_f64().ok_or_else(|| self.expected("a number", v))
    }

    /// This value as a string.
    pub fn string<'v>(&self, v: &'v Value) -> Result<&'v str, ImportError> {
        v.as_str().ok_or_else(|| self.expected("a string", v))
    }

    /// "expected X, found Y".
    pub fn expected(&self, what: &str, found: &Value) -> ImportError {
        let kind = match found {
            Value::Null => "null",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::Array(_) => "an array",
            Value::Object(_) => "an object",
        };
        self.error(format!("expected {what}, found {kind}"))
    }
}

impl fmt::Display for JPath<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Some(parent) = self.parent else { return f.write_str("(document)") };
        if parent.parent.is_some() {
            parent.fmt(f)?;
        }
        match self.step {
            Step::Root => Ok(()),
            // Top-level members read `strokes`, not `.strokes`.
            Step::Key(k) if parent.parent.is_none() => f.write_str(k),
            Step::Key(k) => write!(f, ".{k}"),
            Step::Index(i) => write!(f, "[{i}]"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_read_like_the_contract() {
        let root = JPath::ROOT;
        let strokes = root.key("strokes");
        let s3 = strokes.index(3);
        let pts = s3.key("points");
        let p = pts.index(17);
        let t = p.index(2);
        assert_eq!(t.to_string(), "strokes[3].points[17][2]");
        assert_eq!(root.to_string(), "(document)");
        let err = t.number(&Value::String("x".into())).unwrap_err();
        assert_eq!(err.to_string(), "strokes[3].points[17][2]: expected a number, found a string");
    }
}
