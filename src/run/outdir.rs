//! A results directory (`--out`) owned by one process, whose result files
//! are put in place as one set.
//!
//! [`OutDir::acquire`] takes an exclusive lock on `DIR/.chairsim.lock`
//! (holding the holder's process id and command line): a second `run`,
//! `merge` or `rank` into the same directory is refused at once, naming the
//! holder. The new result files are written into `DIR/.chairsim-staging/`;
//! [`OutDir::commit`] then swaps them in:
//!
//! 1. `DIR/.chairsim-previous/` is made, listing the incoming names;
//! 2. every result file of an earlier run ([`is_result_name`]) moves into
//!    it, and a marker says they all have;
//! 3. the staged files move into `DIR`;
//! 4. `.chairsim-previous` is renamed `.chairsim-discard` (the commit
//!    point) and removed.
//!
//! An error at any step moves the earlier files back; a process killed in
//! the middle leaves `.chairsim-previous`, and the next acquire of the
//! directory rolls back in the same way, so `DIR` holds one run's files or
//! the other's, never a mixture. A failure before the commit (a full disk,
//! a report that cannot be rendered) drops the staging directory, so the
//! earlier results stay as they were with nothing stray beside them; a
//! directory the acquire created is removed again.
//!
//! All renames are within `DIR`, so on one file system. The partial files
//! and checkpoint of a run in progress ([`crate::run::checkpoint`]) live in
//! `DIR` itself, outside the set, so that `--resume` finds them after a kill.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::run::output::{fault_point, lock_file};

/// The lock file.
pub const LOCK: &str = ".chairsim.lock";
const STAGING: &str = ".chairsim-staging";
const PREVIOUS: &str = ".chairsim-previous";
const DISCARD: &str = ".chairsim-discard";
/// In [`PREVIOUS`]: the names being moved in, one per line.
const INCOMING: &str = ".incoming";
/// In [`PREVIOUS`]: present once every earlier file has moved there.
const MOVED: &str = ".moved";

/// Whether `name` is a result file chairsim writes into a results
/// directory (and so one an earlier run's set may hold).
pub fn is_result_name(name: &str) -> bool {
    matches!(
        name,
        "scenarios.csv"
            | "scenarios.parquet"
            | "summary.json"
            | "report.html"
            | "shard.jsonl"
            | "ranking.csv"
    ) || (name.starts_with("ranking-") && name.ends_with(".csv"))
}

/// A results directory held by this process (see the module
/// documentation). Dropping it without [`OutDir::commit`] discards what was
/// staged and lets the directory go.
pub struct OutDir {
    dir: PathBuf,
    staging: PathBuf,
    lock: Option<File>,
    created: bool,
}

impl OutDir {
    /// Locks `dir` (created if missing), recovers an interrupted commit,
    /// and starts an empty staging directory.
    pub fn acquire(dir: &Path) -> Result<Self> {
        let at = dir.display().to_string();
        // (A symbolic link to a directory is a directory here.)
        if dir.exists() && !dir.is_dir() {
            return Err(Error::input(
                at,
                "--out",
                "exists and is not a directory; give a directory for the results",
            ));
        }
        let created = !dir.exists();
        std::fs::create_dir_all(dir).map_err(|e| Error::io("cannot create directory", dir, e))?;
        let lock_path = dir.join(LOCK);
        let lock = match lock_file(&lock_path) {
            Ok(Some(f)) => f,
            Ok(None) => {
                let holder = std::fs::read(&lock_path)
                    .map(|b| String::from_utf8_lossy(&b[..b.len().min(400)]).into_owned())
                    .unwrap_or_default();
                let holder = holder.trim();
                return Err(Error::input(
                    at,
                    "--out",
                    format!(
                        "is in use by another chairsim process ({}); wait for it to finish or choose another --out",
                        if holder.is_empty() {
                            "starting"
                        } else {
                            holder
                        }
                    ),
                ));
            }
            Err(e) => return Err(Error::io("cannot lock", &lock_path, e)),
        };
        let mut out = OutDir {
            dir: dir.to_path_buf(),
            staging: dir.join(STAGING),
            lock: Some(lock),
            created,
        };
        out.write_holder();
        out.recover()?;
        if out.staging.exists() {
            std::fs::remove_dir_all(&out.staging)
                .map_err(|e| Error::io("cannot remove", &out.staging, e))?;
        }
        std::fs::create_dir(&out.staging)
            .map_err(|e| Error::io("cannot create directory", &out.staging, e))?;
        out.refuse_special_files()?;
        Ok(out)
    }

    /// The results directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the new result files are written before [`OutDir::commit`].
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// Puts the staged files in place as the directory's result set: every
    /// result file of an earlier run is gone after it.
    pub fn commit(self) -> Result<()> {
        self.swap(true)
    }

    /// Puts the staged files in place beside the directory's result set,
    /// replacing those of the same name (`chairsim rank` adds a ranking to
    /// a finished run).
    pub fn commit_adding(self) -> Result<()> {
        self.swap(false)
    }

    fn write_holder(&mut self) {
        let args: Vec<String> = std::env::args().collect();
        let text = crate::error::clipped(
            format!("pid {}: {}", std::process::id(), args.join(" ")),
            300,
        );
        if let Some(f) = &mut self.lock {
            let _ = f.set_len(0).and_then(|_| f.write_all(text.as_bytes()));
        }
    }

    /// A result name that is a FIFO, device, socket, directory or symbolic
    /// link is refused before anything runs: the swap would replace it.
    fn refuse_special_files(&self) -> Result<()> {
        let entries =
            std::fs::read_dir(&self.dir).map_err(|e| Error::io("cannot list", &self.dir, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(name) = name.to_str().filter(|n| is_result_name(n)) else {
                continue;
            };
            let path = entry.path();
            let kind = std::fs::symlink_metadata(&path)
                .map_err(|e| Error::io("cannot inspect", &path, e))?
                .file_type();
            if !kind.is_file() {
                let what = if kind.is_symlink() {
                    "a symbolic link"
                } else if kind.is_dir() {
                    "a directory"
                } else {
                    "a FIFO, device or socket"
                };
                return Err(Error::input(
                    path.display().to_string(),
                    "--out",
                    format!(
                        "`{name}` is {what}, not a regular file: chairsim puts a run's results in place as one set of regular files and will not replace it; move it away or choose another --out"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Rolls back a commit that a killed process left half done.
    fn recover(&self) -> Result<()> {
        let discard = self.dir.join(DISCARD);
        if discard.exists() {
            // The commit point was passed: only the cleanup was left.
            std::fs::remove_dir_all(&discard)
                .map_err(|e| Error::io("cannot remove", &discard, e))?;
        }
        if self.dir.join(PREVIOUS).exists() {
            self.roll_back()?;
        }
        Ok(())
    }

    /// Undoes steps 1 to 3: removes what moved in (once every earlier file
    /// had moved out, a result name in `DIR` is a new one), moves the
    /// earlier files back and removes [`PREVIOUS`].
    fn roll_back(&self) -> Result<()> {
        let previous = self.dir.join(PREVIOUS);
        let io = |action, p: &Path, e| Error::io(action, p, e);
        if previous.join(MOVED).exists() {
            let incoming = std::fs::read_to_string(previous.join(INCOMING)).unwrap_or_default();
            for name in incoming.lines().filter(|n| is_result_name(n)) {
                let p = self.dir.join(name);
                if p.exists() {
                    std::fs::remove_file(&p).map_err(|e| io("cannot remove", &p, e))?;
                }
            }
        }
        let entries = std::fs::read_dir(&previous).map_err(|e| io("cannot list", &previous, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            if name.to_str().is_some_and(is_result_name) {
                let to = self.dir.join(&name);
                std::fs::rename(entry.path(), &to).map_err(|e| io("cannot restore", &to, e))?;
            }
        }
        std::fs::remove_dir_all(&previous).map_err(|e| io("cannot remove", &previous, e))
    }

    fn swap(mut self, replace: bool) -> Result<()> {
        let result = self.try_swap(replace);
        if result.is_err() && self.dir.join(PREVIOUS).exists() {
            // Put the earlier set back; the error stays the one reported.
            let _ = self.roll_back();
        }
        if result.is_ok() {
            // The directory holds results now: it stays.
            self.created = false;
        }
        result
    }

    fn try_swap(&mut self, replace: bool) -> Result<()> {
        let io = |action, p: &Path, e| Error::io(action, p, e);
        let mut incoming = Vec::new();
        let staged =
            std::fs::read_dir(&self.staging).map_err(|e| io("cannot list", &self.staging, e))?;
        for entry in staged {
            let entry = entry.map_err(|e| io("cannot list", &self.staging, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            debug_assert!(is_result_name(&name), "staged {name}");
            incoming.push(name);
        }
        incoming.sort();
        let previous = self.dir.join(PREVIOUS);
        std::fs::create_dir(&previous).map_err(|e| io("cannot create directory", &previous, e))?;
        let list = previous.join(INCOMING);
        fault_point()
            .and_then(|_| std::fs::write(&list, incoming.join("\n")))
            .map_err(|e| io("cannot write", &list, e))?;
        let entries = std::fs::read_dir(&self.dir).map_err(|e| io("cannot list", &self.dir, e))?;
        let mut earlier = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| io("cannot list", &self.dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if is_result_name(&name) && (replace || incoming.contains(&name)) {
                earlier.push(name);
            }
        }
        for name in &earlier {
            let from = self.dir.join(name);
            fault_point()
                .and_then(|_| std::fs::rename(&from, previous.join(name)))
                .map_err(|e| io("cannot move aside", &from, e))?;
        }
        let moved = previous.join(MOVED);
        fault_point()
            .and_then(|_| File::create(&moved).map(drop))
            .map_err(|e| io("cannot write", &moved, e))?;
        for name in &incoming {
            let to = self.dir.join(name);
            fault_point()
                .and_then(|_| std::fs::rename(self.staging.join(name), &to))
                .map_err(|e| io("cannot rename into", &to, e))?;
        }
        let discard = self.dir.join(DISCARD);
        fault_point()
            .and_then(|_| std::fs::rename(&previous, &discard))
            .map_err(|e| io("cannot rename", &previous, e))?;
        // Committed: the cleanup cannot fail the run (the next acquire
        // finishes it).
        let _ = std::fs::remove_dir_all(&discard);
        if let Ok(d) = File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.staging);
        // Removed while still held, so a waiting process cannot take a
        // lock on a file that is about to vanish (it checks the path).
        let _ = std::fs::remove_file(self.dir.join(LOCK));
        self.lock.take();
        if self.created {
            // Only succeeds if the directory is empty.
            let _ = std::fs::remove_dir(&self.dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::output::names_in as names;

    fn stage(out: &OutDir, files: &[(&str, &str)]) {
        for (n, text) in files {
            std::fs::write(out.staging().join(n), text).unwrap();
        }
    }

    #[test]
    fn a_commit_replaces_the_earlier_set_whole() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("res");
        let out = OutDir::acquire(&dir).unwrap();
        stage(
            &out,
            &[
                ("scenarios.csv", "old"),
                ("summary.json", "old"),
                ("ranking-prcc.csv", "old"),
            ],
        );
        out.commit().unwrap();
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        let out = OutDir::acquire(&dir).unwrap();
        stage(&out, &[("scenarios.csv", "new"), ("summary.json", "new")]);
        out.commit().unwrap();
        assert_eq!(names(&dir), ["notes.txt", "scenarios.csv", "summary.json"]);
        assert_eq!(
            std::fs::read_to_string(dir.join("summary.json")).unwrap(),
            "new"
        );
        let out = OutDir::acquire(&dir).unwrap();
        stage(&out, &[("ranking-src.csv", "added")]);
        out.commit_adding().unwrap();
        assert_eq!(
            names(&dir),
            [
                "notes.txt",
                "ranking-src.csv",
                "scenarios.csv",
                "summary.json"
            ]
        );
    }

    #[test]
    fn a_second_holder_is_refused_and_a_dropped_one_leaves_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("res");
        let first = OutDir::acquire(&dir).unwrap();
        let e = OutDir::acquire(&dir).err().expect("refused");
        let text = e.to_string();
        assert!(e.is_input(), "{text}");
        assert!(text.contains("in use") && text.contains(&format!("pid {}", std::process::id())));
        stage(&first, &[("scenarios.csv", "x")]);
        drop(first);
        assert!(!dir.exists(), "a created directory is removed again");
    }

    #[test]
    fn an_interrupted_commit_is_rolled_back_by_the_next_acquire() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("res");
        let out = OutDir::acquire(&dir).unwrap();
        stage(&out, &[("scenarios.csv", "old"), ("summary.json", "old")]);
        out.commit().unwrap();
        // A commit killed after step 3 began: summary.json moved aside, the
        // new scenarios.csv in place.
        let previous = dir.join(PREVIOUS);
        std::fs::create_dir(&previous).unwrap();
        std::fs::write(previous.join(INCOMING), "scenarios.csv\nsummary.json").unwrap();
        std::fs::rename(dir.join("scenarios.csv"), previous.join("scenarios.csv")).unwrap();
        std::fs::rename(dir.join("summary.json"), previous.join("summary.json")).unwrap();
        std::fs::write(previous.join(MOVED), "").unwrap();
        std::fs::write(dir.join("scenarios.csv"), "new").unwrap();
        let out = OutDir::acquire(&dir).unwrap();
        drop(out);
        assert_eq!(names(&dir), ["scenarios.csv", "summary.json"]);
        for n in ["scenarios.csv", "summary.json"] {
            assert_eq!(std::fs::read_to_string(dir.join(n)).unwrap(), "old");
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_result_name_that_is_not_a_regular_file_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("res");
        std::fs::create_dir(&dir).unwrap();
        std::os::unix::fs::symlink("/dev/null", dir.join("summary.json")).unwrap();
        let e = OutDir::acquire(&dir).err().expect("refused");
        assert!(
            e.is_input() && e.to_string().contains("symbolic link"),
            "{e}"
        );
        assert_eq!(names(&dir), ["summary.json"]);
    }
}
