//! Firmware example (filled by the firmware issue).
