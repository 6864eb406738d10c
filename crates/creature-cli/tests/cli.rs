//! The `creature` binary end to end: outputs, and clear one-line errors on bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn creature(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_creature")).args(args).output().expect("the binary runs")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("creature-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success(), "expected failure");
    let e = stderr(o);
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e:?}");
    assert!(e.contains(needle), "{e:?} should mention {needle:?}");
    assert!(!e.contains("panicked"), "{e}");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn new_is_deterministic_and_genome_file_regenerates_it() {
    let d = tmpdir("new");
    let (a, b, c) = (d.join("a.glb"), d.join("b.glb"), d.join("c.glb"));
    assert!(creature(&["new", "--kind", "flying", "--seed", "77", "-o", s(&a)]).status.success());
    assert!(creature(&["new", "-k", "flying", "-s", "77", "-o", s(&b)]).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());

    let g = creature(&["genome", "--kind", "flying", "--seed", "77"]);
    assert!(g.status.success());
    let gpath = d.join("g.json");
    std::fs::write(&gpath, &g.stdout).unwrap();
    assert!(creature(&["new", "--genome", s(&gpath), "-o", s(&c)]).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());

    let i = creature(&["inspect", s(&a)]);
    assert!(i.status.success());
    let text = String::from_utf8_lossy(&i.stdout);
    for key in [
        "kind         flying",
        "seed         77",
        "vertices",
        "triangles",
        "joints",
        "sockets",
        "scale",
        "speed",
        "ride height",
        "bodies",
    ] {
        assert!(text.contains(key), "inspect lacks {key}: {text}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// `--encoding` picks how the file stores numbers: quantized (the default, declaring
/// `KHR_mesh_quantization`), compact and precise (core glTF 2.0), each larger than the last;
/// `inspect` reads all three alike; a bad value is a one-line error that names the choices.
#[test]
fn encoding_flag_picks_the_encoding_and_a_bad_one_is_refused() {
    let d = tmpdir("encoding");
    let mut sizes = Vec::new();
    for enc in ["default", "quantized", "compact", "precise"] {
        let out = d.join(format!("{enc}.glb"));
        let mut args = vec!["new", "-k", "swimming", "-s", "5", "-o", s(&out)];
        if enc != "default" {
            args.extend(["--encoding", enc]);
        }
        assert!(creature(&args).status.success(), "{enc}");
        let glb = std::fs::read(&out).unwrap();
        let (json, _) = split_glb(&glb);
        let required = json["extensionsRequired"].as_array().cloned().unwrap_or_default();
        assert_eq!(!required.is_empty(), matches!(enc, "default" | "quantized"), "{enc}: {required:?}");
        let i = creature(&["inspect", s(&out)]);
        assert!(i.status.success(), "{enc}: {}", stderr(&i));
        assert!(String::from_utf8_lossy(&i.stdout).contains("kind         swimming"));
        sizes.push(glb.len());
    }
    assert_eq!(sizes[0], sizes[1], "quantized is the default");
    assert!(sizes[1] < sizes[2] && sizes[2] < sizes[3], "{sizes:?}");
    let b = d.join("batch");
    assert!(creature(&["batch", "-k", "flying", "-n", "2", "--out", s(&b), "--encoding", "compact"]).status.success());
    let (json, _) = split_glb(&std::fs::read(b.join("flying_000001.glb")).unwrap());
    assert!(json.get("extensionsRequired").is_none());
    let o = creature(&["new", "-s", "1", "-o", s(&d.join("x.glb")), "--encoding", "zip"]);
    assert_bounded_error(&o, 2, "expected quantized, compact or precise");
    assert!(!d.join("x.glb").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn batch_writes_one_file_per_seed_and_an_index() {
    let d = tmpdir("batch");
    let out = d.join("fish");
    let o = creature(&["batch", "--kind", "swimming", "--count", "6", "--start", "10", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let index: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("index.json")).unwrap()).unwrap();
    let list = index["creatures"].as_array().unwrap();
    assert_eq!(list.len(), 6);
    for (n, e) in list.iter().enumerate() {
        assert_eq!(e["seed"].as_u64().unwrap(), 10 + n as u64);
        let file = out.join(e["file"].as_str().unwrap());
        let single = d.join("single.glb");
        assert!(creature(&["new", "-k", "swimming", "-s", &(10 + n).to_string(), "-o", s(&single)]).status.success());
        assert_eq!(std::fs::read(&file).unwrap(), std::fs::read(&single).unwrap(), "batch and new agree");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_flags_kinds_and_numbers_are_one_line_errors() {
    assert_one_line_error(&creature(&["new", "--bogus"]), "--bogus");
    assert_one_line_error(&creature(&["new", "--kind", "crawling", "-o", "x.glb"]), "crawling");
    assert_one_line_error(&creature(&["genome", "--seed", "minus-one"]), "minus-one");
    assert_one_line_error(&creature(&["frobnicate"]), "frobnicate");
    assert_one_line_error(&creature(&["batch", "--count", "0", "--out", "/tmp/never-made-creature"]), "--count");
    assert!(!Path::new("/tmp/never-made-creature").exists());
}

#[test]
fn bad_genome_file_names_the_file_and_field_and_writes_nothing() {
    let d = tmpdir("badgenome");
    let out = d.join("out.glb");
    let g = creature(&["genome", "--kind", "walking", "--seed", "3"]);
    let mut v: serde_json::Value = serde_json::from_slice(&g.stdout).unwrap();
    v["scale"] = 9.0.into();
    let bad = d.join("bad.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let o = creature(&["new", "--genome", s(&bad), "-o", s(&out)]);
    assert_one_line_error(&o, "`scale`");
    assert!(stderr(&o).contains("bad.json") && stderr(&o).contains("[0.5, 2]"));
    assert!(!out.exists());

    std::fs::write(&bad, "{ not json").unwrap();
    assert_one_line_error(&creature(&["new", "--genome", s(&bad), "-o", s(&out)]), "bad.json");
    assert_one_line_error(&creature(&["new", "--genome", s(&d.join("missing.json")), "-o", s(&out)]), "missing.json");
    assert!(!out.exists());

    std::fs::write(&bad, b"garbage").unwrap();
    assert_one_line_error(&creature(&["inspect", s(&bad)]), "bad.json");

    // A huge string in a genome file is quoted only in part.
    v["kind"] = "k".repeat(100_000).into();
    std::fs::write(&bad, v.to_string()).unwrap();
    let o = creature(&["new", "--genome", s(&bad), "-o", s(&out)]);
    assert_one_line_error(&o, "bad.json");
    assert!(stderr(&o).chars().count() <= 301, "bounded: {} chars", stderr(&o).chars().count());
    assert!(!out.exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn unwritable_output_is_an_error_with_nothing_half_written() {
    let d = tmpdir("unwritable");
    let target = d.join("no/such/dir/out.glb");
    assert_one_line_error(&creature(&["new", "-s", "1", "-o", s(&target)]), "no/such/dir/out.glb");
    // A directory where the file should go.
    let o = creature(&["new", "-s", "1", "-o", s(&d)]);
    assert!(!o.status.success());
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
    assert!(left.is_empty(), "nothing left behind: {left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

// ---- Hardening: output streams, usage errors, seeds, output paths, hostile files ----

/// One line of at most 300 characters on stderr, no panic, and the given exit code.
fn assert_bounded_error(o: &Output, code: i32, needle: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit code, stderr {e:?}");
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e:?}");
    assert!(e.trim_end().chars().count() <= 300, "bounded: {} chars", e.chars().count());
    assert!(e.contains(needle), "{e:?} should mention {needle:?}");
    assert!(!e.contains("panicked"), "{e}");
}

fn creature_with_stdout(args: &[&str], stdout: impl Into<std::process::Stdio>) -> Output {
    Command::new(env!("CARGO_BIN_EXE_creature"))
        .args(args)
        .stdout(stdout)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("the binary runs")
}

#[test]
fn a_full_disk_on_stdout_is_one_error_line_and_exit_1() {
    let d = tmpdir("devfull");
    let glb = d.join("a.glb");
    assert!(creature(&["new", "-s", "1", "-o", s(&glb)]).status.success());
    for args in [
        vec!["genome", "--seed", "1"],
        vec!["inspect", s(&glb)],
        vec!["new", "-s", "2", "-o", s(&d.join("b.glb"))],
        vec!["audit", "--count", "1"],
        vec!["audit", "--variety", "--count", "2", "--kind", "swimming"],
        vec!["batch", "--count", "1", "--out", s(&d.join("herd"))],
    ] {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = creature_with_stdout(&args, full);
        assert_bounded_error(&o, 1, "cannot write to standard output");
        assert!(stderr(&o).contains("No space left"), "{args:?}: {}", stderr(&o));
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_closed_pipe_on_stdout_ends_quietly() {
    let d = tmpdir("pipe");
    let glb = d.join("a.glb");
    assert!(creature(&["new", "-s", "1", "-o", s(&glb)]).status.success());
    for args in [
        vec!["genome", "--seed", "1"],
        vec!["inspect", s(&glb)],
        vec!["new", "-s", "2", "-o", s(&d.join("b.glb"))],
        vec!["audit", "--count", "1"],
        vec!["--help"],
    ] {
        // The reading end is closed before the program starts: its first write finds no reader.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = creature_with_stdout(&args, writer);
        assert_eq!(stderr(&o), "", "{args:?}: nothing on stderr");
        #[cfg(unix)]
        {
            use std::os::unix::process::ExitStatusExt;
            assert!(o.status.success() || o.status.signal() == Some(13), "{args:?}: {:?}", o.status);
        }
        #[cfg(not(unix))]
        assert!(o.status.success(), "{args:?}: {:?}", o.status);
    }
    // A failing audit (the thesis' placement leaves walkers unbalanced) still fails when
    // nobody reads its table.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = creature_with_stdout(&["audit", "--thesis", "--count", "40"], writer);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("checks below 100%"), "{}", stderr(&o));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn usage_errors_name_the_argument_on_one_line_with_exit_2() {
    let o = creature(&["new", "--seed", "1"]);
    assert_bounded_error(&o, 2, "missing required argument --output");
    let o = creature(&["inspect"]);
    assert_bounded_error(&o, 2, "missing required argument <FILE>");
    let o = creature(&["batch", "--out", "x"]);
    assert_bounded_error(&o, 2, "--count");
    let o = creature(&["new", "--kind", "crawling", "-o", "x.glb"]);
    assert_bounded_error(&o, 2, "expected walking, flying or swimming");
    // clap's tip, on its own line in clap's message, joins the one line.
    assert_bounded_error(&creature(&["new", "--sed", "1", "-o", "x.glb"]), 2, "similar argument exists: '--seed'");
    // A long bad value is quoted only in part.
    let long = "z".repeat(5000);
    assert_bounded_error(&creature(&["genome", "--seed", &long]), 2, "zzzz");

    for flag in ["--help", "--version"] {
        let o = creature(&[flag]);
        assert_eq!(o.status.code(), Some(0), "{flag}");
        assert!(String::from_utf8_lossy(&o.stdout).contains("creature"), "{flag}");
        assert_eq!(stderr(&o), "");
    }
    let o = creature(&["new", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("--output"));
}

/// `audit --variety`: a header and one line per kind (or the one `--kind`), six fractions each
/// (side, top and mean, fitted and at one scale), the mean that of side and top; the same seeds
/// give the same figures; bad counts and the checks' flags are refused on one line.
#[test]
fn audit_variety_prints_a_line_per_kind_and_refuses_bad_counts() {
    let o = creature(&["audit", "--variety", "-n", "20"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(text.starts_with("variety: 20 seeds (0 to 19) per kind, 190 pairs"), "{text}");
    let row = |text: &str, kind: &str| -> Vec<f64> {
        let line = text.lines().find(|l| l.starts_with(kind)).unwrap_or_else(|| panic!("no {kind} line: {text}"));
        line.split_whitespace().skip(1).map(|x| x.parse().unwrap()).collect()
    };
    for kind in ["walking", "flying", "swimming"] {
        let r = row(&text, kind);
        assert_eq!(r.len(), 6, "{kind}: {r:?}");
        assert!(r.iter().all(|&x| x > 0.0 && x < 1.0), "{kind}: {r:?}");
        assert!((r[2] - 0.5 * (r[0] + r[1])).abs() <= 1e-4 && (r[5] - 0.5 * (r[3] + r[4])).abs() <= 1e-4, "{r:?}");
    }
    let one = creature(&["audit", "--variety", "-n", "20", "--kind", "flying"]);
    assert!(one.status.success(), "{}", stderr(&one));
    let one = String::from_utf8_lossy(&one.stdout).into_owned();
    assert!(!one.contains("walking") && !one.contains("swimming"), "{one}");
    assert_eq!(row(&one, "flying"), row(&text, "flying"));

    for n in ["0", "1", "2001"] {
        assert_bounded_error(&creature(&["audit", "--variety", "-n", n]), 1, "--count");
    }
    let max = u64::MAX.to_string();
    assert_bounded_error(&creature(&["audit", "--variety", "--start", &max, "-n", "2"]), 1, "--start");
    assert_bounded_error(&creature(&["audit", "--variety", "--motion"]), 2, "--motion");
    assert_bounded_error(&creature(&["audit", "--variety", "--thesis"]), 2, "--thesis");
}

#[test]
fn the_largest_seed_works_for_batch_and_audit_as_for_new() {
    let max = u64::MAX.to_string();
    let d = tmpdir("maxseed");
    let out = d.join("herd");
    let o = creature(&["batch", "--start", &max, "--count", "1", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let single = d.join("single.glb");
    assert!(creature(&["new", "-s", &max, "-o", s(&single)]).status.success());
    let index: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("index.json")).unwrap()).unwrap();
    assert_eq!(index["creatures"][0]["seed"].as_u64(), Some(u64::MAX));
    let file = out.join(index["creatures"][0]["file"].as_str().unwrap());
    assert_eq!(std::fs::read(file).unwrap(), std::fs::read(&single).unwrap());

    let before = (u64::MAX - 1).to_string();
    let o = creature(&["audit", "--start", &before, "--count", "2"]);
    // The audit may find a check short of 100% for these seeds (exit 1), but it runs them.
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains(&format!("seeds {before} to {max}")), "{text} {}", stderr(&o));
    assert!(!stderr(&o).contains("largest seed"), "{}", stderr(&o));

    // One past the end is refused, naming the arguments.
    assert_bounded_error(&creature(&["audit", "--start", &max, "--count", "2"]), 1, "--count");
    assert_bounded_error(&creature(&["batch", "--start", &max, "--count", "2", "--out", s(&out)]), 1, "--start");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_250_byte_file_name_is_written_and_nothing_else_is_left() {
    let d = tmpdir("longname");
    let name = format!("{}.glb", "a".repeat(246));
    assert_eq!(name.len(), 250);
    let o = creature(&["new", "-s", "5", "-o", s(&d.join(&name))]);
    assert!(o.status.success(), "{}", stderr(&o));
    let left: Vec<String> =
        std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(left, vec![name.clone()]);
    assert_eq!(&std::fs::read(d.join(&name)).unwrap()[0..4], b"glTF");
    std::fs::remove_dir_all(&d).unwrap();
}

#[cfg(unix)]
#[test]
fn output_to_dev_null_writes_through_and_keeps_the_device() {
    use std::os::unix::fs::FileTypeExt;
    let o = creature(&["new", "-s", "1", "-o", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(m.file_type().is_char_device(), "/dev/null is still a character device");
    // The device takes no temporary file beside it.
    let strays: Vec<_> = std::fs::read_dir("/dev")
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().starts_with(".creature-"))
        .collect();
    assert!(strays.is_empty(), "{strays:?}");
    // A full device is an error, not a replaced file.
    let o = creature(&["new", "-s", "1", "-o", "/dev/full"]);
    assert_bounded_error(&o, 1, "/dev/full");
    assert!(std::fs::symlink_metadata("/dev/full").unwrap().file_type().is_char_device());
}

#[cfg(target_os = "linux")]
#[test]
fn output_to_a_fifo_writes_through_and_keeps_the_fifo() {
    use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
    let d = tmpdir("fifo");
    let fifo = d.join("pipe.glb");
    assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs").success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = creature(&["new", "-s", "6", "-o", s(&fifo)]);
    // Should the program not have opened the FIFO, release the waiting reader (O_NONBLOCK:
    // this fails at once when no reader waits).
    let _ = std::fs::OpenOptions::new().write(true).custom_flags(0o4000).open(&fifo);
    let got = reader.join().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let want = d.join("want.glb");
    assert!(creature(&["new", "-s", "6", "-o", s(&want)]).status.success());
    assert_eq!(got, std::fs::read(&want).unwrap(), "the reader got the whole file");
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "still a FIFO");
    std::fs::remove_dir_all(&d).unwrap();
}

#[cfg(unix)]
#[test]
fn output_through_a_symlink_replaces_the_target_and_keeps_the_link() {
    let d = tmpdir("symlink");
    let real = d.join("real.glb");
    let link = d.join("link.glb");
    std::fs::write(&real, b"old").unwrap();
    std::os::unix::fs::symlink("real.glb", &link).unwrap();
    let o = creature(&["new", "-s", "3", "-o", s(&link)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link stays a link");
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real.glb"));
    let want = d.join("want.glb");
    assert!(creature(&["new", "-s", "3", "-o", s(&want)]).status.success());
    assert_eq!(std::fs::read(&real).unwrap(), std::fs::read(&want).unwrap(), "the target holds the new file");

    // A dangling link: the file it names is created, the link kept.
    let dangling = d.join("dangling.glb");
    std::os::unix::fs::symlink(d.join("made.glb"), &dangling).unwrap();
    assert!(creature(&["new", "-s", "3", "-o", s(&dangling)]).status.success());
    assert!(std::fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read(d.join("made.glb")).unwrap(), std::fs::read(&want).unwrap());

    // A loop of links is an error that leaves both links alone.
    std::os::unix::fs::symlink("loop_b.glb", d.join("loop_a.glb")).unwrap();
    std::os::unix::fs::symlink("loop_a.glb", d.join("loop_b.glb")).unwrap();
    assert_bounded_error(&creature(&["new", "-s", "3", "-o", s(&d.join("loop_a.glb"))]), 1, "symbolic links");
    assert_eq!(std::fs::read_link(d.join("loop_a.glb")).unwrap(), Path::new("loop_b.glb"));

    let mut left: Vec<String> =
        std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    left.sort();
    let want_left = ["dangling.glb", "link.glb", "loop_a.glb", "loop_b.glb", "made.glb", "real.glb", "want.glb"];
    assert_eq!(left, want_left, "no temporary files left");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn batch_and_others_refuse_bad_places_and_counts_on_one_line() {
    let d = tmpdir("badplaces");
    let file = d.join("taken");
    std::fs::write(&file, b"keep me").unwrap();
    assert_bounded_error(&creature(&["batch", "--count", "1", "--out", s(&file)]), 1, "not a directory");
    assert_eq!(std::fs::read(&file).unwrap(), b"keep me");
    assert_bounded_error(&creature(&["batch", "--count", "1", "--out", s(&file.join("sub"))]), 1, "taken/sub");
    assert_bounded_error(&creature(&["batch", "--count", "1", "--out", "/proc/creature-never"]), 1, "/proc");
    assert_bounded_error(&creature(&["audit", "--count", "0"]), 1, "--count");
    assert_bounded_error(&creature(&["bench", "--count", "0"]), 1, "--count");
    assert_bounded_error(&creature(&["bench", "--count", "1", "--batch", "0"]), 1, "--batch");
    assert_bounded_error(&creature(&["new", "-s", "1", "-o", "/proc/creature-never.glb"]), 1, "/proc");
    assert_bounded_error(&creature(&["inspect", s(&d)]), 1, "cannot read");
    // An endless genome file is refused after a bounded read.
    assert_bounded_error(&creature(&["new", "--genome", "/dev/zero", "-o", s(&d.join("z.glb"))]), 1, "larger than");
    assert!(!d.join("z.glb").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

// ---- Broken .glb files: a real export, edited ----

/// The JSON chunk and the BIN chunk of a GLB written by `creature`.
fn split_glb(glb: &[u8]) -> (serde_json::Value, Vec<u8>) {
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let json = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin = glb[20 + json_len + 8..].to_vec();
    (json, bin)
}

/// A GLB of the JSON and BIN chunks, padded and with correct lengths.
fn join_glb(json: &serde_json::Value, bin: &[u8]) -> Vec<u8> {
    creature_gltf::pack_glb(&serde_json::to_vec(json).unwrap(), bin.to_vec())
}

fn set_header_length(glb: &mut [u8]) {
    let n = glb.len() as u32;
    glb[8..12].copy_from_slice(&n.to_le_bytes());
}

#[test]
fn broken_glb_files_are_refused_with_one_line_naming_the_problem() {
    let d = tmpdir("brokenglb");
    let good = d.join("good.glb");
    assert!(creature(&["new", "-k", "walking", "-s", "4", "-o", s(&good)]).status.success());
    let glb = std::fs::read(&good).unwrap();
    let (json, bin) = split_glb(&glb);
    assert!(join_glb(&json, &bin).len().is_multiple_of(4));
    assert!(creature(&["inspect", s(&good)]).status.success());
    // The unedited round trip reads: the edits below are what breaks each file.
    let same = d.join("same.glb");
    std::fs::write(&same, join_glb(&json, &bin)).unwrap();
    assert!(creature(&["inspect", s(&same)]).status.success(), "{}", stderr(&creature(&["inspect", s(&same)])));

    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut j = json.clone();
        f(&mut j);
        join_glb(&j, &bin)
    };
    let position = json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].as_u64().unwrap() as usize;
    let root = json["scenes"][0]["nodes"][0].as_u64().unwrap() as usize;
    let child = json["nodes"][root]["children"][0].as_u64().unwrap();

    let mut trailing = glb.clone();
    trailing.extend_from_slice(b"garbage!garbage!");
    let mut trailing_counted = trailing.clone();
    set_header_length(&mut trailing_counted);
    let mut stray = glb.clone();
    stray.extend_from_slice(b"xyz");
    set_header_length(&mut stray);
    let mut short_header = glb.clone();
    short_header[8..12].copy_from_slice(&(glb.len() as u32 - 4).to_le_bytes());
    let mut long_json = glb.clone();
    long_json[12..16].copy_from_slice(&(glb.len() as u32).to_le_bytes());
    let mut bin_first = glb.clone();
    bin_first[16..20].copy_from_slice(b"BIN\0");
    let mut long_bin = glb.clone();
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    long_bin[20 + json_len..24 + json_len].copy_from_slice(&(bin.len() as u32 + 8).to_le_bytes());

    let accessor = format!("accessor {position} ");
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("huge_count", edit(&|j| j["accessors"][position]["count"] = 4_294_967_295u64.into()), &accessor),
        ("own_child", edit(&|j| j["nodes"][root]["children"] = vec![root].into()), "its own child"),
        (
            "cycle",
            edit(&|j| {
                let c = &mut j["nodes"][child as usize];
                let mut kids = c.get("children").cloned().unwrap_or_else(|| serde_json::json!([]));
                kids.as_array_mut().unwrap().push(root.into());
                c["children"] = kids;
            }),
            "cycle",
        ),
        ("short_header", short_header, "header gives a length"),
        ("trailing", trailing, "header gives a length"),
        ("trailing_counted", trailing_counted, "chunk 2"),
        ("stray", stray, "stray bytes"),
        ("long_json_chunk", long_json, "chunk 0"),
        ("bin_first", bin_first, "first chunk is not JSON"),
        ("long_bin_chunk", long_bin, "chunk 1"),
        ("bin_vs_buffer", edit(&|j| j["buffers"][0]["byteLength"] = (bin.len() + 64).into()), "BIN chunk holds"),
        ("view_past_buffer", edit(&|j| j["bufferViews"][0]["byteOffset"] = (bin.len()).into()), "buffer view 0"),
        ("truncated", glb[..glb.len() / 2].to_vec(), "header gives a length"),
        ("tiny", b"glTF\x02\0\0".to_vec(), "header"),
        (
            "huge_genome_string",
            edit(&|j| j["asset"]["extras"]["creature"]["genome"]["kind"] = "k".repeat(100_000).into()),
            "genome",
        ),
        (
            "huge_genome_value",
            edit(&|j| j["asset"]["extras"]["creature"]["genome"]["scale"] = "9".repeat(100_000).into()),
            "genome",
        ),
    ];
    for (name, bytes, needle) in cases {
        let path = d.join(format!("{name}.glb"));
        std::fs::write(&path, &bytes).unwrap();
        let o = creature(&["inspect", s(&path)]);
        assert_bounded_error(&o, 1, needle);
        assert!(stderr(&o).contains(&format!("{name}.glb")), "names the file: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{name}: nothing printed");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bench_reports_single_and_batched_ticks_and_throughput_per_kind() {
    let o = creature(&["bench", "--count", "2", "--batch", "40"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["threads"].as_u64().unwrap() >= 1);
    for kind in ["walking", "flying", "swimming"] {
        let k = &v["kinds"][kind];
        assert_eq!(k["batch_size"], 40, "{kind}");
        for key in [
            "build_ms_median",
            "tick_us_median",
            "batched_tick_us_median",
            "batched_tick_us_median_all_threads",
            "singles_tick_us_median",
            "batch_per_s",
            "glb_kb_mean",
        ] {
            let x = k[key].as_f64().unwrap_or_else(|| panic!("{kind}: no {key}"));
            assert!(x.is_finite() && x > 0.0, "{kind}: {key} = {x}");
        }
    }
}
