//! The mover update (type 0x05): the moving obstacles' current places and velocities at one
//! update time (SPEC §8), which the replanning loop predicts from (`crate::replan`).
//!
//! ```text
//! payload = time:f64 n:u8 (<= MOVERS) { shift:3f64 velocity:3f64 } * n
//! ```
//!
//! A mover's place is its displacement (`shift`) from the place of `t = 0` that the loop was
//! configured with; the movers come in the order they were configured. The numbers are
//! `f64`, unlike the rest of the link: they go unchanged into the planner's exact `f64`
//! motion test, so that the motion executed on the target is the host's to the bit for the
//! same updates (`tests/tests/firmware_qemu.rs`). Every number must be finite, the time
//! non-negative.

use heapless::Vec;

use super::field::{self, Field};
use super::{EncodeError, FrameError};
use crate::capacity::MOVERS;
use spacearm_core::motion::MoverState;

/// The payload's layout.
pub mod layout {
    use super::Field;

    /// Update time (s).
    pub const TIME: Field = 0..8;
    /// Mover count.
    pub const COUNT: Field = 8..9;
    /// Bytes before the movers.
    pub const HEADER_LEN: usize = COUNT.end;
    /// Bytes of one mover.
    pub const MOVER_LEN: usize = 48;
    /// Mover `i`'s displacement from its place of `t = 0`.
    pub const fn shift(i: usize) -> Field {
        HEADER_LEN + MOVER_LEN * i..HEADER_LEN + MOVER_LEN * i + 24
    }
    /// Mover `i`'s velocity.
    pub const fn velocity(i: usize) -> Field {
        shift(i).end..shift(i).end + 24
    }
    /// A payload of `n` movers.
    pub const fn len(n: usize) -> usize {
        shift(n).start
    }
    /// The largest payload.
    pub const MAX_LEN: usize = len(super::MOVERS);
}

/// The movers' states at one update.
#[derive(Clone, Debug, PartialEq)]
pub struct MoverUpdate {
    /// Update time (s, finite, >= 0).
    time: f64,
    /// One state per configured mover, in order (every number finite).
    movers: Vec<MoverState, MOVERS>,
}

impl MoverUpdate {
    /// An update at `time` of the movers in `states` (at most [`MOVERS`]); refuses a
    /// negative or non-finite time and any non-finite number.
    pub fn new_checked(time: f64, states: &[MoverState]) -> Result<Self, EncodeError> {
        let movers = Vec::from_slice(states).map_err(|_| EncodeError::OutOfRange)?;
        let u = MoverUpdate { time, movers };
        if u.is_valid() {
            Ok(u)
        } else {
            Err(EncodeError::OutOfRange)
        }
    }

    /// Update time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The movers' states, in the configured order.
    pub fn movers(&self) -> &[MoverState] {
        &self.movers
    }

    fn is_valid(&self) -> bool {
        let finite = |v: &[f64; 3]| v.iter().all(|c| c.is_finite());
        self.time.is_finite()
            && self.time >= 0.0
            && self
                .movers
                .iter()
                .all(|m| finite(&m.shift) && finite(&m.velocity))
    }

    /// Parses an update payload (every check before the value is returned).
    pub fn parse(payload: &[u8]) -> Result<Self, FrameError> {
        let n = usize::from(field::u8_at(payload, layout::COUNT));
        if payload.len() < layout::HEADER_LEN || n > MOVERS || payload.len() != layout::len(n) {
            return Err(FrameError::BadPayload);
        }
        let mut movers = Vec::new();
        for i in 0..n {
            let m = MoverState {
                shift: field::dvec3_at(payload, layout::shift(i)),
                velocity: field::dvec3_at(payload, layout::velocity(i)),
            };
            movers.push(m).map_err(|_| FrameError::BadPayload)?;
        }
        let u = MoverUpdate {
            time: field::f64_at(payload, layout::TIME),
            movers,
        };
        if u.is_valid() {
            Ok(u)
        } else {
            Err(FrameError::BadPayload)
        }
    }

    /// Payload bytes.
    pub fn buffer_len(&self) -> usize {
        layout::len(self.movers.len())
    }

    /// Writes the payload into `buf`; returns its length.
    #[cfg(feature = "ground")]
    pub fn emit(&self, buf: &mut [u8]) -> Result<usize, EncodeError> {
        if !self.is_valid() {
            return Err(EncodeError::OutOfRange);
        }
        let buf = buf
            .get_mut(..self.buffer_len())
            .ok_or(EncodeError::TooLarge)?;
        field::set(buf, layout::TIME, self.time.to_le_bytes());
        field::set(buf, layout::COUNT, [self.movers.len() as u8]);
        for (i, m) in self.movers.iter().enumerate() {
            field::set_dvec3(buf, layout::shift(i), m.shift);
            field::set_dvec3(buf, layout::velocity(i), m.velocity);
        }
        Ok(self.buffer_len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use layout::*;

    fn two() -> MoverUpdate {
        let a = MoverState {
            shift: [0.0, -1.75, 0.0],
            velocity: [0.0, -0.35, 0.0],
        };
        let b = MoverState {
            shift: [0.0, 2.0, 0.25],
            velocity: [0.125, 0.4, -3.0],
        };
        MoverUpdate::new_checked(5.0, &[a, b]).unwrap()
    }

    #[test]
    fn the_layout_tiles_its_length() {
        let mut fields = std::vec![TIME, COUNT];
        for i in 0..MOVERS {
            fields.push(shift(i));
            fields.push(velocity(i));
        }
        assert!(field::tiles(&fields, MAX_LEN));
        assert_eq!(MAX_LEN, 9 + 48 * MOVERS);
    }

    #[test]
    fn an_update_round_trips_bit_for_bit() {
        let u = two();
        let mut buf = [0u8; MAX_LEN];
        let n = u.emit(&mut buf).unwrap();
        assert_eq!(n, MAX_LEN);
        // The bytes are where the table says, read back independently.
        assert_eq!(buf[8], 2);
        assert_eq!(buf[0..8], 5.0f64.to_le_bytes());
        assert_eq!(buf[9 + 48 + 24..9 + 48 + 32], 0.125f64.to_le_bytes());
        assert_eq!(MoverUpdate::parse(&buf[..n]), Ok(u));
        let none = MoverUpdate::new_checked(0.0, &[]).unwrap();
        let k = none.emit(&mut buf).unwrap();
        assert_eq!(k, HEADER_LEN);
        assert_eq!(MoverUpdate::parse(&buf[..k]), Ok(none));
    }

    #[test]
    fn bad_counts_lengths_and_numbers_are_refused() {
        let mut buf = [0u8; MAX_LEN];
        two().emit(&mut buf).unwrap();
        assert!(MoverUpdate::parse(&buf[..MAX_LEN - 1]).is_err());
        assert!(MoverUpdate::parse(&buf[..4]).is_err());
        assert!(MoverUpdate::parse(&[]).is_err());
        for n in [1u8, 3, 255] {
            let mut b = buf;
            b[8] = n;
            assert_eq!(
                MoverUpdate::parse(&b),
                Err(FrameError::BadPayload),
                "n = {n}"
            );
        }
        for (at, bad) in [
            (0, -1.0),
            (0, f64::NAN),
            (9, f64::INFINITY),
            (9 + 48 + 40, f64::NAN),
        ] {
            let mut b = buf;
            b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
            assert_eq!(MoverUpdate::parse(&b), Err(FrameError::BadPayload), "{at}");
        }
        let m = MoverState::STILL;
        assert!(MoverUpdate::new_checked(-0.5, &[m]).is_err());
        assert!(MoverUpdate::new_checked(f64::NAN, &[m]).is_err());
        assert!(MoverUpdate::new_checked(1.0, &[m; MOVERS + 1]).is_err());
        let mut v = m;
        v.velocity[1] = f64::INFINITY;
        assert_eq!(
            MoverUpdate::new_checked(1.0, &[v]),
            Err(EncodeError::OutOfRange)
        );
        assert_eq!(two().emit(&mut buf[..10]), Err(EncodeError::TooLarge));
    }
}
