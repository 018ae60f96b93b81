//! Running the `srmc` binary from tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// The workspace root, where `stdlib/` and `examples/` live.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Runs `srmc` with `args` in the workspace root, feeding `stdin` if given.
pub fn srmc(args: &[&str], stdin: Option<&str>) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_srmc"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("srmc starts");
    let mut pipe = child.stdin.take().unwrap();
    if let Some(text) = stdin {
        // A command may stop before it reads all of its input (a usage
        // error, say): the pipe is then closed under the writer.
        match pipe.write_all(text.as_bytes()) {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
            written => written.unwrap(),
        }
    }
    drop(pipe);
    child.wait_with_output().expect("srmc runs")
}

/// The exit code.
pub fn code(o: &Output) -> i32 {
    o.status.code().expect("srmc exits normally")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh temporary directory for one test, under the target directory.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Builds `src` into `dir/name.srmb` and returns its path.
pub fn build(dir: &Path, name: &str, src: &str) -> String {
    let rules = dir.join(format!("{name}.srm"));
    std::fs::write(&rules, src).unwrap();
    let out = dir.join(format!("{name}.srmb"));
    let o = srmc(
        &[
            "build",
            rules.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    out.to_str().unwrap().to_string()
}

/// Records setup 6, scenario 0 (5 robots) with `rules` into `dir/name`;
/// the recording's path.
pub fn record(dir: &Path, rules: &str, name: &str, seed: &str) -> String {
    let path = dir.join(name).to_str().unwrap().to_string();
    let o = srmc(
        &[
            "sim", rules, "--setup", "6", "--seed", seed, "--record", &path,
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("recorded the decisions to"),
        "{}",
        stderr(&o)
    );
    path
}
