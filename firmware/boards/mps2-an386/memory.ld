/* Arm MPS2+ AN386 (Cortex-M4F) as QEMU models it (-M mps2-an386): 4 MiB code RAM at 0x0
   stands in for flash, 4 MiB data RAM at 0x20000000. The budgets (64 KiB flash, 16 KiB RAM)
   are checked after the link (firmware/boards/tools/check_budgets.py), not by these sizes. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
/* Stack reserve: the worst static call depth of this board's images (check_budgets.py, from
   -fcallgraph-info=su; 2232 B at 26e3703, the replay image's Init) plus at least 25 %, rounded
   up to 512 B: 2790 -> 3072. The build fails when the worst depth exceeds it. */
__dct_stack_bytes = DEFINED(__dct_stack_bytes) ? __dct_stack_bytes : 3072;
INCLUDE sections.ld
