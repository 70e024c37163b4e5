//! The code's identity, `CABIN_CODE_HASH`: a 64-bit FNV-1a hash over everything built into
//! the binary that decides a run's numbers — `src/**`, the embedded defaults (`config.toml`),
//! the shipped cycles (`cycles/**`) and the locked dependency versions (`Cargo.lock`). A
//! sweep's grid identity includes it, so resuming or merging across builds of different code
//! refuses the other build's rows (issue 23, item 7). A content hash rather than the git
//! commit: it also tells an edited working tree from its commit, and needs no git.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let mut all = Vec::new();
    for d in ["src", "cycles"] {
        files(Path::new(d), &mut all);
        println!("cargo:rerun-if-changed={d}");
    }
    for f in ["config.toml", "Cargo.lock", "Cargo.toml"] {
        all.push(PathBuf::from(f));
        println!("cargo:rerun-if-changed={f}");
    }
    all.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |b: &[u8]| {
        for &x in (b.len() as u64).to_le_bytes().iter().chain(b) {
            h ^= u64::from(x);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for p in &all {
        // The path with `/` whatever the platform, then the bytes (a file that cannot be
        // read counts as empty: the build itself then fails on it if it matters).
        eat(p.to_string_lossy().replace('\\', "/").as_bytes());
        eat(&std::fs::read(p).unwrap_or_default());
    }
    println!("cargo:rustc-env=CABIN_CODE_HASH={h:016x}");
}
