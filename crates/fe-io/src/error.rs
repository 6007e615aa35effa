//! The crate's error type and reader warnings.

use std::fmt;

use fe_core::mesh::SourceLoc;

/// Everything that can go wrong reading or writing a file.
///
/// Every variant carries the [`SourceLoc`] (file and 1-based line) it refers
/// to and prints as ONE line `file:line: message`. A location with line 0
/// refers to the file as a whole (for example a file that cannot be opened).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InpError {
    /// The file (or an `*INCLUDE`d file) cannot be read or written.
    #[error("{loc}: cannot {action} '{path}': {source}")]
    Io {
        /// Where: the `*INCLUDE` line, or the file itself with line 0.
        loc: SourceLoc,
        /// `read` or `write`.
        action: &'static str,
        /// The path that failed.
        path: String,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The input is not text (invalid UTF-8, NUL or other control bytes).
    #[error("{loc}: not a text file: {message}")]
    NotText {
        /// Line of the first offending byte.
        loc: SourceLoc,
        /// What was found.
        message: String,
    },
    /// The file holds no model (no keywords, no nodes or no elements).
    #[error("{loc}: empty input: {message}")]
    Empty {
        /// Last line of the file.
        loc: SourceLoc,
        /// What is missing.
        message: String,
    },
    /// The file ends in the middle of something.
    #[error("{loc}: truncated input: {message}")]
    Truncated {
        /// Where the unfinished item starts.
        loc: SourceLoc,
        /// What is unfinished.
        message: String,
    },
    /// A malformed keyword or data line.
    #[error("{loc}: {message}")]
    Syntax {
        /// The line.
        loc: SourceLoc,
        /// What is wrong.
        message: String,
    },
    /// A field that should be a number is not one.
    #[error("{loc}: cannot read {what} from '{text}': expected {expected}")]
    Number {
        /// The line.
        loc: SourceLoc,
        /// Which quantity (e.g. "node 3 y coordinate").
        what: String,
        /// The offending text (sanitized, shortened).
        text: String,
        /// What was expected ("a real number", "a positive integer id").
        expected: &'static str,
    },
    /// A NaN or infinite value.
    #[error("{loc}: {what} is not finite ({value})")]
    NonFinite {
        /// The line.
        loc: SourceLoc,
        /// Which quantity.
        what: String,
        /// The value read.
        value: f64,
    },
    /// A physical parameter out of its admissible range.
    #[error("{loc}: non-physical {what} = {value}: must be {requirement}")]
    NonPhysical {
        /// The line.
        loc: SourceLoc,
        /// Which quantity.
        what: String,
        /// The value read.
        value: f64,
        /// The admissible range in words.
        requirement: String,
    },
    /// An element type the neutral mesh does not know.
    #[error("{loc}: unsupported element type '{name}' (supported: B31, B32, S8, S8R)")]
    UnsupportedElement {
        /// The `*ELEMENT` line.
        loc: SourceLoc,
        /// The type name as written.
        name: String,
    },
    /// A keyword option or feature the reader does not support.
    #[error("{loc}: {message}")]
    Unsupported {
        /// The line.
        loc: SourceLoc,
        /// What is unsupported.
        message: String,
    },
    /// An id or name defined twice.
    #[error("{loc}: duplicate {what} (first defined at {first})")]
    Duplicate {
        /// The second definition.
        loc: SourceLoc,
        /// What is duplicated ("node id 7").
        what: String,
        /// The first definition.
        first: SourceLoc,
    },
    /// A reference to a node, element, set, material or section that does not exist.
    #[error("{loc}: {message}")]
    MissingReference {
        /// The referencing line.
        loc: SourceLoc,
        /// What is missing.
        message: String,
    },
    /// A degenerate element (repeated or coincident nodes, zero length,
    /// orientation along the beam axis).
    #[error("{loc}: degenerate element {element}: {message}")]
    Degenerate {
        /// The element's line.
        loc: SourceLoc,
        /// Element id.
        element: u64,
        /// What is degenerate.
        message: String,
    },
    /// A mesh or field that cannot be written (invalid names, wrong field length, ...).
    #[error("{loc}: cannot write: {message}")]
    Write {
        /// The output file, line 0.
        loc: SourceLoc,
        /// What is wrong.
        message: String,
    },
}

impl InpError {
    /// Where the error is.
    pub fn loc(&self) -> &SourceLoc {
        match self {
            InpError::Io { loc, .. }
            | InpError::NotText { loc, .. }
            | InpError::Empty { loc, .. }
            | InpError::Truncated { loc, .. }
            | InpError::Syntax { loc, .. }
            | InpError::Number { loc, .. }
            | InpError::NonFinite { loc, .. }
            | InpError::NonPhysical { loc, .. }
            | InpError::UnsupportedElement { loc, .. }
            | InpError::Unsupported { loc, .. }
            | InpError::Duplicate { loc, .. }
            | InpError::MissingReference { loc, .. }
            | InpError::Degenerate { loc, .. }
            | InpError::Write { loc, .. } => loc,
        }
    }
}

/// A non-fatal remark of the reader (skipped keyword, ignored line, ...).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where.
    pub loc: SourceLoc,
    /// What was skipped or assumed.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: warning: {}", self.loc, self.message)
    }
}

/// Make user text safe to embed in a one-line message: control characters
/// escaped, at most 40 characters kept.
pub(crate) fn show(text: &str) -> String {
    const MAX: usize = 40;
    let mut out = String::new();
    for (n, c) in text.chars().enumerate() {
        if n == MAX {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn show_escapes_and_shortens() {
        assert_eq!(show("a\nb"), "a\\nb");
        let long = "x".repeat(100);
        assert_eq!(show(&long).chars().count(), 41);
    }

    #[test]
    fn errors_print_on_one_line_with_location() {
        let e = InpError::Syntax {
            loc: SourceLoc {
                file: "a.inp".into(),
                line: 7,
            },
            message: "bad".into(),
        };
        assert_eq!(e.to_string(), "a.inp:7: bad");
        assert_eq!(e.loc().line, 7);
    }
}
