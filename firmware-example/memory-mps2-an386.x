/* QEMU mps2-an386 (Arm MPS2 FPGA image AN386, Cortex-M4F).
 * Code lives in the 4 MiB SSRAM1 at 0x0 (the board's "flash").
 * The board has 4 MiB of data SSRAM at 0x2000_0000, but RAM is budgeted to
 * 64 KiB here, the same as the LM3S6965, so both targets are compared on the
 * same memory budget and an image that fits here fits the small part. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
