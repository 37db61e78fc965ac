/* TI Stellaris LM3S6965 evaluation board (Cortex-M3) as QEMU models it (-M lm3s6965evb):
   256 KiB flash at 0x0, 64 KiB SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
__dct_stack_bytes = DEFINED(__dct_stack_bytes) ? __dct_stack_bytes : 4096;
INCLUDE sections.ld
