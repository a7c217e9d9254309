//! A command's output folder, written all-or-nothing.
//!
//! Every file goes into a fresh temporary folder beside the target, `.NAME.tmp-PID-N`, created
//! exclusively (`mkdir`, never through an existing name; files are created with `O_EXCL`, so
//! a planted symbolic link is never followed). [`OutputDir::commit`] writes the marker
//! [`MARKER`] listing the files, syncs them, and puts the folder in place by one rename: onto
//! an absent or empty target with `RENAME_NOREPLACE` semantics, onto an earlier output of the
//! tool by exchanging the two (`renameat2(RENAME_EXCHANGE)`) and removing the old one. On any
//! error, and when an uncommitted [`OutputDir`] is dropped, the temporary folder (and any
//! parent folder this created) is removed: nothing new is visible.
//!
//! A target that holds anything the tool did not write (a name not in its marker, a folder or
//! link where the tool wrote a file) is refused, never deleted.
//!
//! A single file that the user names outside any output folder (`detector run --log FILE`) is
//! an [`OutputFile`]: written the same way into a temporary file beside it, put in place by
//! one rename, and removed on an error or a signal.
//!
//! The temporary folders of the process are listed in one registry, so that a signal's handler
//! can remove them ([`abandon_all`]: the `detector` program does on SIGINT and SIGTERM) and
//! no output is created, filled or put in place meanwhile. A temporary folder left beside the
//! target by a process killed outright (SIGKILL) is reported by the next [`OutputDir::new`] of
//! the same target ([`OutputDir::leftovers`]), never deleted: whether its process is gone
//! cannot be told for sure from its name.

use std::io::{Read as _, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The marker file the tool writes into every output folder: a comment line, then the path of
/// every file it wrote there, one per line, relative to the folder.
pub const MARKER: &str = ".symdyn-output";

/// The first line of a marker.
const MARKER_HEADER: &str =
    "# Written by the symdyn `detector`; replaced whole by the next command writing here.";

/// The largest marker read \[bytes\].
const MAX_MARKER_BYTES: u64 = 1 << 20;

/// Numbers the temporary folders of this process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary folders (and files, of an [`OutputFile`]) of this process that exist, with
/// the parent folders each created.
/// Every step that creates, fills the folder structure of, renames or removes one holds its
/// lock, so that [`abandon_all`] never races with it.
static LIVE: Mutex<Vec<Live>> = Mutex::new(Vec::new());

/// One temporary folder (or file) of the process.
#[derive(Debug)]
struct Live {
    /// The folder or file.
    temporary: PathBuf,
    /// The parent folders of its target it created, outermost first.
    parents: Vec<PathBuf>,
}

/// The registry, locked (a panic elsewhere does not stop the cleanup).
fn live() -> MutexGuard<'static, Vec<Live>> {
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Removes `live`'s folder (or file) and then the parents it created, innermost first, if they
/// are empty.
fn remove(live: &Live) {
    if std::fs::remove_dir_all(&live.temporary).is_err() {
        let _ = std::fs::remove_file(&live.temporary);
    }
    for parent in live.parents.iter().rev() {
        let _ = std::fs::remove_dir(parent);
    }
}

/// Every output of the process held back: no folder is created, filled or put in place while
/// it lives. See [`abandon_all`].
#[derive(Debug)]
#[must_use = "the outputs are held back only while this lives: end the process first"]
pub struct Abandoned {
    _held: MutexGuard<'static, Vec<Live>>,
}

/// Removes the temporary folder of every output of the process that is not yet in place, and
/// the parent folders they created, then holds every output back (the next step of one waits
/// for the returned guard, and a folder removed is never filled again): for a process ending
/// on a signal, which exits while it holds the guard. An output being put in place when it is
/// called is first put in place whole.
pub fn abandon_all() -> Abandoned {
    let mut held = live();
    for live in held.drain(..) {
        remove(&live);
    }
    Abandoned { _held: held }
}

/// An output folder could not be used or written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The target cannot be replaced: it is a file, a link, or holds what the tool did not
    /// write.
    #[error("`{path}`: {why}; nothing was written")]
    Refused {
        /// The target, or the entry within it that is in the way.
        path: String,
        /// Why.
        why: String,
    },
    /// A file or folder could not be written or put in place.
    #[error("cannot write `{path}`: {source}; nothing was written")]
    Io {
        /// The final path of what was being written.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn refused(path: &Path, why: impl Into<String>) -> OutputError {
    OutputError::Refused {
        path: path.display().to_string(),
        why: why.into(),
    }
}

/// A folder of outputs being written; see the [module](self) documentation.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    /// The temporary folder, once the first file is written (in [`LIVE`] until removed or put
    /// in place).
    temporary: Option<PathBuf>,
    /// The files written, relative to the folder.
    written: Vec<String>,
    /// Temporary folders of other processes found beside the target.
    leftovers: Vec<PathBuf>,
}

impl OutputDir {
    /// An output folder for `target`, checked now so that a command fails before its work
    /// rather than after it: `target` must be absent, an empty folder or an earlier output
    /// folder of the tool. Nothing is created until the first [`write`](Self::write).
    pub fn new(target: &Path) -> Result<OutputDir, OutputError> {
        if target.file_name().is_none() {
            return Err(refused(target, "not a folder name"));
        }
        check_target(target)?;
        Ok(OutputDir {
            target: target.to_path_buf(),
            temporary: None,
            written: Vec::new(),
            leftovers: leftovers(target, true),
        })
    }

    /// The target folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary folders of other outputs to the same target that were found beside it
    /// when this was made, `.NAME.tmp-PID-N` (and `.NAME.tmp-PID-N.old`), but for this
    /// process's own: left by a process killed outright (SIGKILL) before it finished, or being
    /// written by one that still runs. They are never deleted here; the `detector` program
    /// warns of them.
    pub fn leftovers(&self) -> &[PathBuf] {
        &self.leftovers
    }

    /// Writes `contents` to `relative` (a path of plain names below the folder).
    pub fn write(&mut self, relative: &Path, contents: &[u8]) -> Result<(), OutputError> {
        self.write_with(relative, |file| file.write_all(contents))
    }

    /// Creates `relative` and lets `fill` write it, then syncs it to disk; an error of `fill`
    /// (a full disk) fails the whole folder.
    pub fn write_with(
        &mut self,
        relative: &Path,
        fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<(), OutputError> {
        let final_path = self.target.join(relative);
        let name = plain_relative(relative).ok_or_else(|| {
            refused(
                &final_path,
                "an output must be a plain path below the folder",
            )
        })?;
        if name == MARKER || self.written.contains(&name) {
            return Err(refused(&final_path, "written twice"));
        }
        let temporary = self.temporary()?;
        let path = temporary.join(relative);
        let mut file = {
            let registry = live();
            if !registry.iter().any(|l| l.temporary == temporary) {
                return Err(io_error(&final_path)(abandoned()));
            }
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(io_error(&final_path))?;
            }
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
                .map_err(io_error(&final_path))?
        };
        fill(&mut file)
            .and_then(|()| file.sync_all())
            .map_err(io_error(&final_path))?;
        self.written.push(name);
        Ok(())
    }

    /// The temporary folder, created on first use beside the target (and registered, with the
    /// parent folders it needed, in [`LIVE`]).
    fn temporary(&mut self) -> Result<PathBuf, OutputError> {
        if let Some(temporary) = &self.temporary {
            return Ok(temporary.clone());
        }
        let (temporary, ()) =
            create_temporary(&self.target, |candidate| std::fs::create_dir(candidate))?;
        self.temporary = Some(temporary.clone());
        Ok(temporary)
    }

    /// Writes the marker and puts the folder in place (see the [module](self) documentation).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let mut marker = format!("{MARKER_HEADER}\n");
        for name in &self.written {
            marker.push_str(name);
            marker.push('\n');
        }
        let temporary = self.temporary()?;
        let marker_path = temporary.join(MARKER);
        let target = self.target.clone();
        let mut registry = live();
        let Some(index) = registry.iter().position(|l| l.temporary == temporary) else {
            return Err(io_error(&target)(abandoned()));
        };
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&marker_path)
            .and_then(|mut file| {
                file.write_all(marker.as_bytes())?;
                file.sync_all()
            })
            .map_err(io_error(&target.join(MARKER)))?;
        match check_target(&target)? {
            Existing::Absent | Existing::Empty => {
                rename_no_replace(&temporary, &target).map_err(io_error(&target))?;
                registry.remove(index);
                self.temporary = None;
            }
            Existing::Output => {
                exchange(&temporary, &target).map_err(io_error(&target))?;
                // The temporary name now holds the earlier output, removed on drop.
                registry[index].parents.clear();
            }
        }
        Ok(())
    }
}

/// Why an output can no longer be written: its temporary folder was removed by
/// [`abandon_all`].
fn abandoned() -> std::io::Error {
    std::io::Error::other("the output was abandoned (the program is ending on a signal)")
}

impl Drop for OutputDir {
    /// Removes the temporary folder and the parents this created (if still empty), unless
    /// [`abandon_all`] already did.
    fn drop(&mut self) {
        if let Some(temporary) = &self.temporary {
            let mut registry = live();
            if let Some(index) = registry.iter().position(|l| &l.temporary == temporary) {
                remove(&registry.remove(index));
            }
        }
    }
}

/// One file written all-or-nothing at a path the user names, outside any output folder
/// (`detector run --log FILE`).
///
/// [`new`](Self::new) checks the path before any work: it must be absent or, with `replace`,
/// a regular file; a symbolic link, a folder, a named pipe or any other special file is
/// refused, and so is an existing file without `replace` (a file the user has is not
/// overwritten unasked). [`write_with`](Self::write_with) writes the contents into a fresh
/// temporary file beside it, `.NAME.tmp-PID-N`, created with `O_EXCL` (a planted link is
/// never followed) and synced; [`commit`](Self::commit) checks the path again and puts the file
/// in place by one rename: onto an absent path with `RENAME_NOREPLACE` semantics, onto an
/// existing regular file by replacing it in one step. On any error, and when dropped
/// uncommitted, the temporary file (and the parent folders this created) is removed, and so by
/// [`abandon_all`] on a signal.
#[derive(Debug)]
pub struct OutputFile {
    target: PathBuf,
    /// Whether an existing regular file may be replaced.
    replace: bool,
    /// The command-line option that replaces it, named when it is refused.
    replace_flag: &'static str,
    /// The temporary file, once written (in [`LIVE`] until removed or put in place).
    temporary: Option<PathBuf>,
    /// Temporary files of other processes found beside the target.
    leftovers: Vec<PathBuf>,
}

impl OutputFile {
    /// An output file at `target`, checked now (see the [type](Self) documentation); with
    /// `replace`, an existing regular file there is replaced, else refused with a message
    /// naming `replace_flag`, the command-line option that would replace it.
    pub fn new(
        target: &Path,
        replace: bool,
        replace_flag: &'static str,
    ) -> Result<OutputFile, OutputError> {
        if target.file_name().is_none() {
            return Err(refused(target, "not a file name"));
        }
        check_file_target(target, replace, replace_flag)?;
        Ok(OutputFile {
            target: target.to_path_buf(),
            replace,
            replace_flag,
            temporary: None,
            leftovers: leftovers(target, false),
        })
    }

    /// The target file.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary files of other outputs to the same target found beside it when this was
    /// made, `.NAME.tmp-PID-N`: left by a process killed outright, or being written by one
    /// that still runs; never deleted here (as [`OutputDir::leftovers`]).
    pub fn leftovers(&self) -> &[PathBuf] {
        &self.leftovers
    }

    /// Creates the temporary file and lets `fill` write it, then syncs it to disk; an error of
    /// `fill` (a full disk) fails the output. Once only.
    pub fn write_with(
        &mut self,
        fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<(), OutputError> {
        if self.temporary.is_some() {
            return Err(refused(&self.target, "written twice"));
        }
        let (temporary, mut file) = create_temporary(&self.target, |candidate| {
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(candidate)
        })?;
        self.temporary = Some(temporary);
        fill(&mut file)
            .and_then(|()| file.sync_all())
            .map_err(io_error(&self.target))
    }

    /// Puts the file in place (see the [type](Self) documentation).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let Some(temporary) = self.temporary.clone() else {
            return Err(refused(&self.target, "nothing was written to it"));
        };
        let target = self.target.clone();
        let mut registry = live();
        let Some(index) = registry.iter().position(|l| l.temporary == temporary) else {
            return Err(io_error(&target)(abandoned()));
        };
        if check_file_target(&target, self.replace, self.replace_flag)? {
            std::fs::rename(&temporary, &target)
        } else {
            rename_no_replace(&temporary, &target)
        }
        .map_err(io_error(&target))?;
        registry.remove(index);
        self.temporary = None;
        Ok(())
    }
}

impl Drop for OutputFile {
    /// Removes the temporary file and the parents this created (if still empty), unless
    /// [`abandon_all`] already did.
    fn drop(&mut self) {
        if let Some(temporary) = &self.temporary {
            let mut registry = live();
            if let Some(index) = registry.iter().position(|l| &l.temporary == temporary) {
                remove(&registry.remove(index));
            }
        }
    }
}

/// Creates with `create` a temporary folder or file beside `target`, under the first free name
/// `.NAME.tmp-PID-N`, with the parent folders it needs, and registers it in [`LIVE`] (for the
/// signal handler) before the registry is let go; on failure the parents it made are removed.
fn create_temporary<T>(
    target: &Path,
    mut create: impl FnMut(&Path) -> std::io::Result<T>,
) -> Result<(PathBuf, T), OutputError> {
    let mut registry = live();
    let parent = parent_of(target);
    let parents = create_parents(parent).map_err(io_error(target))?;
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    let pid = std::process::id();
    let mut last_error = None;
    for _ in 0..100 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let candidate = parent.join(format!(".{name}.tmp-{pid}-{n}"));
        match create(&candidate) {
            Ok(created) => {
                registry.push(Live {
                    temporary: candidate.clone(),
                    parents,
                });
                return Ok((candidate, created));
            }
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => {
                last_error = Some(error);
            }
            Err(error) => {
                last_error = Some(error);
                break;
            }
        }
    }
    for parent in parents.iter().rev() {
        let _ = std::fs::remove_dir(parent);
    }
    Err(io_error(target)(last_error.unwrap_or_else(|| {
        std::io::Error::other("no free temporary name")
    })))
}

/// Whether the file `target` exists and may be replaced (`replace` and a regular file), or
/// why it may not be written (naming `replace_flag` if it would replace it).
fn check_file_target(
    target: &Path,
    replace: bool,
    replace_flag: &str,
) -> Result<bool, OutputError> {
    let metadata = match std::fs::symlink_metadata(target) {
        Ok(metadata) => metadata,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(error) => return Err(io_error(target)(error)),
    };
    let kind = metadata.file_type();
    if kind.is_symlink() {
        return Err(refused(
            target,
            "is a symbolic link: give the file it points to, or a new path",
        ));
    }
    if kind.is_dir() {
        return Err(refused(target, "is a folder: give the path of a file"));
    }
    if !kind.is_file() {
        let what = crate::input::not_regular(target).unwrap_or("a special file");
        return Err(refused(
            target,
            format!("is {what}, not a regular file: give the path of a file"),
        ));
    }
    if !replace {
        return Err(refused(
            target,
            format!("exists: give a new path, or {replace_flag} to replace it"),
        ));
    }
    Ok(true)
}

/// The temporary folders (`folders`) or files of other processes' outputs to `target` beside
/// it (see [`OutputDir::leftovers`]), sorted.
fn leftovers(target: &Path, folders: bool) -> Vec<PathBuf> {
    let Some(name) = target.file_name().and_then(|n| n.to_str()) else {
        return Vec::new();
    };
    let prefix = format!(".{name}.tmp-");
    let own: Vec<PathBuf> = live().iter().map(|l| l.temporary.clone()).collect();
    let Ok(entries) = std::fs::read_dir(parent_of(target)) else {
        return Vec::new();
    };
    let mut found: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .filter(|entry| {
            entry.file_type().is_ok_and(|kind| {
                if folders {
                    kind.is_dir()
                } else {
                    kind.is_file()
                }
            })
        })
        .filter(|entry| {
            let file_name = entry.file_name();
            let Some(rest) = file_name.to_str().and_then(|n| n.strip_prefix(&prefix)) else {
                return false;
            };
            let rest = rest.strip_suffix(".old").unwrap_or(rest);
            // PID-N: two numbers.
            rest.split_once('-').is_some_and(|(pid, n)| {
                [pid, n]
                    .iter()
                    .all(|part| !part.is_empty() && part.bytes().all(|b| b.is_ascii_digit()))
            })
        })
        .map(|entry| entry.path())
        .filter(|path| !own.contains(path))
        .collect();
    found.sort();
    found
}

/// The folder `target` is created in.
fn parent_of(target: &Path) -> &Path {
    target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Creates `folder` and its missing parents, returning those it created, outermost first.
fn create_parents(folder: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut missing = Vec::new();
    let mut current = Some(folder);
    while let Some(path) = current.filter(|p| !p.as_os_str().is_empty()) {
        if std::fs::symlink_metadata(path).is_ok() {
            break;
        }
        missing.push(path.to_path_buf());
        current = path.parent();
    }
    missing.reverse();
    let mut created = Vec::new();
    for path in missing {
        match std::fs::create_dir(&path) {
            Ok(()) => created.push(path),
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(error) => {
                for path in created.iter().rev() {
                    let _ = std::fs::remove_dir(path);
                }
                return Err(error);
            }
        }
    }
    Ok(created)
}

/// `relative` as a `/`-separated string if it is one or more plain names.
fn plain_relative(relative: &Path) -> Option<String> {
    let mut names = Vec::new();
    for component in relative.components() {
        match component {
            Component::Normal(name) => names.push(name.to_str()?),
            _ => return None,
        }
    }
    (!names.is_empty()).then(|| names.join("/"))
}

/// What is at the target now.
enum Existing {
    Absent,
    Empty,
    /// An earlier output folder of the tool, holding only what its marker lists.
    Output,
}

/// Whether `target` may be replaced: absent, an empty folder, or an output folder of the tool
/// holding nothing but the files its marker lists.
fn check_target(target: &Path) -> Result<Existing, OutputError> {
    let metadata = match std::fs::symlink_metadata(target) {
        Ok(metadata) => metadata,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(error) => return Err(io_error(target)(error)),
    };
    if metadata.file_type().is_symlink() {
        return Err(refused(
            target,
            "is a symbolic link: give the folder it points to, or a new one",
        ));
    }
    if !metadata.is_dir() {
        return Err(refused(target, "exists and is not a folder"));
    }
    let mut entries = std::fs::read_dir(target).map_err(io_error(target))?;
    if entries.next().is_none() {
        return Ok(Existing::Empty);
    }
    let listed = read_marker(target)?;
    check_entries(target, Path::new(""), &listed)?;
    Ok(Existing::Output)
}

/// The files a marker lists, or a refusal naming an entry of a folder without one.
fn read_marker(target: &Path) -> Result<Vec<String>, OutputError> {
    let marker = target.join(MARKER);
    let not_ours = || {
        let example = std::fs::read_dir(target)
            .ok()
            .and_then(|mut entries| entries.next())
            .and_then(Result::ok)
            .map(|entry| entry.path());
        refused(
            example.as_deref().unwrap_or(target),
            format!(
                "`{}` is not empty and is no output folder of this tool (it has no `{MARKER}`): give a new or empty folder",
                target.display()
            ),
        )
    };
    match std::fs::symlink_metadata(&marker) {
        Ok(metadata) if metadata.is_file() => {}
        _ => return Err(not_ours()),
    }
    let mut text = String::new();
    std::fs::File::open(&marker)
        .and_then(|file| file.take(MAX_MARKER_BYTES).read_to_string(&mut text))
        .map_err(io_error(&marker))?;
    if text.lines().next() != Some(MARKER_HEADER) {
        return Err(not_ours());
    }
    Ok(text.lines().skip(1).map(str::to_owned).collect())
}

/// Refuses the first entry below `target/prefix` that is not a listed file, or the marker, or
/// a folder on the way to a listed file.
fn check_entries(target: &Path, prefix: &Path, listed: &[String]) -> Result<(), OutputError> {
    let folder = target.join(prefix);
    for entry in std::fs::read_dir(&folder).map_err(io_error(&folder))? {
        let entry = entry.map_err(io_error(&folder))?;
        let relative = prefix.join(entry.file_name());
        let path = target.join(&relative);
        let name = plain_relative(&relative).unwrap_or_default();
        let kind = entry.file_type().map_err(io_error(&path))?;
        let in_listed_folder = listed
            .iter()
            .any(|file| file.starts_with(&format!("{name}/")));
        if kind.is_file()
            && (listed.contains(&name) || (prefix.as_os_str().is_empty() && name == MARKER))
        {
            continue;
        }
        if kind.is_dir() && in_listed_folder {
            check_entries(target, &relative, listed)?;
            continue;
        }
        let what = if kind.is_dir() {
            "a folder"
        } else if kind.is_symlink() {
            "a symbolic link"
        } else if kind.is_file() {
            "a file"
        } else {
            "a special file"
        };
        return Err(refused(
            &path,
            format!(
                "{what} this tool did not write, in its earlier output folder `{}`: move it away or give another folder",
                target.display()
            ),
        ));
    }
    Ok(())
}

/// Renames `from` to `to`, failing if `to` appeared meanwhile (except as an empty folder,
/// which a plain rename replaces where `RENAME_NOREPLACE` is not supported).
fn rename_no_replace(from: &Path, to: &Path) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{CWD, RenameFlags, renameat_with};
        match renameat_with(CWD, from, CWD, to, RenameFlags::NOREPLACE) {
            Ok(()) => return Ok(()),
            // An empty folder is replaced by a plain rename, as POSIX allows.
            Err(rustix::io::Errno::EXIST) if is_empty_dir(to) => {}
            Err(rustix::io::Errno::INVAL | rustix::io::Errno::NOSYS) => {}
            Err(error) => return Err(error.into()),
        }
    }
    std::fs::rename(from, to)
}

fn is_empty_dir(path: &Path) -> bool {
    std::fs::read_dir(path).is_ok_and(|mut entries| entries.next().is_none())
}

/// Swaps the folders `a` and `b` in one step where the system can (`RENAME_EXCHANGE`),
/// else by moving `b` aside to `a` after moving `a` to `b`: the only moment the target is
/// missing is between those two renames.
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{CWD, RenameFlags, renameat_with};
        match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
            Ok(()) => return Ok(()),
            Err(rustix::io::Errno::INVAL | rustix::io::Errno::NOSYS) => {}
            Err(error) => return Err(error.into()),
        }
    }
    let mut aside = a.as_os_str().to_owned();
    aside.push(".old");
    let aside = PathBuf::from(aside);
    std::fs::rename(b, &aside)?;
    if let Err(error) = std::fs::rename(a, b) {
        let _ = std::fs::rename(&aside, b);
        return Err(error);
    }
    std::fs::rename(&aside, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("detector-output-dir-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn files_appear_together_on_commit_and_replace_an_earlier_output_whole() {
        let dir = scratch("commit");
        let out = dir.join("a/b/out");
        let mut first = OutputDir::new(&out).unwrap();
        first.write(Path::new("x.txt"), b"one").unwrap();
        first.write(Path::new("sub/y.txt"), b"two").unwrap();
        assert!(!out.exists());
        first.commit().unwrap();
        assert_eq!(std::fs::read(out.join("sub/y.txt")).unwrap(), b"two");
        assert_eq!(names(&out), [MARKER, "sub", "x.txt"]);

        let mut second = OutputDir::new(&out).unwrap();
        second.write(Path::new("z.txt"), b"three").unwrap();
        second.commit().unwrap();
        assert_eq!(names(&out), [MARKER, "z.txt"], "nothing stale survives");
        assert_eq!(names(&dir.join("a/b")), ["out"], "no temporary left");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A writer that fails part-way (a full disk) leaves nothing: no temporary folder, no
    /// parent folder the output created, the earlier output untouched.
    #[test]
    fn a_failing_writer_leaves_nothing_new() {
        let dir = scratch("failing");
        let out = dir.join("new/out");
        let mut output = OutputDir::new(&out).unwrap();
        output.write(Path::new("first.txt"), b"fine").unwrap();
        let error = output
            .write_with(Path::new("big.csv"), |file| {
                file.write_all(b"partial")?;
                Err(std::io::Error::from(std::io::ErrorKind::StorageFull))
            })
            .unwrap_err();
        assert!(error.to_string().contains("new/out/big.csv"), "{error}");
        drop(output);
        assert_eq!(names(&dir), Vec::<String>::new());

        let earlier = dir.join("earlier");
        let mut output = OutputDir::new(&earlier).unwrap();
        output.write(Path::new("kept.txt"), b"old").unwrap();
        output.commit().unwrap();
        let mut output = OutputDir::new(&earlier).unwrap();
        output.write(Path::new("kept.txt"), b"new").unwrap();
        let _ = output.write_with(Path::new("big.csv"), |_| {
            Err(std::io::Error::from(std::io::ErrorKind::StorageFull))
        });
        drop(output);
        assert_eq!(std::fs::read(earlier.join("kept.txt")).unwrap(), b"old");
        assert_eq!(names(&dir), ["earlier"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn foreign_content_is_refused_and_kept() {
        let dir = scratch("foreign");
        let mine = dir.join("mine");
        std::fs::create_dir(&mine).unwrap();
        std::fs::write(mine.join("notes.txt"), b"keep").unwrap();
        let error = OutputDir::new(&mine).unwrap_err().to_string();
        assert!(error.contains("mine/notes.txt"), "{error}");
        assert!(error.contains(MARKER), "{error}");

        let out = dir.join("out");
        let mut output = OutputDir::new(&out).unwrap();
        output.write(Path::new("a.svg"), b"a").unwrap();
        output.commit().unwrap();
        std::fs::remove_file(out.join("a.svg")).unwrap();
        std::fs::create_dir(out.join("a.svg")).unwrap();
        let error = OutputDir::new(&out).unwrap_err().to_string();
        assert!(
            error.contains("out/a.svg") && error.contains("a folder"),
            "{error}"
        );

        let file = dir.join("file");
        std::fs::write(&file, b"x").unwrap();
        assert!(OutputDir::new(&file).is_err());
        assert!(OutputDir::new(Path::new("..")).is_err());
        assert_eq!(std::fs::read(mine.join("notes.txt")).unwrap(), b"keep");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Links planted at the next temporary names are skipped, never followed.
    #[test]
    fn planted_links_at_temporary_names_are_never_followed() {
        let dir = scratch("planted");
        let victim = dir.join("victim");
        std::fs::create_dir(&victim).unwrap();
        let next = COUNTER.load(Ordering::Relaxed);
        let pid = std::process::id();
        for n in next..next + 5 {
            std::os::unix::fs::symlink(&victim, dir.join(format!(".out.tmp-{pid}-{n}"))).unwrap();
        }
        let out = dir.join("out");
        let mut output = OutputDir::new(&out).unwrap();
        output.write(Path::new("a.txt"), b"a").unwrap();
        output.commit().unwrap();
        assert_eq!(names(&out), [MARKER, "a.txt"]);
        assert_eq!(names(&victim), Vec::<String>::new());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The temporary folders of other processes beside the target are listed, never removed;
    /// this process's own, other names and files are not listed.
    #[test]
    fn leftovers_of_other_processes_are_listed_and_kept() {
        let dir = scratch("leftovers");
        let out = dir.join("out");
        for name in [
            ".out.tmp-77-0",
            ".out.tmp-77-1.old",
            ".out.tmp-x-1",
            ".outer.tmp-1-0",
        ] {
            std::fs::create_dir(dir.join(name)).unwrap();
        }
        std::fs::write(dir.join(".out.tmp-78-0"), b"a file").unwrap();
        let mut first = OutputDir::new(&out).unwrap();
        assert_eq!(
            first.leftovers(),
            [dir.join(".out.tmp-77-0"), dir.join(".out.tmp-77-1.old")]
        );
        first.write(Path::new("a.txt"), b"a").unwrap();
        let second = OutputDir::new(&out).unwrap();
        assert_eq!(
            second.leftovers().len(),
            2,
            "its own temporary is not listed"
        );
        drop(second);
        first.commit().unwrap();
        assert_eq!(
            names(&dir),
            [
                ".out.tmp-77-0",
                ".out.tmp-77-1.old",
                ".out.tmp-78-0",
                ".out.tmp-x-1",
                ".outer.tmp-1-0",
                "out"
            ]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_empty_folder_is_filled_and_paths_stay_below_the_folder() {
        let dir = scratch("empty");
        let out = dir.join("out");
        std::fs::create_dir(&out).unwrap();
        let mut output = OutputDir::new(&out).unwrap();
        for bad in ["../escape", "/abs", ""] {
            assert!(output.write(Path::new(bad), b"x").is_err(), "{bad}");
        }
        output.write(Path::new("a"), b"x").unwrap();
        assert!(output.write(Path::new("a"), b"y").is_err());
        output.commit().unwrap();
        assert_eq!(names(&out), [MARKER, "a"]);
        assert_eq!(names(&dir), ["out"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A single file appears whole on commit; an existing one is kept unless replacing is
    /// allowed; a folder, a link or a named pipe is refused; a failing writer leaves nothing,
    /// not even the parent folders it created.
    #[test]
    fn an_output_file_is_all_or_nothing_and_never_overwrites_unasked() {
        let dir = scratch("file");
        let log = dir.join("new/log.csv");
        let mut output = OutputFile::new(&log, false, "--force-log").unwrap();
        output.write_with(|file| file.write_all(b"one")).unwrap();
        assert!(!log.exists());
        assert_eq!(names(&dir.join("new")).len(), 1, "the temporary file");
        output.commit().unwrap();
        assert_eq!(std::fs::read(&log).unwrap(), b"one");
        assert_eq!(names(&dir.join("new")), ["log.csv"]);

        let error = OutputFile::new(&log, false, "--force-log")
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("log.csv`: exists") && error.contains("--force-log"),
            "{error}"
        );
        let mut output = OutputFile::new(&log, true, "--force-log").unwrap();
        output.write_with(|file| file.write_all(b"two")).unwrap();
        output.commit().unwrap();
        assert_eq!(std::fs::read(&log).unwrap(), b"two");

        // Refused at commit when the file appeared meanwhile.
        let late = dir.join("late.csv");
        let mut output = OutputFile::new(&late, false, "--force-log").unwrap();
        output.write_with(|file| file.write_all(b"mine")).unwrap();
        std::fs::write(&late, b"theirs").unwrap();
        assert!(output.commit().is_err());
        assert_eq!(std::fs::read(&late).unwrap(), b"theirs");

        let failing = dir.join("a/b/log.csv");
        let mut output = OutputFile::new(&failing, false, "--force-log").unwrap();
        let error = output
            .write_with(|file| {
                file.write_all(b"partial")?;
                Err(std::io::Error::from(std::io::ErrorKind::StorageFull))
            })
            .unwrap_err();
        assert!(error.to_string().contains("a/b/log.csv"), "{error}");
        drop(output);
        assert!(!dir.join("a").exists());

        std::os::unix::fs::symlink(&log, dir.join("link.csv")).unwrap();
        for (path, why) in [
            (dir.join("new"), "is a folder"),
            (dir.join("link.csv"), "is a symbolic link"),
        ] {
            let error = OutputFile::new(&path, true, "--force-log")
                .unwrap_err()
                .to_string();
            assert!(error.contains(why), "{error}");
        }
        #[cfg(target_os = "linux")]
        {
            let pipe = dir.join("pipe.csv");
            rustix::fs::mkfifoat(rustix::fs::CWD, &pipe, rustix::fs::Mode::RUSR).unwrap();
            let error = OutputFile::new(&pipe, true, "--force-log")
                .unwrap_err()
                .to_string();
            assert!(
                error.contains("is a named pipe, not a regular file"),
                "{error}"
            );
        }
        assert_eq!(std::fs::read(&log).unwrap(), b"two");
        assert_eq!(
            names(&dir),
            ["late.csv", "link.csv", "new"]
                .into_iter()
                .chain(cfg!(target_os = "linux").then_some("pipe.csv"))
                .collect::<Vec<_>>()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Another process's temporary file beside the target is listed, never removed; the
    /// folders of an output folder's target are not.
    #[test]
    fn leftover_temporary_files_are_listed_and_kept() {
        let dir = scratch("file-leftovers");
        let log = dir.join("log.csv");
        std::fs::write(dir.join(".log.csv.tmp-77-0"), b"half").unwrap();
        std::fs::create_dir(dir.join(".log.csv.tmp-77-1")).unwrap();
        let mut output = OutputFile::new(&log, false, "--force-log").unwrap();
        assert_eq!(output.leftovers(), [dir.join(".log.csv.tmp-77-0")]);
        output.write_with(|file| file.write_all(b"x")).unwrap();
        output.commit().unwrap();
        assert_eq!(
            names(&dir),
            [".log.csv.tmp-77-0", ".log.csv.tmp-77-1", "log.csv"]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
