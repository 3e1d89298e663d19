/* Memory map of the MPS2 AN385 / AN386 FPGA images (and QEMU's mps2-an385 / mps2-an386):
 * 4 MiB of SSRAM at 0x00000000 used as flash (code, constants, .data load image) and
 * 4 MiB of SSRAM at 0x20000000 for data, heap and stack.
 *
 * __stack_size (default 64 KiB) may be overridden with -Wl,--defsym=__stack_size=N. The
 * heap, if an image is allowed one (the doctest runner), is everything between the end of
 * .bss and the bottom of the stack. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

__stack_size = DEFINED(__stack_size) ? __stack_size : 0x10000;

ENTRY(Reset_Handler)
/* The vector table lives in the port library; nothing references it. */
EXTERN(__isr_vector)

SECTIONS
{
  .isr_vector :
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > FLASH

  .rodata :
  {
    *(.rodata .rodata.* .gnu.linkonce.r.*)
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
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  /* Heap and stack are reservations, not data: the size report leaves them out. */
  .heap (NOLOAD) : ALIGN(8)
  {
    __HeapBase = .;
    PROVIDE(end = .);
  } > RAM
  __HeapLimit = ORIGIN(RAM) + LENGTH(RAM) - __stack_size;
  .stack __HeapLimit (NOLOAD) :
  {
    __StackLimit = .;
    . += __stack_size;
    __StackTop = .;
  } > RAM
  ASSERT(__StackTop <= ORIGIN(RAM) + LENGTH(RAM), "mps2_an386: stack beyond the end of RAM")

  .ARM.attributes 0 : { KEEP(*(.ARM.attributes)) }
}
