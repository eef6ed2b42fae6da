//! The frame around every message: type, length, payload, CRC; and its COBS encoding.
//!
//! ```text
//! wire  = COBS(body) 0x00
//! body  = type:u8 len:u16le payload[len] crc:u16le
//! ```

use core::ops::Range;

use crc::{CRC_16_IBM_3740, Crc};

use super::field::{self, Field};
use super::{EncodeError, FrameError, MAX_BODY, MAX_PAYLOAD};

/// CRC-16/IBM-3740 (also known as CRC-16/CCITT-FALSE): polynomial 0x1021, init 0xFFFF, no
/// reflection, no final xor. The common ground-segment CRC, cheap on a Cortex-M.
pub const FRAME_CRC: Crc<u16> = Crc::<u16>::new(&CRC_16_IBM_3740);

/// Message type bytes. Ground-to-spacecraft types have bit 7 clear, spacecraft-to-ground
/// types have it set, so a looped-back frame is rejected as [`FrameError::UnknownType`]
/// rather than misread.
pub mod msg_type {
    /// Upload a whole scene; resets planning.
    pub const SCENE_UPLOAD: u8 = 0x01;
    /// Replace (or append) one obstacle of the loaded scene; resets planning.
    pub const OBSTACLE_UPDATE: u8 = 0x02;
    /// Start planning on the loaded scene.
    pub const START_PLAN: u8 = 0x03;
    /// Ask for a status reply.
    pub const STATUS_REQUEST: u8 = 0x04;
    /// The moving obstacles' places and velocities at an update (SPEC §8).
    pub const MOVER_UPDATE: u8 = 0x05;
    /// Status reply.
    pub const STATUS: u8 = 0x81;
    /// Waypoints reply (a finished plan).
    pub const WAYPOINTS: u8 = 0x82;
}

/// The body's layout.
pub mod layout {
    use super::{Field, Range};

    /// Message type.
    pub const TYPE: Field = 0..1;
    /// Payload length, little-endian.
    pub const LEN: Field = 1..3;
    /// Bytes before the payload.
    pub const HEADER_LEN: usize = LEN.end;
    /// CRC bytes after the payload.
    pub const CRC_LEN: usize = 2;

    /// The payload of a body that declares `len` bytes.
    pub const fn payload(len: usize) -> Range<usize> {
        HEADER_LEN..HEADER_LEN + len
    }

    /// The CRC of a body that declares `len` bytes.
    pub const fn crc(len: usize) -> Range<usize> {
        HEADER_LEN + len..HEADER_LEN + len + CRC_LEN
    }
}

/// Header plus CRC around the payload.
pub const FRAME_OVERHEAD: usize = layout::HEADER_LEN + layout::CRC_LEN;

/// A checked view of a decoded frame body: its declared length matches its size and its CRC
/// matches its bytes, so the accessors cannot fail.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    body: &'a [u8],
    len: usize,
}

impl<'a> Frame<'a> {
    /// Checks a body, in the order the rejections are counted: shorter than the header and
    /// CRC ([`FrameError::Truncated`]), declaring more than [`MAX_PAYLOAD`]
    /// ([`FrameError::Oversized`]), shorter or longer than declared, CRC.
    pub fn new_checked(body: &'a [u8]) -> Result<Self, FrameError> {
        if body.len() < FRAME_OVERHEAD {
            return Err(FrameError::Truncated);
        }
        let len = usize::from(u16::from_le_bytes(field::get(body, layout::LEN)));
        if len > MAX_PAYLOAD {
            return Err(FrameError::Oversized);
        }
        let expected = len + FRAME_OVERHEAD;
        if body.len() < expected {
            return Err(FrameError::Truncated);
        }
        if body.len() > expected {
            return Err(FrameError::LengthMismatch);
        }
        let crc = u16::from_le_bytes(field::get(body, layout::crc(len)));
        let covered = body.get(..layout::HEADER_LEN + len).unwrap_or(&[]);
        if FRAME_CRC.checksum(covered) != crc {
            return Err(FrameError::BadCrc);
        }
        Ok(Frame { body, len })
    }

    /// The message type byte.
    pub fn msg_type(&self) -> u8 {
        field::u8_at(self.body, layout::TYPE)
    }

    /// The payload.
    pub fn payload(&self) -> &'a [u8] {
        self.body.get(layout::payload(self.len)).unwrap_or(&[])
    }
}

/// A frame body under construction: the caller emits a payload into [`Self::payload_mut`],
/// then [`Self::encode`] adds header and CRC and COBS-encodes it. `BODY` bytes (default
/// [`MAX_BODY`], any message; the flight side's replies need only
/// [`super::MAX_REPLY_BODY`]); callers that care keep it in a static.
pub struct EncodeScratch<const BODY: usize = MAX_BODY> {
    body: [u8; BODY],
}

impl<const BODY: usize> EncodeScratch<BODY> {
    /// Largest payload this scratch holds.
    pub const PAYLOAD: usize = if BODY - FRAME_OVERHEAD < MAX_PAYLOAD {
        BODY - FRAME_OVERHEAD
    } else {
        MAX_PAYLOAD
    };

    /// A zeroed buffer; `const` so it can live in a static.
    pub const fn new() -> Self {
        Self { body: [0; BODY] }
    }

    /// Room for a payload of up to [`Self::PAYLOAD`] bytes.
    pub fn payload_mut(&mut self) -> &mut [u8] {
        self.body
            .get_mut(layout::payload(Self::PAYLOAD))
            .unwrap_or(&mut [])
    }

    /// Finishes a frame of type `ty` whose payload (its first `len` bytes) was emitted:
    /// header, CRC, COBS into `out` and the 0x00 delimiter. Returns the bytes written.
    pub fn encode(&mut self, ty: u8, len: usize, out: &mut [u8]) -> Result<usize, EncodeError> {
        let declared = u16::try_from(len).map_err(|_| EncodeError::TooLarge)?;
        if len > Self::PAYLOAD {
            return Err(EncodeError::TooLarge);
        }
        field::set(&mut self.body, layout::TYPE, [ty]);
        field::set(&mut self.body, layout::LEN, declared.to_le_bytes());
        let covered = self.body.get(..layout::HEADER_LEN + len).unwrap_or(&[]);
        let crc = FRAME_CRC.checksum(covered);
        field::set(&mut self.body, layout::crc(len), crc.to_le_bytes());
        let body = self.body.get(..len + FRAME_OVERHEAD).unwrap_or(&[]);
        let n = cobs::try_encode(body, out).map_err(|_| EncodeError::TooLarge)?;
        let delimiter = out.get_mut(n).ok_or(EncodeError::TooLarge)?;
        *delimiter = 0;
        Ok(n + 1)
    }
}

impl<const BODY: usize> Default for EncodeScratch<BODY> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body_of(ty: u8, payload: &[u8]) -> std::vec::Vec<u8> {
        let mut s: EncodeScratch = EncodeScratch::new();
        s.payload_mut()[..payload.len()].copy_from_slice(payload);
        let mut out = [0u8; super::super::MAX_WIRE + 1];
        let n = s.encode(ty, payload.len(), &mut out).unwrap();
        assert_eq!(out[n - 1], 0);
        let mut wire = out[..n - 1].to_vec();
        let m = cobs::decode_in_place(&mut wire).unwrap();
        wire.truncate(m);
        wire
    }

    #[test]
    fn an_encoded_frame_checks_and_gives_back_type_and_payload() {
        let body = body_of(0x03, &[1, 0, 2, 0, 0xff]);
        assert_eq!(body.len(), 5 + FRAME_OVERHEAD);
        let f = Frame::new_checked(&body).unwrap();
        assert_eq!(f.msg_type(), 0x03);
        assert_eq!(f.payload(), &[1, 0, 2, 0, 0xff]);
    }

    #[test]
    fn body_errors_come_in_their_documented_order() {
        let good = body_of(0x04, &[7, 7]);
        assert_eq!(
            Frame::new_checked(&good[..4]).err(),
            Some(FrameError::Truncated)
        );
        let mut long = good.clone();
        long.push(0);
        assert_eq!(
            Frame::new_checked(&long).err(),
            Some(FrameError::LengthMismatch)
        );
        assert_eq!(
            Frame::new_checked(&good[..good.len() - 1]).err(),
            Some(FrameError::Truncated)
        );
        let mut bad = good.clone();
        bad[3] ^= 1;
        assert_eq!(Frame::new_checked(&bad).err(), Some(FrameError::BadCrc));
        let mut huge = good;
        huge[1..3].copy_from_slice(&((MAX_PAYLOAD + 1) as u16).to_le_bytes());
        assert_eq!(Frame::new_checked(&huge).err(), Some(FrameError::Oversized));
    }

    #[test]
    fn a_payload_over_the_limit_does_not_encode() {
        let mut s: EncodeScratch = EncodeScratch::new();
        let mut out = [0u8; 2048];
        assert_eq!(
            s.encode(1, MAX_PAYLOAD + 1, &mut out),
            Err(EncodeError::TooLarge)
        );
        assert_eq!(s.encode(1, 4, &mut out[..3]), Err(EncodeError::TooLarge));
    }
}
