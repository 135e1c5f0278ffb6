//! Output files that are either whole or absent: every file is written to a temporary file in
//! its own folder and renamed over the target once complete (a killed run leaves the previous
//! file or none, never a truncated one), and an output folder is checked for writing before a run
//! spends time on its work.

use crate::error::{SimError, SimResult};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A temporary path beside `path` (same folder, so the rename is atomic).
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.tmp-{}-{k}", std::process::id()))
}

/// Write `path` through `write` into a temporary file, then rename it over `path`. On any error
/// the temporary file is removed and `path` is left as it was.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> SimResult<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 16, file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_data()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        SimError::io(path, e)
    })
}

/// A file being written in pieces (a streamed table): the data goes to a temporary file beside
/// `path`, which [`AtomicTarget::commit`] renames over `path` once complete; dropped without a
/// commit (an error, a panic), the temporary file is removed and `path` is left as it was.
#[derive(Debug)]
pub struct AtomicTarget {
    tmp: PathBuf,
    path: PathBuf,
    committed: bool,
}

impl AtomicTarget {
    /// Start writing `path`: the target and the buffered writer of its temporary file.
    pub fn create(path: &Path) -> SimResult<(AtomicTarget, BufWriter<File>)> {
        let tmp = temp_path(path);
        let file = File::create(&tmp).map_err(|e| SimError::io(path, e))?;
        Ok((
            AtomicTarget {
                tmp,
                path: path.to_path_buf(),
                committed: false,
            },
            BufWriter::with_capacity(1 << 16, file),
        ))
    }

    /// The file's final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flush `w` (the writer [`AtomicTarget::create`] gave), sync and rename over the target.
    pub fn commit(mut self, w: BufWriter<File>) -> SimResult<()> {
        let r = (|| {
            let file = w.into_inner().map_err(|e| e.into_error())?;
            file.sync_data()?;
            std::fs::rename(&self.tmp, &self.path)
        })();
        r.map_err(|e| SimError::io(&self.path, e))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for AtomicTarget {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// [`write_atomic`] of a text.
pub fn write_text(path: &Path, text: &str) -> SimResult<()> {
    write_atomic(path, |w| w.write_all(text.as_bytes()))
}

/// [`write_atomic`] of serializable rows as CSV (header from the first row's field names).
pub fn write_csv_rows<T: serde::Serialize>(path: &Path, rows: &[T]) -> SimResult<()> {
    let mut err: Option<csv::Error> = None;
    let r = write_atomic(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        for row in rows {
            if let Err(e) = c.serialize(row) {
                let msg = e.to_string();
                err = Some(e);
                return Err(std::io::Error::other(msg));
            }
        }
        c.flush()
    });
    match (r, err) {
        (_, Some(source)) => Err(SimError::Csv {
            path: path.to_path_buf(),
            source,
        }),
        (r, None) => r,
    }
}

/// Make `dir` (and its parents) and check that a file can be written in it, before the work.
pub fn prepare_dir(dir: &Path) -> SimResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| SimError::io(dir, e))?;
    let probe = temp_path(&dir.join("write-check"));
    File::create(&probe)
        .and_then(|mut f| f.write_all(b"x"))
        .map_err(|e| SimError::io(dir, e))?;
    std::fs::remove_file(&probe).map_err(|e| SimError::io(&probe, e))
}

/// Remove what a run owns in `dir` (files and folders by name) so that the folder holds exactly
/// that run: a re-run into the same folder leaves no stale output of an earlier one. Nothing
/// else in `dir` is touched.
pub fn clear_owned(dir: &Path, owned: &[&str]) -> SimResult<()> {
    for name in owned {
        let p = dir.join(name);
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(&p).map_err(|e| SimError::io(&p, e))?,
            Ok(_) => std::fs::remove_file(&p).map_err(|e| SimError::io(&p, e))?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(SimError::io(&p, e)),
        }
    }
    Ok(())
}

/// A name from an input file made safe as one file name: characters other than letters, digits,
/// `-`, `_` and `.` become `_`, a leading `.` too, and an empty result becomes `case`. A name is
/// never a path: `../x` and `/tmp/x` stay inside the output folder.
pub fn safe_file_stem(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.starts_with('.') {
        s.replace_range(0..1, "_");
    }
    if s.is_empty() {
        s = "case".into();
    }
    s.truncate(120);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hyflight-output-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A failed write leaves the old file whole and no temporary file behind.
    #[test]
    fn failed_write_keeps_the_old_file() {
        let d = tmpdir("atomic");
        let p = d.join("r.csv");
        write_text(&p, "old\n").unwrap();
        let e = write_atomic(&p, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("killed"))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old\n");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        write_text(&p, "new\n").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new\n");
    }

    /// A streamed file appears only on commit; an abandoned one leaves nothing.
    #[test]
    fn atomic_target_is_whole_or_absent() {
        let d = tmpdir("target");
        let p = d.join("samples.csv");
        let (t, mut w) = AtomicTarget::create(&p).unwrap();
        w.write_all(b"a,b\n").unwrap();
        assert!(!p.exists());
        t.commit(w).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a,b\n");
        let (t, mut w) = AtomicTarget::create(&p).unwrap();
        w.write_all(b"partial").unwrap();
        drop((t, w));
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a,b\n");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    }

    /// Names are never paths.
    #[test]
    fn names_are_never_paths() {
        assert_eq!(safe_file_stem("/tmp/x/PWNED"), "_tmp_x_PWNED");
        assert_eq!(safe_file_stem("../x"), "_._x");
        assert_eq!(safe_file_stem("sub/dir"), "sub_dir");
        assert_eq!(safe_file_stem("A;B"), "A_B");
        assert_eq!(safe_file_stem(""), "case");
        assert!(!safe_file_stem("..").contains('/'));
        assert!(!safe_file_stem("..").starts_with('.'));
    }

    /// Only what the run owns is cleared.
    #[test]
    fn clear_owned_removes_only_named_entries() {
        let d = tmpdir("clear");
        std::fs::create_dir_all(d.join("flights/old")).unwrap();
        std::fs::write(d.join("table1.csv"), "x").unwrap();
        std::fs::write(d.join("mine.txt"), "keep").unwrap();
        clear_owned(&d, &["flights", "table1.csv", "figures"]).unwrap();
        assert!(!d.join("flights").exists() && !d.join("table1.csv").exists());
        assert!(d.join("mine.txt").exists());
    }
}
