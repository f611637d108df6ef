//! `fkin view`: a browser viewer with a slider per joint.
//!
//! A small HTTP server (tiny_http, a few worker threads) on 127.0.0.1 serves
//! the page (built from `web/` by npm and embedded at build time), the model
//! as JSON, forward kinematics at any configuration (computed here, exactly
//! as `fkin pose`), the mesh files the model references and nothing else,
//! and optionally a workspace cloud. See docs/VIEW.md.

mod api;
mod assets;
mod cloud;
mod meshes;
mod scene;

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use crate::source::RobotArgs;
use crate::{CliError, CliResult};

/// Options of `fkin view`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Port to listen on (default: a free port chosen by the system).
    #[arg(allow_negative_numbers = true, long, default_value_t = 0)]
    port: u16,
    /// Address to listen on (default 127.0.0.1). Any other address lets other
    /// machines see the robot and its mesh files; a warning says so.
    #[arg(long, value_name = "ADDR")]
    bind: Option<IpAddr>,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
    /// A point cloud to show over the robot (PLY from `fkin workspace --ply`).
    #[arg(long, value_name = "FILE.ply")]
    cloud: Option<PathBuf>,
}

/// Worker threads answering requests (one FK buffer each).
const WORKERS: usize = 4;

/// Runs `fkin view` until Ctrl-C.
pub fn run(args: &Args, out: &mut impl std::io::Write) -> CliResult {
    let robot = args.robot.load()?;
    let cloud = match &args.cloud {
        Some(p) => Some(cloud::read_ply(p)?),
        None => None,
    };
    let state = api::State::new(robot, &args.robot, cloud)?;
    // A robot whose meshes are all missing gets a few lines, not one per
    // file (the page lists every one).
    const SHOWN: usize = 3;
    let warnings = &state.scene.warnings;
    for w in warnings.iter().take(if warnings.len() > SHOWN + 1 {
        SHOWN
    } else {
        warnings.len()
    }) {
        warnln!("fkin: warning: {w}");
    }
    if warnings.len() > SHOWN + 1 {
        warnln!(
            "fkin: warning: … and {} more like these (the page lists them all)",
            warnings.len() - SHOWN
        );
    }
    if !assets::BUILT {
        warnln!("fkin: warning: {}", assets::NOT_BUILT);
    }

    let ip = args.bind.unwrap_or(IpAddr::V4(Ipv4Addr::LOCALHOST));
    if !ip.is_loopback() {
        warnln!(
            "fkin: warning: listening on {ip}: anyone who can reach this machine can load the \
             page, the robot model and its mesh files (use the default 127.0.0.1 to keep it local)"
        );
    }
    let server = tiny_http::Server::http(SocketAddr::new(ip, args.port))
        .map_err(|e| CliError(format!("cannot listen on {ip} port {}: {e}", args.port)))?;
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or("the server has no IP address")?;
    let shown = if ip.is_unspecified() {
        SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), addr.port())
    } else {
        addr
    };
    let url = format!("http://{shown}/");
    // Before the address is shown: a Ctrl-C right after it stops cleanly.
    let stop: &'static AtomicBool = crate::interrupt::on_signal_set();
    writeln!(
        out,
        "fkin view: {url}  (robot {}, {} joint variables; Ctrl-C to stop)",
        state.robot_name,
        state.model.nq()
    )?;
    out.flush()?;

    if args.open {
        open_browser(&url);
    }

    let state = Arc::new(state.with_origin(addr.port(), ip.is_loopback()));
    let server = Arc::new(server);
    let workers: Vec<_> = (0..WORKERS)
        .map(|_| {
            let (server, state) = (server.clone(), state.clone());
            std::thread::spawn(move || serve(&server, &state, stop))
        })
        .collect();
    for w in workers {
        w.join().map_err(|_| "a server thread failed")?;
    }
    writeln!(out, "fkin view: stopped")?;
    Ok(())
}

/// Answers requests until `stop` is set.
fn serve(server: &tiny_http::Server, state: &api::State, stop: &AtomicBool) {
    let mut data = fkin::Data::new(&state.model);
    while !stop.load(Ordering::SeqCst) {
        let request = match server.recv_timeout(Duration::from_millis(100)) {
            Ok(Some(r)) => r,
            Ok(None) => continue,
            Err(_) => continue,
        };
        let host = request
            .headers()
            .iter()
            .find(|h| h.field.equiv("Host"))
            .map(|h| h.value.as_str().to_string());
        let reply = state.handle(
            request.method().as_str(),
            request.url(),
            host.as_deref(),
            &mut data,
        );
        let head_only = *request.method() == tiny_http::Method::Head;
        let mut writer = request.into_writer();
        // A client that went away is not the server's problem.
        let _ = write_reply(&mut writer, &reply, head_only);
    }
}

/// Writes `reply` with a Content-Length, and `Connection: close` except
/// after `/api/fk`.
///
/// tiny_http runs each connection on a pooled thread for as long as the
/// client keeps it open, and a browser holding several idle kept-alive
/// connections could leave a new one queued behind them (mesh loads that
/// never finished); so only the page's one-at-a-time FK requests keep their
/// connection, which saves a connection set-up per slider move.
fn write_reply(
    w: &mut impl std::io::Write,
    reply: &api::Reply,
    head_only: bool,
) -> std::io::Result<()> {
    let reason = tiny_http::StatusCode(reply.status).default_reason_phrase();
    let mut head = format!("HTTP/1.1 {} {reason}\r\n", reply.status);
    for (name, value) in &reply.headers {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    head.push_str(&format!("Content-Length: {}\r\n", reply.body.len()));
    if !reply.keep_alive {
        head.push_str("Connection: close\r\n");
    }
    head.push_str("\r\n");
    // One write: head and body in separate small segments meet Nagle's
    // algorithm and the client's delayed ACK (40 ms per kept-alive reply).
    let mut bytes = head.into_bytes();
    if !head_only {
        bytes.extend_from_slice(&reply.body);
    }
    w.write_all(&bytes)?;
    w.flush()
}

/// Opens `url` in the desktop's browser; a failure is a warning.
fn open_browser(url: &str) {
    let mut cmd = if cfg!(target_os = "macos") {
        std::process::Command::new("open")
    } else if cfg!(windows) {
        let mut c = std::process::Command::new("cmd");
        c.args(["/C", "start", ""]);
        c
    } else {
        std::process::Command::new("xdg-open")
    };
    cmd.arg(url)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null());
    if let Err(e) = cmd.spawn() {
        warnln!("fkin: warning: cannot open a browser ({e}); open {url} yourself");
    }
}
