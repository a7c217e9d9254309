//! Output files written all-or-nothing: every file goes first to a hidden temporary beside its
//! final name, and only when all of them are written are they renamed into place. An error
//! part-way leaves the previous outputs untouched and removes the temporaries.

use std::path::{Path, PathBuf};

/// A set of files being written, committed together.
#[derive(Debug, Default)]
pub struct StagedFiles {
    /// (temporary, final) paths of the files written so far.
    staged: Vec<(PathBuf, PathBuf)>,
}

impl StagedFiles {
    /// An empty set.
    pub fn new() -> Self {
        StagedFiles::default()
    }

    /// Writes `contents` to a temporary for `path`, creating its folder if needed.
    pub fn write(&mut self, path: &Path, contents: &[u8]) -> std::io::Result<()> {
        let folder = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(folder)?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        let temporary = folder.join(format!(".{name}.partial"));
        std::fs::write(&temporary, contents)?;
        self.staged.push((temporary, path.to_path_buf()));
        Ok(())
    }

    /// Renames every temporary to its final name.
    pub fn commit(mut self) -> std::io::Result<()> {
        for (temporary, path) in std::mem::take(&mut self.staged) {
            std::fs::rename(&temporary, &path)?;
        }
        Ok(())
    }
}

impl Drop for StagedFiles {
    /// Removes the temporaries of an uncommitted set.
    fn drop(&mut self) {
        for (temporary, _) in &self.staged {
            let _ = std::fs::remove_file(temporary);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_appear_only_on_commit_and_vanish_on_drop() {
        let dir = std::env::temp_dir().join(format!("detector-staged-{}", std::process::id()));
        let a = dir.join("sub/a.txt");
        let mut staged = StagedFiles::new();
        staged.write(&a, b"hello").unwrap();
        assert!(!a.exists());
        staged.commit().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"hello");

        let b = dir.join("b.txt");
        let mut abandoned = StagedFiles::new();
        abandoned.write(&b, b"never").unwrap();
        drop(abandoned);
        assert!(!b.exists());
        assert!(!dir.join(".b.txt.partial").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
