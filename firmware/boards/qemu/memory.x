/* QEMU mps2-an386: 4 MiB ZBT SSRAM1 at 0 holds the code, 4 MiB SSRAM2/3 at 0x2000_0000 the data.
   The budgets (32 KiB of flash, 8 KiB of static RAM) are checked by scripts/build-firmware.sh. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
