//! Reading a script: from a file or standard input, within the size limit,
//! as UTF-8 text. Failures are reported as diagnostics like any other.

use std::io::Read;
use std::path::Path;

use super::diag::{Diagnostic, Error};
use super::limits::MAX_SOURCE_BYTES;
use crate::span::Span;

/// A script's name (as reported) and text.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub name: String,
    pub text: String,
}

/// Why a script could not be read: the diagnostic, and the text to show it
/// against (empty when there is none; the lossy text when it is not UTF-8).
#[derive(Debug, Clone)]
pub struct LoadError {
    pub name: String,
    pub text: String,
    pub diagnostic: Diagnostic,
}

/// Reads `path`, or standard input when `path` is `-` (reported as
/// `<stdin>`).
pub fn load(path: &Path) -> Result<Loaded, Box<LoadError>> {
    let stdin = path.as_os_str() == "-";
    let name = if stdin {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    };
    let fail = |reason: String| {
        Box::new(LoadError {
            name: name.clone(),
            text: String::new(),
            diagnostic: Diagnostic::new(
                Error::Read {
                    path: name.clone(),
                    reason,
                },
                Span::default(),
            ),
        })
    };
    let mut bytes = Vec::new();
    // One byte past the limit tells a file at the limit from one beyond it.
    let limit = MAX_SOURCE_BYTES as u64 + 1;
    let read = if stdin {
        std::io::stdin().lock().take(limit).read_to_end(&mut bytes)
    } else {
        match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => return Err(fail("it is a directory".into())),
            Ok(_) => {}
            Err(e) => return Err(fail(io_reason(&e))),
        }
        std::fs::File::open(path).and_then(|f| f.take(limit).read_to_end(&mut bytes))
    };
    if let Err(e) = read {
        return Err(fail(io_reason(&e)));
    }
    from_bytes(name, bytes)
}

/// Checks size and encoding of bytes read from `name`.
pub fn from_bytes(name: String, bytes: Vec<u8>) -> Result<Loaded, Box<LoadError>> {
    if bytes.len() > MAX_SOURCE_BYTES {
        return Err(Box::new(LoadError {
            name,
            text: String::new(),
            diagnostic: Diagnostic::new(
                Error::TooLarge {
                    bytes: bytes.len(),
                    limit: MAX_SOURCE_BYTES,
                },
                Span::default(),
            ),
        }));
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Loaded { name, text }),
        Err(e) => {
            // The lossy text is the same as the original up to the first bad byte.
            let at = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let end = text[at..].chars().next().map_or(at, |c| at + c.len_utf8());
            Err(Box::new(LoadError {
                name,
                text,
                diagnostic: Diagnostic::new(Error::NotUtf8, Span::new(at, end)),
            }))
        }
    }
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => {
            let s = e.to_string();
            // "Is a directory (os error 21)" → "is a directory"
            let s = s.split(" (os error").next().unwrap_or(&s).to_string();
            let mut c = s.chars();
            match c.next() {
                Some(f) => f.to_lowercase().collect::<String>() + c.as_str(),
                None => s,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_utf8_is_located_at_the_first_bad_byte() {
        let e = from_bytes("x.task".into(), b"task t {\xff\n}".to_vec()).unwrap_err();
        assert_eq!(*e.diagnostic.error, Error::NotUtf8);
        assert_eq!(e.diagnostic.span.start, 8);
        assert!(e.text.is_char_boundary(e.diagnostic.span.end as usize));
    }

    #[test]
    fn scripts_beyond_the_limit_are_refused() {
        let e = from_bytes("x.task".into(), vec![b' '; MAX_SOURCE_BYTES + 1]).unwrap_err();
        assert!(matches!(*e.diagnostic.error, Error::TooLarge { .. }));
        assert!(from_bytes("x.task".into(), vec![b' '; MAX_SOURCE_BYTES]).is_ok());
    }

    #[test]
    fn missing_files_and_directories_say_so() {
        let e = load(Path::new("/no/such/file.task")).unwrap_err();
        assert!(
            matches!(&*e.diagnostic.error, Error::Read { reason, .. } if reason == "no such file")
        );
        let e = load(Path::new("/")).unwrap_err();
        assert!(
            matches!(&*e.diagnostic.error, Error::Read { reason, .. } if reason == "it is a directory")
        );
    }
}
