//! Output paths checked before a run: each one's directory exists, none is a directory, none
//! is one of the run's inputs, and no two outputs are the same file. A run that would
//! overwrite its own cycle, or write its trace and its summary into one file, is refused
//! before anything is opened.

use std::path::{Path, PathBuf};

/// A file by the flag that names it (`--out`, `--cycle`, …), for messages.
pub type Named<'a> = (&'a str, &'a Path);

/// Where `p` is, resolved through links, as far as it exists: the file itself when it does,
/// else its directory resolved and its name; `None` when the directory does not exist.
fn identity(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = p.canonicalize() {
        return Some(c);
    }
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(dir.canonicalize().ok()?.join(p.file_name()?))
}

/// Whether `a` and `b` are one file on disk under two names (a hard link, a bind mount): the
/// canonical paths differ, the device and inode do not. Unix only; elsewhere the paths decide.
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    let _ = (a, b);
    false
}

/// Whether `p` is a device or a pipe (`/dev/null`, `/dev/stdout`): shared by any number of
/// outputs, never an input to protect.
fn special(p: &Path) -> bool {
    std::fs::metadata(p).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Check `outputs` against each other and against `inputs`.
pub fn check(inputs: &[Named], outputs: &[Named]) -> Result<(), String> {
    let mut seen: Vec<(&str, &Path, PathBuf)> = Vec::new();
    for &(flag, p) in outputs {
        let shown = p.display();
        if p.as_os_str().is_empty() {
            return Err(format!("{flag}: an empty file name"));
        }
        // `-` is standard output by habit (a file named `-` was written, silently).
        if p.as_os_str() == "-" {
            return Err(format!(
                "{flag} -: names a file, not standard output; give a file name (or \
                 /dev/stdout)"
            ));
        }
        if p.is_dir() {
            return Err(format!("{flag} {shown}: is a directory, not a file"));
        }
        let Some(id) = identity(p) else {
            let dir = p
                .parent()
                .map(|d| d.display().to_string())
                .unwrap_or_default();
            return Err(format!(
                "{flag} {shown}: no directory `{dir}` to write it in (create it first)"
            ));
        };
        if special(p) {
            continue;
        }
        for &(iflag, ip) in inputs {
            if identity(ip).is_some_and(|i| i == id) || same_file(ip, p) {
                return Err(format!(
                    "{flag} {shown} is the {iflag} file: refusing to overwrite an input"
                ));
            }
        }
        if let Some((oflag, op, _)) = seen.iter().find(|(_, op, o)| *o == id || same_file(op, p)) {
            return Err(format!(
                "{flag} {shown} and {oflag} {} are the same file: give each output its own",
                op.display()
            ));
        }
        seen.push((flag, p, id));
    }
    Ok(())
}

/// Open (create or truncate) an output for writing, naming it in the error.
pub fn create(flag: &str, p: &Path) -> Result<std::fs::File, String> {
    std::fs::File::create(p).map_err(|e| format!("{flag} {}: {e}", p.display()))
}

/// Write the file `p` whole or not at all: into a temporary file beside it, renamed over
/// `p` once `write` has succeeded and the data are on disk, so a kill, a full disk or a
/// failed write leaves the previous `p` as it was (and no temporary file). A device or a
/// pipe (`/dev/stdout`) cannot be renamed onto and is written directly.
pub fn write_whole(
    flag: &str,
    p: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), String> {
    use std::io::Write;
    let shown = p.display();
    if special(p) {
        let mut w = std::io::BufWriter::new(create(flag, p)?);
        return write(&mut w)
            .and_then(|_| w.flush())
            .map_err(|e| format!("{flag} {shown}: {e}"));
    }
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = p.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    // A signal while it is written removes the temporary file (crate::stop).
    let result = crate::stop::write_whole(
        &tmp,
        p,
        || {
            let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
            write(&mut w)?;
            let f = w.into_inner().map_err(|e| e.into_error())?;
            f.sync_all()
        },
        || std::fs::rename(&tmp, p),
    );
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{flag} {shown}: {e} (nothing written: the file is as it was)")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_file_as_it_was() {
        let d = std::env::temp_dir().join(format!("cabin-whole-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("merged.csv");
        std::fs::write(&p, "old\n").unwrap();
        let e = write_whole("--out", &p, |w| {
            use std::io::Write;
            w.write_all(&vec![b'x'; 1 << 20])?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(e.contains("disk full") && e.contains("as it was"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old\n");
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
        assert_eq!(left.len(), 1, "a temporary file was left");
        write_whole("--out", &p, |w| {
            use std::io::Write;
            w.write_all(b"new\n")
        })
        .unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new\n");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn outputs_must_differ_from_inputs_and_each_other() {
        let d = std::env::temp_dir().join(format!("cabin-paths-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("sub")).unwrap();
        let cyc = d.join("c.csv");
        std::fs::write(&cyc, "x").unwrap();
        let out = d.join("t.csv");
        // The same file by another spelling is still the input.
        let other = d.join("sub/../c.csv");
        let e = check(&[("--cycle", &cyc)], &[("--out", &other)]).unwrap_err();
        assert!(
            e.contains("--out") && e.contains("--cycle") && e.contains("input"),
            "{e}"
        );
        let e = check(
            &[],
            &[("--out", &out), ("--summary", &d.join("sub/../t.csv"))],
        )
        .unwrap_err();
        assert!(e.contains("--summary") && e.contains("same file"), "{e}");
        let e = check(&[], &[("--summary", &d.join("nodir/s.json"))]).unwrap_err();
        assert!(e.contains("no directory") && e.contains("nodir"), "{e}");
        let e = check(&[], &[("--out", &d.join("sub"))]).unwrap_err();
        assert!(e.contains("is a directory"), "{e}");
        check(
            &[("--cycle", &cyc)],
            &[("--out", &out), ("--summary", &d.join("s.json"))],
        )
        .unwrap();
        // A hard link is the same file under another name (userpass15 #6).
        let hard = d.join("hard.csv");
        if std::fs::hard_link(&cyc, &hard).is_ok() {
            let e = check(&[("--cycle", &cyc)], &[("--out", &hard)]).unwrap_err();
            assert!(e.contains("refusing to overwrite an input"), "{e}");
            std::fs::write(&out, "y").unwrap();
            let twin = d.join("twin.csv");
            std::fs::hard_link(&out, &twin).unwrap();
            let e = check(&[], &[("--out", &out), ("--summary", &twin)]).unwrap_err();
            assert!(e.contains("same file"), "{e}");
        }
        // Devices are shared freely.
        let null = Path::new("/dev/null");
        if null.exists() {
            check(&[], &[("--out", null), ("--summary", null)]).unwrap();
        }
        let _ = std::fs::remove_dir_all(&d);
    }
}
