//! The flight loop (`firmware-example/src/bin/flight.rs`) in QEMU on both targets, driven over
//! its UART (`-serial stdio`) as a ground station would: frames encoded by the protocol's
//! ground half, replies decoded by it.
//!
//! QEMU runs with `-icount shift=3,sleep=off`: guest time is the instruction count (8 ns per
//! instruction), so the SysTick schedule and the overrun count are deterministic whatever the
//! machine's load. Checked: the scene upload is acknowledged; the plan's waypoints carry
//! `host-sim plan`'s hash, seed and waypoint count and its length as `f32`; the loop ran one
//! slice per iteration; at most one period overran (the scene upload's grid build, one long
//! call, counted once) and no other (a colony
//! iteration is ~0.3 M instructions = 2.4 ms), which the status replies report; a corrupt frame
//! is counted and changes nothing. At the end the test reads the image's RAM through QEMU's
//! monitor (`pmemsave`) and measures the stack's high water as the images that print it do
//! (the deepest word no longer holding cortex-m-rt's paint): at least 25 % of the stack region
//! must never have been used.
//!
//! Needs `qemu-system-arm` and both thumb targets; without them the test fails when `CI` is set
//! and otherwise passes after printing why it skipped.

use std::io::{Read, Write};
use std::os::unix::net::UnixStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use firmware_example::paper::paper_scene;
use firmware_example::protocol::{
    Algorithm, CommandRef, EncodeScratch, FRAME_CRC, FrameError, FrameReceiver, MAX_WIRE,
    PlanRequest, PlanState, Preset, Reply, RxEvent, StatusMsg, WaypointsMsg, decode_reply,
    encode_command,
};
use spacearm_tests::qemu::{TARGETS, Target, available, build_host_sim, build_image, host_plan};

/// cortex-m-rt's `paint-stack` value.
const PAINT: u32 = 0xCCCC_CCCC;

/// The address of symbol `name` in `elf` (llvm-nm from rustup's llvm-tools).
fn symbol(elf: &Path, name: &str) -> u32 {
    let sysroot = Command::new(std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into()))
        .args(["--print", "sysroot"])
        .output()
        .expect("rustc --print sysroot");
    let sysroot = PathBuf::from(String::from_utf8_lossy(&sysroot.stdout).trim());
    let nm = std::fs::read_dir(sysroot.join("lib/rustlib"))
        .expect("rustlib")
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("bin/llvm-nm"))
        .find(|p| p.is_file())
        .expect("llvm-nm (rustup component add llvm-tools)");
    let out = Command::new(nm).arg(elf).output().expect("run llvm-nm");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| {
            let mut f = l.split_whitespace();
            let (addr, _, sym) = (f.next()?, f.next()?, f.next()?);
            (sym == name).then(|| u32::from_str_radix(addr, 16).ok())?
        })
        .unwrap_or_else(|| panic!("no symbol {name} in {}", elf.display()))
}

/// How long one reply may take (the scene upload's grid build is the longest: seconds).
const REPLY_TIMEOUT: Duration = Duration::from_secs(120);

/// The image in QEMU with the ground's ends of its UART and QEMU's monitor socket.
struct Flight {
    qemu: Child,
    monitor: PathBuf,
    bytes: Receiver<Vec<u8>>,
    rx: FrameReceiver,
    slot: WaypointsMsg,
}

impl Drop for Flight {
    fn drop(&mut self) {
        let _ = self.qemu.kill();
        let _ = self.qemu.wait();
        let _ = std::fs::remove_file(&self.monitor);
    }
}

/// A decoded reply.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)] // a test's list of a few replies
enum Got {
    Status(StatusMsg),
    Waypoints(WaypointsMsg),
}

impl Flight {
    fn start(target: &Target, elf: &Path) -> Flight {
        let monitor = std::env::temp_dir().join(format!(
            "spacearm-flight-{}-{}.sock",
            std::process::id(),
            target.machine
        ));
        let _ = std::fs::remove_file(&monitor);
        let mut qemu = Command::new("qemu-system-arm")
            .args(["-machine", target.machine, "-cpu", target.cpu])
            .args(["-display", "none", "-serial", "stdio", "-monitor"])
            .arg(format!("unix:{},server=on,wait=off", monitor.display()))
            .args(["-icount", "shift=3,sleep=off", "-kernel"])
            .arg(elf)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start qemu-system-arm");
        let mut stdout = qemu.stdout.take().expect("piped stdout");
        let (tx, bytes) = channel();
        std::thread::spawn(move || {
            let mut buf = [0u8; 1024];
            while let Ok(n) = stdout.read(&mut buf) {
                if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        Flight {
            qemu,
            monitor,
            bytes,
            rx: FrameReceiver::new(),
            slot: WaypointsMsg::new(),
        }
    }

    fn send(&mut self, frame: &[u8]) {
        let stdin = self.qemu.stdin.as_mut().expect("piped stdin");
        stdin.write_all(frame).expect("write to the UART");
        stdin.flush().expect("flush the UART");
    }

    fn command(&mut self, cmd: &CommandRef<'_>) {
        let mut scratch = EncodeScratch::new();
        let mut out = [0u8; MAX_WIRE + 1];
        let n = encode_command(cmd, &mut scratch, &mut out).expect("encodes");
        self.send(&out[..n]);
    }

    /// The next `n` replies.
    fn replies(&mut self, n: usize, what: &str) -> Vec<Got> {
        let deadline = Instant::now() + REPLY_TIMEOUT;
        let mut got = Vec::new();
        while got.len() < n {
            let left = deadline.saturating_duration_since(Instant::now());
            let chunk = match self.bytes.recv_timeout(left) {
                Ok(c) => c,
                Err(RecvTimeoutError::Timeout) => panic!("{what}: no reply in time, got {got:?}"),
                Err(RecvTimeoutError::Disconnected) => panic!("{what}: QEMU exited, got {got:?}"),
            };
            for b in chunk {
                match self.rx.push(b) {
                    RxEvent::Pending => {}
                    RxEvent::Error(e) => panic!("{what}: bad frame from the firmware: {e:?}"),
                    RxEvent::Frame(k) => match decode_reply(self.rx.body(k), &mut self.slot) {
                        Ok(Reply::Status(s)) => got.push(Got::Status(s)),
                        Ok(Reply::Waypoints) => got.push(Got::Waypoints(self.slot.clone())),
                        Err(e) => panic!("{what}: undecodable reply: {e:?}"),
                    },
                }
            }
        }
        assert_eq!(got.len(), n, "{what}: more replies than expected: {got:?}");
        got
    }

    /// The guest's RAM at `base`, `len` bytes, through the monitor's `pmemsave`.
    fn ram(&self, base: u32, len: usize) -> Vec<u8> {
        let file = self.monitor.with_extension("ram");
        let _ = std::fs::remove_file(&file);
        let mut m = UnixStream::connect(&self.monitor).expect("QEMU monitor socket");
        // HMP's syntax: the file name is a quoted string.
        writeln!(m, "pmemsave {base:#x} {len} \"{}\"", file.display()).expect("monitor command");
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            if let Ok(bytes) = std::fs::read(&file) {
                if bytes.len() == len {
                    let _ = std::fs::remove_file(&file);
                    drop(m);
                    return bytes;
                }
            }
            assert!(Instant::now() < deadline, "pmemsave wrote no RAM image");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn status(&mut self, what: &str) -> StatusMsg {
        match self.replies(1, what).pop() {
            Some(Got::Status(s)) => s,
            other => panic!("{what}: expected a status, got {other:?}"),
        }
    }
}

#[test]
fn the_flight_loop_plans_over_its_uart_like_host_sim() {
    if !available("firmware_flight") {
        return;
    }
    let host_sim = build_host_sim();
    let host = host_plan(&host_sim, "paper", "paper", "fixed", "1");
    for target in TARGETS {
        let label = target.triple;
        let elf = build_image(&target, "flight");
        let t0 = Instant::now();
        let mut fw = Flight::start(&target, &elf);

        fw.command(&CommandRef::SceneUpload(&paper_scene(
            Preset::Paper.heuristic(),
        )));
        let s = fw.status("upload");
        assert_eq!(s.state, PlanState::SceneLoaded, "{label}: {s:?}");
        assert_eq!(
            (s.frames_ok, s.frames_rejected, s.last_error),
            (1, 0, 0),
            "{label}"
        );
        // The acknowledgement leaves within the load's own period, before its deadline check.
        assert_eq!(s.overruns, 0, "{label}: {s:?}");

        let req = PlanRequest {
            seed: 1,
            algorithm: Algorithm::Improved,
            preset: Preset::Paper,
        };
        fw.command(&CommandRef::StartPlan(req));
        let got = fw.replies(3, "plan");
        let [Got::Status(ack), Got::Waypoints(w), Got::Status(done)] = &got[..] else {
            panic!("{label}: replies {got:?}");
        };
        assert_eq!(ack.state, PlanState::Planning, "{label}: {ack:?}");
        // The grid build is the one long call, counted at most once (the deadlines it passed
        // are skipped, not each counted). Whether it overruns a period, and whether that is
        // counted before this acknowledgement, depends on the tick's phase when the frame
        // arrives, and that follows the host's wall clock: 1 and 0 have both been measured.
        let build = ack.overruns;
        assert!(
            build <= 1,
            "{label}: the grid build overran more than one period: {ack:?}"
        );
        assert_eq!(
            format!("{:016x}", w.hash),
            host.hash,
            "{label}: hash differs from host-sim"
        );
        assert_eq!(w.seed, 1);
        assert_eq!(w.points.len(), host.path.len(), "{label}: waypoints");
        let host_len: f64 = host.length.parse().expect("length");
        assert_eq!(w.length, host_len as f32, "{label}: length");
        for (p, q) in w.points.iter().zip(&host.path) {
            assert_eq!(
                *p,
                [q[0] as f32, q[1] as f32, q[2] as f32],
                "{label}: waypoint"
            );
        }
        assert_eq!(done.state, PlanState::Done, "{label}: {done:?}");
        assert_eq!(
            done.steps, 100,
            "{label}: one slice per iteration: {done:?}"
        );
        // The build's overrun may be counted after the acknowledgement: the frame's arrival in
        // guest time follows the host's wall clock, so the build can start at any phase of
        // the tick (seen once under load: ack 0, done 1). At most one in all, then: the build
        // (a colony iteration, ~0.3 M instructions, is far inside a period).
        assert!(
            done.overruns >= build && done.overruns <= 1,
            "{label}: overruns beyond the grid build's one: {done:?}"
        );
        assert_eq!(done.best_length, Some(w.length));

        // A corrupt frame is counted under its kind and changes nothing.
        let mut scratch = EncodeScratch::new();
        let mut out = [0u8; MAX_WIRE + 1];
        let n = encode_command(&CommandRef::StartPlan(req), &mut scratch, &mut out).unwrap();
        let mut body = out[..n - 1].to_vec();
        let k = cobs::decode_in_place(&mut body).unwrap();
        body.truncate(k);
        let crc = FRAME_CRC.checksum(&body[..k - 2]) ^ 1;
        body[k - 2..].copy_from_slice(&crc.to_le_bytes());
        let mut bad = vec![0u8; cobs::max_encoding_length(k) + 1];
        let m = cobs::encode(&body, &mut bad);
        bad.truncate(m);
        bad.push(0);
        fw.send(&bad);
        fw.command(&CommandRef::StatusRequest);
        let s = fw.status("status after a corrupt frame");
        assert_eq!(s.frames_rejected, 1, "{label}: {s:?}");
        assert_eq!(s.last_error, FrameError::BadCrc.code(), "{label}: {s:?}");
        assert_eq!(
            (s.state, s.steps, s.overruns),
            (PlanState::Done, 100, done.overruns),
            "{label}"
        );

        // The stack: cortex-m-rt painted `_stack_end.._stack_start` before `main`.
        let (bottom, top) = (symbol(&elf, "_stack_end"), symbol(&elf, "_stack_start"));
        let region = (top - bottom) as usize;
        let ram = fw.ram(bottom, region);
        let untouched = ram
            .chunks_exact(4)
            .take_while(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]) == PAINT)
            .count()
            * 4;
        let high_water = region - untouched;
        let headroom = 100 * untouched / region;
        eprintln!(
            "firmware_flight: {label}: plan over the UART = host-sim, overruns = {} (the grid \
             build); STACK high_water={high_water} region={region} headroom={headroom}% in {:.1} s",
            done.overruns,
            t0.elapsed().as_secs_f64()
        );
        assert!(
            high_water > 1024,
            "{label}: the stack scan found almost nothing: {high_water}"
        );
        assert!(headroom >= 25, "{label}: stack headroom {headroom}% < 25%");
    }
}
