//! One version of one document, worked out once when it arrives: the check
//! `duet check` makes (with the robot of its `robot` line, read relative to
//! the document's file), the index of its tokens, and the declarations as
//! Level I resolved them, for the values hovers show.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::index::Index;
use super::text::Lines;
use crate::lang::consteval::{Binding, Names, Value};
use crate::lang::diag::{At, Error};
use crate::lang::geometry::Rect;
use crate::lang::limits::MAX_SOURCE_BYTES;
use crate::lang::{Context, check, robot_line, source, syntax};
use crate::program::{Fixture, FixtureShape, Object, Program};
use crate::report::Finding;
use crate::robot::Robot;

/// A document's text and everything read from it.
pub struct Analysis {
    pub text: String,
    pub lines: Lines,
    pub index: Index,
    pub scene: Scene,
    /// The checked program, when the script has no errors.
    pub program: Option<Arc<Program>>,
    pub robot: Arc<Robot>,
    /// The findings of `duet check`, in its order.
    pub findings: Vec<Finding>,
}

/// The declarations of a script as Level I resolved them.
#[derive(Default)]
pub struct Scene {
    names: Names,
    objects: Vec<Option<Object>>,
    fixtures: Vec<Option<Fixture>>,
    rects: Vec<Option<Rect>>,
}

/// What a declared name stands for, resolved.
pub enum Resolved<'a> {
    Value(&'a Value),
    Object(&'a Object),
    Fixture(&'a Fixture),
    /// Its declaration has errors, or it is used before it.
    Unknown,
}

impl Scene {
    pub fn resolved(&self, name: &str) -> Resolved<'_> {
        match self.names.get(name).map(|e| &e.binding) {
            Some(Binding::Value(v)) => Resolved::Value(v),
            Some(Binding::Object(id)) => match self.objects.get(*id) {
                Some(Some(o)) => Resolved::Object(o),
                _ => Resolved::Unknown,
            },
            Some(Binding::Fixture(id)) => match self.fixtures.get(*id) {
                Some(Some(f)) => Resolved::Fixture(f),
                _ => Resolved::Unknown,
            },
            _ => Resolved::Unknown,
        }
    }

    /// The point `member` of the object or fixture `base` where the script
    /// starts, and the members it has.
    pub fn member(
        &self,
        base: &str,
        member: &str,
    ) -> (Option<crate::program::Vec2>, &'static [&'static str]) {
        use crate::lang::geometry::{HOLE_POINTS, RECT_POINTS, fixture_point, rect_point};
        match self.names.get(base).map(|e| &e.binding) {
            Some(Binding::Object(id)) => {
                let rect = self.rects.get(*id).copied().flatten();
                (rect.and_then(|r| rect_point(&r, member)), RECT_POINTS)
            }
            Some(Binding::Fixture(id)) => match self.fixtures.get(*id) {
                Some(Some(f)) => {
                    let valid = match f.shape {
                        FixtureShape::Box { .. } => RECT_POINTS,
                        FixtureShape::Hole { .. } => HOLE_POINTS,
                    };
                    (fixture_point(&f.shape, member), valid)
                }
                _ => (None, RECT_POINTS),
            },
            _ => (None, &[]),
        }
    }
}

/// Where a document's `robot` line is read from.
#[derive(Debug, Clone)]
pub enum Folder {
    /// A saved file's folder: robot files are read from inside it, as
    /// `duet check` reads them.
    Of(PathBuf),
    /// The document is not a file (an unsaved buffer): no robot file is read.
    None,
}

/// Checks and indexes `text`.
pub fn analyze(text: String, folder: &Folder) -> Analysis {
    // Beyond the language's size limit, as `duet check` reads a file.
    if text.len() > MAX_SOURCE_BYTES {
        let refused = source::from_bytes(String::new(), text.as_bytes().to_vec());
        let findings = match refused {
            Err(e) => vec![Finding::from(&e.diagnostic)],
            Ok(_) => Vec::new(),
        };
        return Analysis {
            lines: Lines::new(&text),
            text,
            index: Index::default(),
            scene: Scene::default(),
            program: None,
            robot: Arc::new(Robot::dual_planar()),
            findings,
        };
    }
    let with_robot = match folder {
        Folder::Of(dir) => robot_line::check_in(&text, dir, dir),
        Folder::None => {
            let checked = check::check_with(&text, |line, span| match line {
                None => Ok(Context::default()),
                Some(p) => Err(Error::RobotFile {
                    path: p.to_string(),
                    reason: "the script is not saved in a folder to read it from".into(),
                }
                .at(span)),
            });
            robot_line::WithRobot {
                checked,
                robot: Robot::dual_planar(),
                robot_error: None,
            }
        }
    };
    let parsed = syntax::parse(&text);
    let index = Index::of(&parsed.script);
    let scene = {
        let world = crate::lang::resolve::resolve(&parsed.script, &mut Vec::new());
        Scene {
            names: world.names.clone(),
            rects: world.rects(),
            objects: world.objects,
            fixtures: world.fixtures,
        }
    };
    Analysis {
        lines: Lines::new(&text),
        text,
        index,
        scene,
        findings: crate::report::finding::of_lang(&with_robot.checked.diagnostics),
        program: with_robot.checked.program.map(Arc::new),
        robot: Arc::new(with_robot.robot),
    }
}

/// The folder of a `file:` URI's path, or [`Folder::None`].
pub fn folder_of(uri: &str) -> Folder {
    match file_path(uri) {
        Some(path) => match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => Folder::Of(dir.to_path_buf()),
            _ => Folder::None,
        },
        None => Folder::None,
    }
}

/// The path of a `file:` URI (`file:///home/x/a%20b.task`), percent-decoded.
pub fn file_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file://")?;
    // `file://localhost/x` names the same file as `file:///x`.
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    if !rest.starts_with('/') {
        return None;
    }
    let rest = rest.split(['?', '#']).next().unwrap_or(rest);
    let bytes = percent_decode(rest)?;
    let text = String::from_utf8(bytes).ok()?;
    // `/C:/x` on Windows is `C:/x`.
    let text = if cfg!(windows) && text.as_bytes().get(2) == Some(&b':') {
        text[1..].to_string()
    } else {
        text
    };
    Some(Path::new(&text).to_path_buf())
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_paths_and_others_none() {
        assert_eq!(
            file_path("file:///home/a%20b/x%C3%A4.task"),
            Some(PathBuf::from("/home/a b/xä.task"))
        );
        assert_eq!(
            file_path("file://localhost/t/x.task"),
            Some(PathBuf::from("/t/x.task"))
        );
        assert_eq!(file_path("untitled:Untitled-1"), None);
        assert_eq!(file_path("file:///bad%zz"), None);
        assert!(matches!(folder_of("file:///t/x.task"), Folder::Of(d) if d == Path::new("/t")));
        assert!(matches!(folder_of("untitled:1"), Folder::None));
    }
}
