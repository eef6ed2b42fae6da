//! An in-memory byte link with two fixed-capacity queues.
//!
//! Stands in for a UART so that the binary (under QEMU, where no ground
//! station exists) and the host tests can drive the application layer through
//! the same `embedded-io` traits a real serial driver implements.

use core::fmt;

use heapless::Deque;

/// The only way the in-memory link fails: the device wrote into a full queue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemLinkError {
    /// The device-to-ground queue is full (the ground did not drain it).
    Full,
}

impl fmt::Display for MemLinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("link queue full")
    }
}

impl embedded_io::Error for MemLinkError {
    fn kind(&self) -> embedded_io::ErrorKind {
        embedded_io::ErrorKind::WriteZero
    }
}

/// Device side implements `embedded_io::{Read, ReadReady, Write}`; the ground
/// side uses [`MemLink::inject`] and [`MemLink::take`].
pub struct MemLink<const RX: usize, const TX: usize> {
    rx: Deque<u8, RX>,
    tx: Deque<u8, TX>,
}

impl<const RX: usize, const TX: usize> MemLink<RX, TX> {
    /// Empty link; `const` so it can live in a static.
    pub const fn new() -> Self {
        Self {
            rx: Deque::new(),
            tx: Deque::new(),
        }
    }

    /// Ground -> device: queue bytes for the device to read. Returns how many
    /// fitted (the rest is dropped, like an overrun UART FIFO).
    pub fn inject(&mut self, bytes: &[u8]) -> usize {
        let mut n = 0;
        for b in bytes {
            if self.rx.push_back(*b).is_err() {
                break;
            }
            n += 1;
        }
        n
    }

    /// Device -> ground: next byte the device wrote, if any.
    pub fn take(&mut self) -> Option<u8> {
        self.tx.pop_front()
    }

    /// Bytes waiting for the device to read.
    pub fn rx_pending(&self) -> usize {
        self.rx.len()
    }

    /// Bytes written by the device and not yet taken.
    pub fn tx_pending(&self) -> usize {
        self.tx.len()
    }
}

impl<const RX: usize, const TX: usize> Default for MemLink<RX, TX> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const RX: usize, const TX: usize> embedded_io::ErrorType for MemLink<RX, TX> {
    type Error = MemLinkError;
}

impl<const RX: usize, const TX: usize> embedded_io::ReadReady for MemLink<RX, TX> {
    fn read_ready(&mut self) -> Result<bool, MemLinkError> {
        Ok(!self.rx.is_empty())
    }
}

impl<const RX: usize, const TX: usize> embedded_io::Read for MemLink<RX, TX> {
    /// Never blocks: returns 0 when nothing is queued (callers check
    /// `read_ready` first, as the control loop does).
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, MemLinkError> {
        let mut n = 0;
        for slot in buf.iter_mut() {
            match self.rx.pop_front() {
                Some(b) => {
                    *slot = b;
                    n += 1;
                }
                None => break,
            }
        }
        Ok(n)
    }
}

impl<const RX: usize, const TX: usize> embedded_io::Write for MemLink<RX, TX> {
    /// Accepts what fits; a full queue is [`MemLinkError::Full`] (the
    /// `embedded-io` contract forbids `Ok(0)` for a non-empty buffer).
    fn write(&mut self, buf: &[u8]) -> Result<usize, MemLinkError> {
        if !buf.is_empty() && self.tx.is_full() {
            return Err(MemLinkError::Full);
        }
        let mut n = 0;
        for b in buf {
            if self.tx.push_back(*b).is_err() {
                break;
            }
            n += 1;
        }
        Ok(n)
    }

    fn flush(&mut self) -> Result<(), MemLinkError> {
        Ok(())
    }
}
