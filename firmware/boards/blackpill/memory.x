/* STM32F411CEU6 ("Black Pill"): 512 KiB flash, 128 KiB SRAM. The firmware's budgets
   (32 KiB of flash, 8 KiB of static RAM) are checked by scripts/build-firmware.sh. */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 512K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
