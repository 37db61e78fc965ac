/* TI Stellaris LM3S6965 evaluation board (Cortex-M3) as QEMU models it (-M lm3s6965evb):
   256 KiB flash at 0x0, 64 KiB SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
/* Stack reserve: the worst static call depth of this board's images (check_budgets.py, from
   -fcallgraph-info=su; 2704 B at 26e3703, the replay image's Init) plus at least 25 %, rounded
   up to 512 B: 3380 -> 3584. The build fails when the worst depth exceeds it. */
__dct_stack_bytes = DEFINED(__dct_stack_bytes) ? __dct_stack_bytes : 3584;
INCLUDE sections.ld
