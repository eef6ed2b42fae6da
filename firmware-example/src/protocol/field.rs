//! Named byte ranges of a message and the accessors every view reads and writes them with.
//!
//! Each message module has a `field` table (`const X: Field = a..b`) that both its parser
//! and its emitter use, so a layout is written once. A view checks its buffer's length once
//! (`new_checked`); afterwards every field lies inside the buffer. The accessors still go
//! through `get`, so a wrong table is a wrong value in a test, never a panic in flight; where
//! the buffer is a fixed-size array the optimiser removes the check altogether.

use core::ops::Range;

/// A field: the byte range it occupies in its message (or block).
pub type Field = Range<usize>;

/// The bytes of `field` in `buf`, as an array of the field's length (zeros if the field is
/// not inside `buf`, which a checked view rules out).
#[inline]
pub fn get<const N: usize>(buf: &[u8], field: Field) -> [u8; N] {
    buf.get(field)
        .and_then(|b| <[u8; N]>::try_from(b).ok())
        .unwrap_or([0; N])
}

/// Writes `bytes` into `field` of `buf` (nothing if the field is not inside `buf`, which the
/// emitters rule out by sizing `buf` with the message's `buffer_len`).
#[inline]
pub fn set<const N: usize>(buf: &mut [u8], field: Field, bytes: [u8; N]) {
    if let Some(dst) = buf.get_mut(field) {
        for (d, s) in dst.iter_mut().zip(bytes) {
            *d = s;
        }
    }
}

/// The byte at `field` (a one-byte field).
#[inline]
pub fn u8_at(buf: &[u8], field: Field) -> u8 {
    let [b] = get::<1>(buf, field);
    b
}

/// A little-endian `u32`.
#[inline]
pub fn u32_at(buf: &[u8], field: Field) -> u32 {
    u32::from_le_bytes(get(buf, field))
}

/// A little-endian `u64`.
#[inline]
pub fn u64_at(buf: &[u8], field: Field) -> u64 {
    u64::from_le_bytes(get(buf, field))
}

/// A little-endian IEEE-754 `f64`, any bit pattern.
#[inline]
pub fn f64_at(buf: &[u8], field: Field) -> f64 {
    f64::from_le_bytes(get(buf, field))
}

/// Three little-endian `f64`s starting at `field.start` (a 24-byte field).
#[inline]
pub fn dvec3_at(buf: &[u8], field: Field) -> [f64; 3] {
    let s = field.start;
    [
        f64_at(buf, s..s + 8),
        f64_at(buf, s + 8..s + 16),
        f64_at(buf, s + 16..s + 24),
    ]
}

/// Writes three little-endian `f64`s at `field.start` (a 24-byte field).
#[inline]
pub fn set_dvec3(buf: &mut [u8], field: Field, v: [f64; 3]) {
    let s = field.start;
    set(buf, s..s + 8, v[0].to_le_bytes());
    set(buf, s + 8..s + 16, v[1].to_le_bytes());
    set(buf, s + 16..s + 24, v[2].to_le_bytes());
}

/// A little-endian IEEE-754 `f32`, any bit pattern.
#[inline]
pub fn f32_at(buf: &[u8], field: Field) -> f32 {
    f32::from_le_bytes(get(buf, field))
}

/// Three little-endian `f32`s starting at `field.start` (a 12-byte field).
#[inline]
pub fn vec3_at(buf: &[u8], field: Field) -> [f32; 3] {
    let s = field.start;
    [
        f32_at(buf, s..s + 4),
        f32_at(buf, s + 4..s + 8),
        f32_at(buf, s + 8..s + 12),
    ]
}

/// Writes three little-endian `f32`s at `field.start` (a 12-byte field).
#[inline]
pub fn set_vec3(buf: &mut [u8], field: Field, v: [f32; 3]) {
    let s = field.start;
    set(buf, s..s + 4, v[0].to_le_bytes());
    set(buf, s + 4..s + 8, v[1].to_le_bytes());
    set(buf, s + 8..s + 12, v[2].to_le_bytes());
}

/// Whether all three components are finite (the link refuses NaN and infinities wherever a
/// number means a position or a size).
#[inline]
pub fn finite3(v: &[f32; 3]) -> bool {
    v.iter().all(|c| c.is_finite())
}

/// Whether `fields`, in order, cover `0..len` exactly, without gaps or overlaps (for the
/// layout tests of every message).
pub fn tiles(fields: &[Field], len: usize) -> bool {
    let mut at = 0;
    for f in fields {
        if f.start != at || f.end <= f.start {
            return false;
        }
        at = f.end;
    }
    at == len
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accessors_read_what_set_wrote_and_never_leave_the_buffer() {
        let mut buf = [0u8; 16];
        set(&mut buf, 2..6, 0xdead_beef_u32.to_le_bytes());
        assert_eq!(u32_at(&buf, 2..6), 0xdead_beef);
        set_vec3(&mut buf, 4..16, [1.5, -2.0, 3.25]);
        assert_eq!(vec3_at(&buf, 4..16), [1.5, -2.0, 3.25]);
        // Outside the buffer: zeros read, nothing written.
        assert_eq!(u64_at(&buf, 12..20), 0);
        let before = buf;
        set(&mut buf, 14..18, [9; 4]);
        assert_eq!(buf, before);
        // A field of the wrong width reads as zeros too.
        assert_eq!(get::<4>(&buf, 0..3), [0; 4]);
    }

    #[test]
    fn tiles_accepts_exact_covers_only() {
        assert!(tiles(&[0..1, 1..3, 3..7], 7));
        assert!(!tiles(&[0..1, 2..3], 3));
        assert!(!tiles(&[0..2, 1..3], 3));
        assert!(!tiles(&[0..1, 1..3], 4));
    }
}
