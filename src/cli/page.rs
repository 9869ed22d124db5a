//! Writing a page and its figures into a folder, each file whole or not at
//! all (a temporary file, then a rename).

use std::path::Path;

use duet::report::html::Rendered;

pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

/// Writes `page` as `dir/name` and each of its figures beside it.
pub fn write(dir: &Path, name: &str, page: &Rendered) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (file, svg) in &page.figures {
        write_atomic(&dir.join(file), svg)?;
    }
    write_atomic(&dir.join(name), &page.html)
}
