//! `creature studio`: listens on 127.0.0.1 unless --host says otherwise and serves the API.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, Stdio};

#[test]
fn studio_binds_localhost_and_answers() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_creature"))
        .args(["studio", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let addr = line.split("http://").nth(1).and_then(|s| s.split('/').next()).unwrap_or("").to_owned();
    assert!(addr.starts_with("127.0.0.1:"), "{line}");
    let mut s = std::net::TcpStream::connect(&addr).unwrap();
    write!(s, "GET /api/random?kind=flying&seed=3 HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n").unwrap();
    let mut reply = String::new();
    s.read_to_string(&mut reply).unwrap();
    child.kill().unwrap();
    let _ = child.wait();
    assert!(reply.starts_with("HTTP/1.1 200"), "{reply}");
    let body = reply.split("\r\n\r\n").nth(1).unwrap();
    assert_eq!(creature::Genome::from_json(body).unwrap(), creature::Genome::sample(creature::Kind::Flying, 3));
}

#[test]
fn a_taken_port_or_a_bad_host_is_one_line() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_creature")).args(["studio", "--port", &port]).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.trim_end().lines().count() == 1 && e.contains("cannot listen on"), "{e}");
    let o = Command::new(env!("CARGO_BIN_EXE_creature")).args(["studio", "--host", "localhost.x"]).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.trim_end().lines().count() == 1 && e.contains("--host"), "{e}");
}
