//! The robustness table's cases for bounded input and atomic output: paths that name something
//! other than a regular file (FIFOs, devices, folders, sockets, symlink loops), files beyond the
//! size caps, `--resolution` where a scenario or ROS map sets its own, numbers that are not
//! numbers, and output folders that cannot be written.

use std::path::Path;

use super::{Case, Expect};

/// Something that is not a regular file, made in a case's directory before the run.
#[derive(Clone, Copy)]
pub enum Special {
    /// A FIFO with no writer: a plain `open` for reading blocks until one comes.
    Fifo,
    /// A symbolic link to this target.
    Symlink(&'static str),
    /// A folder.
    Dir,
    /// A Unix socket.
    Socket,
    /// A sparse regular file of this many bytes (no disk or memory used).
    Sparse(u64),
}

/// Makes `special` in `dir`; returns what must stay alive during the run (socket listeners).
pub fn make_special(
    dir: &Path,
    special: &[(&'static str, Special)],
) -> Vec<Box<dyn std::any::Any>> {
    let mut keep: Vec<Box<dyn std::any::Any>> = Vec::new();
    for &(name, s) in special {
        let p = dir.join(name);
        match s {
            Special::Fifo => {
                use std::os::unix::ffi::OsStrExt as _;
                let c = std::ffi::CString::new(p.as_os_str().as_bytes()).unwrap();
                // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
                assert_eq!(
                    unsafe { libc::mkfifo(c.as_ptr(), 0o644) },
                    0,
                    "mkfifo {name}"
                );
            }
            Special::Symlink(target) => std::os::unix::fs::symlink(target, &p).unwrap(),
            Special::Dir => std::fs::create_dir(&p).unwrap(),
            Special::Socket => {
                keep.push(Box::new(
                    std::os::unix::net::UnixListener::bind(&p).unwrap(),
                ));
            }
            Special::Sparse(len) => std::fs::File::create(&p).unwrap().set_len(len).unwrap(),
        }
    }
    keep
}

const TEN_YAML_IMAGE: &str = "resolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

fn ros_yaml_with_image(image: &str) -> Vec<u8> {
    format!("image: {image}\n{TEN_YAML_IMAGE}").into_bytes()
}

fn special_case(
    what: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    special: Vec<(&'static str, Special)>,
    args: &str,
    expect: Expect,
) -> Case {
    Case {
        what,
        files,
        special,
        args: args.split_whitespace().map(Into::into).collect(),
        expect,
    }
}

/// A scenario on the paper-20 map with `extra` TOML before its `[map]` table.
fn scenario_on_paper_20(extra: &str) -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("s.toml", super::scenario(extra)),
        ("paper-20.txt", super::paper_20_txt()),
    ]
}

pub fn cases() -> Vec<Case> {
    use Expect::Error;
    use Special::{Dir, Fifo, Socket, Sparse, Symlink};
    let text_cap = 16u64 << 20;
    vec![
        // --- bounded input: only regular files, within their caps ---
        special_case(
            "map is a FIFO with no writer (must not block)",
            vec![],
            vec![("fifo.pgm", Fifo)],
            "plan --map fifo.pgm",
            Error("fifo.pgm: is a FIFO (named pipe), not a regular file"),
        ),
        special_case(
            "map is /dev/zero (never ends)",
            vec![],
            vec![("zero.pgm", Symlink("/dev/zero"))],
            "plan --map zero.pgm",
            Error("zero.pgm: is a character device"),
        ),
        special_case(
            "map is /dev/urandom (never ends)",
            vec![],
            vec![("random.png", Symlink("/dev/urandom"))],
            "plan --map random.png",
            Error("random.png: is a character device"),
        ),
        special_case(
            "ROS YAML image is /dev/zero",
            vec![("m.yaml", ros_yaml_with_image("/dev/zero"))],
            vec![],
            "plan --map m.yaml",
            Error("/dev/zero: is a character device"),
        ),
        special_case(
            "ROS YAML image is a FIFO with no writer",
            vec![("m.yaml", ros_yaml_with_image("fifo.pgm"))],
            vec![("fifo.pgm", Fifo)],
            "plan --map m.yaml",
            Error("fifo.pgm: is a FIFO"),
        ),
        special_case(
            "ROS YAML image is a folder",
            vec![("m.yaml", ros_yaml_with_image("images"))],
            vec![("images", Dir)],
            "plan --map m.yaml",
            Error("images: is a directory"),
        ),
        special_case(
            "map is a folder",
            vec![],
            vec![("maps.txt", Dir)],
            "plan --map maps.txt",
            Error("maps.txt: is a directory, not a regular file"),
        ),
        special_case(
            "map is a socket",
            vec![],
            vec![("m.map", Socket)],
            "plan --map m.map",
            Error("m.map: is a socket"),
        ),
        special_case(
            "map is a symlink loop",
            vec![],
            vec![("a.txt", Symlink("b.txt")), ("b.txt", Symlink("a.txt"))],
            "plan --map a.txt",
            Error("a.txt: cannot read file: symbolic link loop"),
        ),
        special_case(
            "text map over the 16 MiB cap (sparse file)",
            vec![],
            vec![("big.txt", Sparse(text_cap + 1))],
            "plan --map big.txt",
            Error("--max-text-mib raises it"),
        ),
        special_case(
            "text map over the cap, cap raised with --max-text-mib",
            vec![],
            vec![("big.txt", Sparse(text_cap + 1))],
            "plan --map big.txt --max-text-mib 32",
            Error("big.txt:1:"),
        ),
        special_case(
            "image over the image cap (sparse 3 GiB PGM)",
            vec![],
            vec![("huge.pgm", Sparse(3 << 30))],
            "plan --map huge.pgm",
            Error("cap for an image"),
        ),
        special_case(
            "--max-text-mib zero",
            vec![],
            vec![],
            "plan --map builtin:paper-20 --max-text-mib 0",
            Error("--max-text-mib"),
        ),
        special_case(
            "scenario file is a FIFO with no writer",
            vec![],
            vec![("s.toml", Fifo)],
            "simulate --scenario s.toml",
            Error("s.toml: is a FIFO"),
        ),
        special_case(
            "scenario's map is /dev/zero",
            vec![(
                "s.toml",
                b"name = \"h\"\n[map]\nfile = \"zero.map\"\n".to_vec(),
            )],
            vec![("zero.map", Symlink("/dev/zero"))],
            "simulate --scenario s.toml",
            Error("zero.map: is a character device"),
        ),
        special_case(
            "Moving AI .scen is a FIFO with no writer",
            vec![("m.map", super::read_data("movingai/dao/arena.map"))],
            vec![("m.scen", Fifo)],
            "movingai --map m.map --scen m.scen",
            Error("m.scen: is a FIFO"),
        ),
        // --- --resolution where the map has its own ---
        special_case(
            "--resolution with a built-in scenario",
            vec![],
            vec![],
            "plan --map builtin:paper-20 --resolution 0.1",
            Error("--resolution 0.1 cannot be used with builtin:paper-20"),
        ),
        special_case(
            "--resolution with a scenario file",
            scenario_on_paper_20(""),
            vec![],
            "plan --map s.toml --resolution 0.1",
            Error("--resolution 0.1 cannot be used with s.toml"),
        ),
        special_case(
            "--resolution with a ROS map YAML",
            vec![
                ("m.yaml", ros_yaml_with_image("TenByTen.pgm")),
                ("TenByTen.pgm", super::read_data("ros/TenByTen.pgm")),
            ],
            vec![],
            "plan --map m.yaml --resolution 0.1",
            Error("a ROS map YAML has its own `resolution`"),
        ),
        // --- numbers (start.position_m NaN: see the scenario cases above) ---
        special_case(
            "scenario start.position_m 1e300",
            scenario_on_paper_20("[start]\nposition_m = [1e300, 1.0]\n"),
            vec![],
            "simulate --scenario s.toml",
            Error("[1e300, 1] is outside the map"),
        ),
        special_case(
            "scenario robot.radius_m 1e300 (library message, scientific)",
            scenario_on_paper_20("[robot]\nradius_m = 1e300\n"),
            vec![],
            "simulate --scenario s.toml",
            Error("robot radius 1e300 m"),
        ),
        special_case(
            "scenario simulation.max_time_s 1e300",
            scenario_on_paper_20("[simulation]\nmax_time_s = 1e300\n"),
            vec![],
            "simulate --scenario s.toml",
            Error("= 1e301 steps"),
        ),
        special_case(
            "--start 1e300,1",
            vec![],
            vec![],
            "plan --map builtin:paper-20 --start 1e300,1",
            Error("--start 1e300,1 m is outside the map"),
        ),
        // --- atomic output ---
        special_case(
            "plan --out in a folder nobody can write (/proc)",
            vec![],
            vec![],
            "plan --map builtin:paper-20 --out /proc/safenav-out",
            Error("/proc/safenav-out: cannot create the output folder"),
        ),
        special_case(
            "plan --out whose parent is a file",
            vec![("file", b"x".to_vec())],
            vec![],
            "plan --map builtin:paper-20 --out file/figures",
            Error("file/figures: cannot create the output folder"),
        ),
        special_case(
            "plan --out where plan.svg is a folder",
            vec![],
            vec![("out", Dir), ("out/plan.svg", Dir)],
            "plan --map builtin:paper-20 --out out --json",
            Error("plan.svg"),
        ),
    ]
}
