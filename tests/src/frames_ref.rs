//! The fuzz target's own readings of the wire (`tests/tests/fuzz_frames.rs`), written from
//! SPEC, not from the firmware's code: a de-framer built on the `cobs` crate's whole-buffer
//! decoder plus the frame length limit, and the mover update payload's layout.

use firmware_example::protocol::{FrameError, MAX_WIRE};

/// What the independent de-framer makes of a stream: one entry per non-empty segment between
/// delimiters. A trailing segment without delimiter is still pending, unless it is already
/// longer than a frame can be: the receiver says so as soon as it overflows.
pub fn reference_frames(stream: &[u8]) -> Vec<Result<Vec<u8>, FrameError>> {
    let mut out = Vec::new();
    let mut segments: Vec<&[u8]> = stream.split(|&b| b == 0).collect();
    let pending = segments.pop().unwrap_or_default();
    for seg in segments.into_iter().filter(|s| !s.is_empty()) {
        if seg.len() > MAX_WIRE {
            out.push(Err(FrameError::Oversized));
            continue;
        }
        let mut buf = seg.to_vec();
        out.push(match cobs::decode_in_place(&mut buf) {
            Ok(n) => Ok(buf[..n].to_vec()),
            Err(_) => Err(FrameError::Cobs),
        });
    }
    if pending.len() > MAX_WIRE {
        out.push(Err(FrameError::Oversized));
    }
    out
}

/// The mover update payload as SPEC §8's message reads (`time:f64 n:u8 { 6 f64 } * n`),
/// decoded here on its own: the time and the six numbers per mover, or `None` when the
/// length is not exact, the count exceeds the movers, or a number is not finite or the
/// time negative.
pub fn reference_mover_update(p: &[u8]) -> Option<(f64, Vec<f64>)> {
    let (&n, _) = p.get(8..)?.split_first()?;
    let n = usize::from(n);
    if n > firmware_example::capacity::MOVERS || p.len() != 9 + 48 * n {
        return None;
    }
    let f = |at: usize| f64::from_le_bytes(p[at..at + 8].try_into().expect("8 bytes"));
    let time = f(0);
    let numbers: Vec<f64> = (0..6 * n).map(|k| f(9 + 8 * k)).collect();
    (time.is_finite() && time >= 0.0 && numbers.iter().all(|x| x.is_finite()))
        .then_some((time, numbers))
}
