/* QEMU mps2-an386 (Cortex-M4F) for the arm image only (src/bin/arm.rs): the board's whole
 * 4 MiB of data SSRAM. The arm table (164 KB) and the on-board entries' stack (about 25 KB)
 * do not fit the 64 KiB every other image is budgeted to; the README states its budget. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
