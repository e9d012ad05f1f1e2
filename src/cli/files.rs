//! The CLI's file side: reading inputs within the shared limits, finding a map's background
//! image without letting a shared map file read arbitrary paths, and writing to stdout.

use bppt::limits::{self, MAX_BACKGROUND_BYTES, MAX_INPUT_BYTES};
use bppt::world::map::Map;
use std::io::{Read, Write};
use std::path::{Component, Path};

/// The bytes of a regular file the user named, at most `limit` of them. Anything else is
/// refused before it is opened: opening a FIFO blocks until someone writes to it, and a
/// device such as `/dev/zero` never ends.
pub fn read_limited(path: &str, limit: u64) -> Result<Vec<u8>, String> {
    let cannot = |e: std::io::Error| format!("cannot read {path}: {e}");
    regular_file(path)?;
    let file = std::fs::File::open(path).map_err(cannot)?;
    // Checked again on what was opened: the path may have been replaced in between.
    let meta = file.metadata().map_err(cannot)?;
    if !meta.is_file() {
        return Err(not_regular(path, &meta));
    }
    let too_big = |n: u64| {
        limits::check(&format!("{path}'s size"), n as f64, limit as f64, " bytes")
            .map_err(|e| e.to_string())
    };
    too_big(meta.len())?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    too_big(bytes.len() as u64)?;
    Ok(bytes)
}

/// `Ok` when `path` names a regular file (after following links), else why not.
pub fn regular_file(path: &str) -> Result<(), String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    if meta.is_file() {
        Ok(())
    } else {
        Err(not_regular(path, &meta))
    }
}

fn not_regular(path: &str, meta: &std::fs::Metadata) -> String {
    let kind = if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file (a pipe, a device or a socket)"
    };
    format!("cannot read {path}: it is {kind}")
}

/// A text file the user named, within [`MAX_INPUT_BYTES`].
pub fn read_text(path: &str) -> Result<String, String> {
    String::from_utf8(read_bytes(path)?)
        .map_err(|e| format!("cannot read {path}: not UTF-8 text ({e})"))
}

/// A file the user named, within [`MAX_INPUT_BYTES`].
pub fn read_bytes(path: &str) -> Result<Vec<u8>, String> {
    read_limited(path, MAX_INPUT_BYTES)
}

/// The map's background image bytes: `given` (a file the user passed with `--background`)
/// as it is, else the map's `background.image` resolved in the map file's folder. A map is
/// data people share, so its image must be a relative path that stays in that folder and a
/// regular file under [`MAX_BACKGROUND_BYTES`]. `None` when there is nothing to draw
/// (no background, a `data:` URL, or a missing file, which is reported on stderr).
pub fn background_bytes(
    map: &Map,
    map_path: &str,
    given: Option<&str>,
) -> Result<Option<Vec<u8>>, String> {
    if let Some(p) = given {
        return read_limited(p, MAX_BACKGROUND_BYTES).map(Some);
    }
    let Some(b) = &map.background else {
        return Ok(None);
    };
    if b.image.starts_with("data:") {
        return Ok(None);
    }
    let refuse = |why: &str| {
        Err(format!(
            "{map_path}: background.image '{}' {why} (pass --background FILE to draw a file of your choice)",
            b.image.escape_debug()
        ))
    };
    let rel = Path::new(&b.image);
    let inside = rel
        .components()
        .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
    if b.image.is_empty() || !inside {
        return refuse("must be a file in the map's folder (a relative path without '..')");
    }
    let dir = match Path::new(map_path).parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let file = dir.join(rel);
    let meta = match std::fs::metadata(&file) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            eprintln!(
                "bppt: {map_path}: background {} not found; drawn without it",
                file.display()
            );
            return Ok(None);
        }
        Err(e) => return Err(format!("cannot read {}: {e}", file.display())),
    };
    if !meta.is_file() {
        return refuse("is not a regular file");
    }
    // A symbolic link inside the folder may still point out of it.
    let real = |p: &Path| std::fs::canonicalize(p).map_err(|e| format!("{}: {e}", p.display()));
    if !real(&file)?.starts_with(real(dir)?) {
        return refuse("leads out of the map's folder");
    }
    read_limited(&file.to_string_lossy(), MAX_BACKGROUND_BYTES).map(Some)
}

/// Writes all of `bytes` to stdout; a closed reader (`| head`) is not an error.
pub fn write_stdout(bytes: &[u8]) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write the output: {e}"))
        }
        _ => Ok(()),
    }
}

/// `Ok` when `path` may be written as an output: it does not exist yet, or it is a regular
/// file (after following links). A FIFO would block the write until someone reads it, and
/// a device (`/dev/sda`, `/dev/zero`) is no place for a map or a report; checked before
/// any work, so a long run is not lost on a bad output path.
pub fn output_file(path: &str) -> Result<(), String> {
    let refuse = |kind: &str| {
        Err(format!(
            "cannot write {}: it is {kind} (name a new or a regular file)",
            path.escape_debug()
        ))
    };
    match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() => Ok(()),
        Ok(meta) if meta.is_dir() => refuse("a directory"),
        Ok(_) => refuse("not a regular file (a pipe, a device or a socket)"),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(format!("cannot write {}: {e}", path.escape_debug())),
    }
}

/// Writes `bytes` to the file `path`, which must be new or a regular file
/// ([`output_file`]).
pub fn write_file(path: &str, bytes: &[u8]) -> Result<(), String> {
    output_file(path)?;
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.escape_debug()))
}
