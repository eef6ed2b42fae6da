//! The start command (type 0x03): plan the loaded scene with a seed, an algorithm and a
//! preset.
//!
//! ```text
//! payload = seed:u64 algorithm:u8 (0 improved, 1 classic, 2 optimal) preset:u8 (0 paper, 1 tuned)
//! ```

#[cfg(feature = "ground")]
use super::EncodeError;
use super::FrameError;
use super::field::{self, Field};
use super::{Algorithm, Preset};

/// The payload's layout.
pub mod layout {
    use super::Field;

    /// Random seed.
    pub const SEED: Field = 0..8;
    /// Algorithm byte.
    pub const ALGORITHM: Field = 8..9;
    /// Preset byte.
    pub const PRESET: Field = 9..10;
    /// Payload bytes.
    pub const LEN: usize = PRESET.end;
}

/// Everything a plan depends on besides the scene: a plan is a pure function of (scene,
/// request), SPEC section 5.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanRequest {
    /// Random seed.
    pub seed: u64,
    /// Algorithm.
    pub algorithm: Algorithm,
    /// Parameter preset.
    pub preset: Preset,
}

impl PlanRequest {
    /// The all-zero request (seed 0, improved, paper), for statics.
    pub const ZERO: PlanRequest = PlanRequest {
        seed: 0,
        algorithm: Algorithm::Improved,
        preset: Preset::Paper,
    };

    /// Parses a start payload.
    pub fn parse(payload: &[u8]) -> Result<Self, FrameError> {
        let buf: &[u8; layout::LEN] = payload.try_into().map_err(|_| FrameError::BadPayload)?;
        Ok(PlanRequest {
            seed: field::u64_at(buf, layout::SEED),
            algorithm: super::decode(Algorithm::from_code, field::u8_at(buf, layout::ALGORITHM))?,
            preset: super::decode(Preset::from_code, field::u8_at(buf, layout::PRESET))?,
        })
    }

    /// Payload bytes.
    pub const fn buffer_len(&self) -> usize {
        layout::LEN
    }

    /// Writes the payload into `buf`; returns its length.
    #[cfg(feature = "ground")]
    pub fn emit(&self, buf: &mut [u8]) -> Result<usize, EncodeError> {
        let buf = buf
            .first_chunk_mut::<{ layout::LEN }>()
            .ok_or(EncodeError::TooLarge)?;
        field::set(buf, layout::SEED, self.seed.to_le_bytes());
        field::set(buf, layout::ALGORITHM, [self.algorithm.code()]);
        field::set(buf, layout::PRESET, [self.preset.code()]);
        Ok(layout::LEN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use layout::*;

    #[test]
    fn the_layout_tiles_its_length_and_bad_bytes_are_refused() {
        assert!(field::tiles(&[SEED, ALGORITHM, PRESET], LEN));
        let mut p = [0u8; LEN];
        p[SEED].copy_from_slice(&7u64.to_le_bytes());
        p[ALGORITHM.start] = 1;
        p[PRESET.start] = 1;
        let r = PlanRequest::parse(&p).unwrap();
        assert_eq!(
            r,
            PlanRequest {
                seed: 7,
                algorithm: Algorithm::Classic,
                preset: Preset::Tuned
            }
        );
        assert!(PlanRequest::parse(&p[..LEN - 1]).is_err());
        p[PRESET.start] = 2;
        assert_eq!(PlanRequest::parse(&p).map(|r| r.preset), Ok(Preset::Robust));
        p[PRESET.start] = 3;
        assert_eq!(PlanRequest::parse(&p), Err(FrameError::BadPayload));
        p[PRESET.start] = 0;
        p[ALGORITHM.start] = 3;
        assert_eq!(PlanRequest::parse(&p), Err(FrameError::BadPayload));
    }
}
