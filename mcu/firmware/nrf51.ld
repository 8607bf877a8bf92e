/* SPDX-License-Identifier: MIT
   Memory map of QEMU's `microbit` machine (nRF51822, Cortex-M0): flash at 0, SRAM at 0x20000000.
   The emulated SRAM is enlarged to 256 KB (-global nrf51-soc.sram-size=262144) so that a replay
   never runs out; the sizes that matter are measured from the image and the run, not assumed. */
MEMORY {
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
}
HEAP_BYTES = 128K;
ENTRY(ResetHandler)
SECTIONS {
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array*)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) __init_array_end = .;
    __fini_array_start = .; KEEP(*(.fini_array*)) __fini_array_end = .;
  } > FLASH
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH
  . = ALIGN(4);
  __data_load = .;
  .data : AT(__data_load) { __data_start = .; *(.data*) . = ALIGN(4); __data_end = .; } > RAM
  /* Thread-local storage (circle keeps its inbox digest per thread): one thread here, one block,
     initialized from .tdata like .data; __aeabi_read_tp returns the thread pointer 8 bytes before it. */
  .tdata : AT(__data_load + SIZEOF(.data)) { __tdata_start = .; *(.tdata*) . = ALIGN(8); __tdata_end = .; } > RAM
  .tbss (NOLOAD) : { __tbss_start = .; *(.tbss*) . = ALIGN(8); __tbss_end = .; } > RAM
  __tls_load = __data_load + SIZEOF(.data);
  .bss (NOLOAD) : { __bss_start = .; *(.bss*) *(COMMON) . = ALIGN(8); __bss_end = .; } > RAM
  .heap (NOLOAD) : { __heap_start = .; . += HEAP_BYTES; __heap_end = .; } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __heap_end;
}
