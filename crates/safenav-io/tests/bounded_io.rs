//! Bounded input and atomic output: every loader refuses what is not a regular file (without
//! blocking on a FIFO), caps what it reads (from the metadata and while reading), and every
//! write either replaces the final file with a complete one or leaves it as it was.
#![cfg(unix)]

mod common;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use safenav_io::{
    AtomicFile, FileKind, MAX_TEXT_FILE_BYTES, MapError, MapLoadOptions, ReadError, ReadLimits,
    ScenarioError, WriteError, load_map, load_movingai_scen, load_scenario, read_bounded,
    read_capped, write_atomic, write_file_atomic,
};

/// Runs `f` on another thread and fails the test if it does not return within 2 s: a loader
/// that blocks (a FIFO opened without a writer) must fail the test, not hang it.
fn within_2s<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(2))
        .unwrap_or_else(|_| panic!("{what} did not return within 2 s"))
}

fn mkfifo(path: &Path) {
    use std::os::unix::ffi::OsStrExt as _;
    let c = std::ffi::CString::new(path.as_os_str().as_bytes()).unwrap();
    // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
    let rc = unsafe { libc::mkfifo(c.as_ptr(), 0o644) };
    assert_eq!(rc, 0, "mkfifo {}", path.display());
}

fn load(path: &Path) -> Result<safenav_io::LoadedMap, MapError> {
    load_map(path, &MapLoadOptions::default())
}

fn expect_not_regular(e: MapError, path: &Path, what: &str) {
    let msg = e.to_string();
    assert!(
        matches!(&e, MapError::Read(ReadError::NotRegularFile { .. })),
        "{msg}"
    );
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(msg.contains(what), "{msg} should say {what:?}");
    assert_eq!(e.path(), path);
}

#[test]
fn a_fifo_without_a_writer_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["m.pgm", "m.png", "m.txt", "m.map", "m.yaml"] {
        let p = dir.path().join(name);
        mkfifo(&p);
        let q = p.clone();
        let e = within_2s(name, move || load(&q)).unwrap_err();
        expect_not_regular(e, &p, "is a FIFO (named pipe), not a regular file");
    }
    let scen = dir.path().join("m.scen");
    mkfifo(&scen);
    let q = scen.clone();
    let e = within_2s("scen", move || load_movingai_scen(&q)).unwrap_err();
    expect_not_regular(e, &scen, "FIFO");
    let toml = dir.path().join("s.toml");
    mkfifo(&toml);
    let q = toml.clone();
    let e = within_2s("scenario", move || load_scenario(&q)).unwrap_err();
    assert!(matches!(e, ScenarioError::Read(_)), "{e}");
    assert!(e.to_string().contains("FIFO"), "{e}");
}

#[test]
fn a_ros_yaml_naming_something_unreadable_names_the_image() {
    let dir = tempfile::tempdir().unwrap();
    mkfifo(&dir.path().join("fifo.pgm"));
    std::fs::create_dir(dir.path().join("folder.pgm")).unwrap();
    for (image, what) in [
        ("/dev/zero", "a character device"),
        ("/dev/urandom", "a character device"),
        ("fifo.pgm", "a FIFO"),
        ("folder.pgm", "a directory"),
    ] {
        let yaml = dir.path().join("m.yaml");
        std::fs::write(
            &yaml,
            format!(
                "image: {image}\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
            ),
        )
        .unwrap();
        let e = within_2s(image, move || load(&yaml)).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(image), "{msg}");
        assert!(msg.contains(what), "{msg} should say {what:?}");
    }
}

#[test]
fn devices_directories_and_sockets_are_not_maps() {
    let dir = tempfile::tempdir().unwrap();
    let zero = dir.path().join("zero.pgm");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let random = dir.path().join("random.png");
    std::os::unix::fs::symlink("/dev/urandom", &random).unwrap();
    let folder = dir.path().join("folder.txt");
    std::fs::create_dir(&folder).unwrap();
    let socket = dir.path().join("socket.map");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    for (p, what) in [
        (zero, "a character device"),
        (random, "a character device"),
        (folder, "a directory"),
        (socket, "a socket"),
    ] {
        let q = p.clone();
        let e = within_2s(what, move || load(&q)).unwrap_err();
        expect_not_regular(e, &p, what);
    }
}

#[test]
fn symlinks_resolve_once_and_loops_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.txt");
    std::fs::write(&real, "S..\n..G\n").unwrap();
    let link = dir.path().join("link.txt");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let map = load(&link).unwrap();
    assert_eq!(map.grid.width(), 3);
    let a = dir.path().join("a.txt");
    let b = dir.path().join("b.txt");
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    let e = load(&a).unwrap_err();
    assert!(
        matches!(&e, MapError::Read(ReadError::SymlinkLoop { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("a.txt"), "{e}");
    assert!(e.to_string().contains("symbolic link loop"), "{e}");
}

#[test]
fn a_file_over_the_cap_is_refused_from_its_metadata() {
    let dir = tempfile::tempdir().unwrap();
    // Sparse: the size is in the metadata, no disk or memory is used.
    let big = dir.path().join("big.txt");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(MAX_TEXT_FILE_BYTES + 1).unwrap();
    drop(f);
    let e = load(&big).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(
            &e,
            MapError::Read(ReadError::TooLarge { size, cap, kind: FileKind::Text, .. })
                if *size == MAX_TEXT_FILE_BYTES + 1 && *cap == MAX_TEXT_FILE_BYTES
        ),
        "{msg}"
    );
    assert!(msg.contains("big.txt"), "{msg}");
    assert!(msg.contains("16777217 bytes"), "{msg}");
    assert!(msg.contains("16 MiB (16777216 bytes)"), "{msg}");
    // A raised cap lets it through to the parser (it is all NUL bytes: not a valid grid).
    let options = MapLoadOptions {
        read_limits: ReadLimits {
            text_bytes: 32 << 20,
            text_option: Some("--max-text-mib"),
            ..ReadLimits::default()
        },
        ..MapLoadOptions::default()
    };
    let e = load_map(&big, &options).unwrap_err();
    assert!(!matches!(e, MapError::Read(_)), "{e}");
    // The option that raises the cap is named.
    let limits = ReadLimits {
        text_bytes: 10,
        text_option: Some("--max-text-mib"),
        ..ReadLimits::default()
    };
    let e = read_bounded(&big, FileKind::Text, &limits).unwrap_err();
    assert!(e.to_string().ends_with("; --max-text-mib raises it"), "{e}");
    // Images: a sparse file beyond the image cap.
    let huge = dir.path().join("huge.pgm");
    let f = std::fs::File::create(&huge).unwrap();
    f.set_len(safenav_io::MAX_IMAGE_FILE_BYTES + 1).unwrap();
    drop(f);
    let e = load(&huge).unwrap_err();
    assert!(e.to_string().contains("cap for an image"), "{e}");
    assert!(e.to_string().contains("268435456 cells"), "{e}");
}

/// A reader that, like a file another process keeps appending to, never ends; counts what was
/// pulled from it.
struct Growing {
    pulled: std::sync::Arc<std::sync::atomic::AtomicU64>,
}

impl Read for Growing {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        use std::sync::atomic::Ordering;
        let n = buf.len().min(4096);
        buf[..n].fill(b'.');
        self.pulled.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

#[test]
fn a_file_that_grows_while_read_stops_at_the_cap() {
    use std::sync::atomic::Ordering;
    let pulled = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
    let limits = ReadLimits {
        text_bytes: 1 << 20,
        ..ReadLimits::default()
    };
    let reader = Growing {
        pulled: pulled.clone(),
    };
    // The metadata said 100 bytes; the reader never ends.
    let e = read_capped(reader, 100, Path::new("grows.txt"), FileKind::Text, &limits).unwrap_err();
    assert!(
        matches!(e, ReadError::Grew { cap, .. } if cap == 1 << 20),
        "{e}"
    );
    assert!(e.to_string().contains("grows.txt"), "{e}");
    assert!(e.to_string().contains("grew while being read"), "{e}");
    // At most cap + 1 bytes were ever taken from it (the reader hands out 4 KiB at a time).
    assert!(
        pulled.load(Ordering::Relaxed) <= (1 << 20) + 4096,
        "{pulled:?}"
    );
    // A reader that ends at the cap exactly is fine.
    let ok = read_capped(
        std::io::repeat(b'x').take(1 << 20),
        0,
        Path::new("exact.txt"),
        FileKind::Text,
        &limits,
    )
    .unwrap();
    assert_eq!(ok.len(), 1 << 20);
}

fn dir_entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn an_interrupted_write_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.svg");
    // Fails half-way: nothing under the final name, no temporary file left.
    let e = write_atomic(&path, |w| {
        w.write_all(b"<svg>half")?;
        Err(std::io::Error::other("renderer gave up"))
    })
    .unwrap_err();
    assert!(matches!(e, WriteError::Write { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("run.svg: cannot write: renderer gave up"),
        "{e}"
    );
    assert!(
        dir_entries(dir.path()).is_empty(),
        "{:?}",
        dir_entries(dir.path())
    );
    // A panic in the writer (the process unwinding) cleans up too.
    let p = path.clone();
    let r = std::panic::catch_unwind(move || {
        let _ = write_atomic(&p, |w| {
            w.write_all(b"<svg>half")?;
            panic!("renderer panicked");
        });
    });
    assert!(r.is_err());
    assert!(
        dir_entries(dir.path()).is_empty(),
        "{:?}",
        dir_entries(dir.path())
    );
    // An existing file keeps its contents until a complete one replaces it.
    write_file_atomic(&path, b"old").unwrap();
    let _ = write_atomic(&path, |w| {
        w.write_all(b"new but incomplete")?;
        Err(std::io::Error::other("disk full"))
    });
    assert_eq!(std::fs::read(&path).unwrap(), b"old");
    assert_eq!(dir_entries(dir.path()), ["run.svg"]);
    write_file_atomic(&path, b"new").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"new");
    assert_eq!(dir_entries(dir.path()), ["run.svg"]);
}

#[test]
fn the_guard_commits_or_discards() {
    use std::io::{Seek, SeekFrom};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rec.mcap");
    {
        let mut f = AtomicFile::create(&path).unwrap();
        f.write_all(b"partial recording").unwrap();
        // Dropped without commit: a run that failed.
    }
    assert!(dir_entries(dir.path()).is_empty());
    let mut f = AtomicFile::create(&path).unwrap();
    f.write_all(b"header-XXXX-body").unwrap();
    // Writers that patch a header afterwards (MCAP's summary offsets) can seek.
    f.seek(SeekFrom::Start(7)).unwrap();
    f.write_all(b"1234").unwrap();
    f.seek(SeekFrom::End(0)).unwrap();
    assert!(!path.exists(), "not visible before commit");
    f.commit().unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"header-1234-body");
    assert_eq!(dir_entries(dir.path()), ["rec.mcap"]);
    // Same permissions as a plain File::create in the same folder.
    use std::os::unix::fs::PermissionsExt as _;
    let plain = dir.path().join("plain");
    std::fs::File::create(&plain).unwrap();
    let mode = |p: &PathBuf| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&path), mode(&plain));
}

#[test]
fn unwritable_or_vanished_folders_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    // The folder vanished (or never existed).
    let gone = dir.path().join("gone").join("plan.svg");
    let e = write_file_atomic(&gone, b"x").unwrap_err();
    assert!(matches!(e, WriteError::Create { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("{}: cannot write: ", gone.display())),
        "{msg}"
    );
    assert!(msg.contains("No such file or directory"), "{msg}");
    // A folder nobody can create files in (even root cannot in /proc).
    let e = write_file_atomic("/proc/plan.svg", b"x").unwrap_err();
    assert!(
        e.to_string().starts_with("/proc/plan.svg: cannot write: "),
        "{e}"
    );
    // The "folder" is a file.
    let file = dir.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let e = write_file_atomic(file.join("plan.svg"), b"x").unwrap_err();
    assert!(e.to_string().contains("Not a directory"), "{e}");
    // The final name is a folder: the finished file cannot be moved there, nothing is left.
    let taken = dir.path().join("taken.svg");
    std::fs::create_dir(&taken).unwrap();
    let e = write_file_atomic(&taken, b"x").unwrap_err();
    assert!(matches!(e, WriteError::Commit { .. }), "{e}");
    assert!(e.to_string().contains("taken.svg: cannot write"), "{e}");
    assert_eq!(dir_entries(dir.path()), ["file", "taken.svg"]);
}

#[test]
fn real_maps_still_load_through_the_bounded_reader() {
    for rel in [
        "ros/warehouse.yaml",
        "ros/TenByTen.yaml",
        "movingai/dao/arena.map",
    ] {
        let p = common::data(rel);
        load(&p).unwrap_or_else(|e| panic!("{rel}: {e}"));
    }
}
