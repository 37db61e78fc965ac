/* Sections shared by the example targets. The including memory.ld defines FLASH and RAM
   and may set __dct_stack_bytes. The vector table sits first in FLASH (the core fetches the
   initial SP and the reset vector from address 0). .data is loaded into FLASH and copied to
   RAM by Reset_Handler; .bss is cleared there. The stack is reserved after .bss, so RAM use
   reported by arm-none-eabi-size (data + bss + .stack) includes it. No heap: nothing defines
   _sbrk, so any malloc in the image fails to link. */
ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector ORIGIN(FLASH) :
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array :
  {
    __preinit_array_start = .;
    KEEP(*(.preinit_array*))
    __preinit_array_end = .;
  } > FLASH
  .init_array :
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    __init_array_end = .;
  } > FLASH
  .fini_array :
  {
    KEEP(*(.fini_array*))
  } > FLASH

  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit__ = .;
    . += __dct_stack_bytes;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM
}
