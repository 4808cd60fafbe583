/* stm32f405.ld: memory map of an STM32F405xG (RM0090 section 2.3), used by the flash image
 * and the QEMU netduinoplus2 self-test alike.
 *   flash  0x08000000, 1 MiB: vector table, code, const data (compensator matrices), .data image
 *   SRAM   0x20000000, 128 KiB (SRAM1 + SRAM2): main stack (HC_STACK_SIZE) first, then .data, .bss
 * No heap: there is no .heap section and no _sbrk, and the link fails if malloc is pulled in.
 */
HC_STACK_SIZE = DEFINED(HC_STACK_SIZE) ? HC_STACK_SIZE : 2K;  /* measured: step 496 B static, self-test high-water 1040 B */

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

ENTRY(Reset_Handler)

SECTIONS
{
    .isr_vector :
    {
        . = ALIGN(4);
        KEEP(*(.isr_vector))
    } > FLASH

    .text :
    {
        . = ALIGN(4);
        *(.text .text.*)
        *(.rodata .rodata.*)
        *(.glue_7) *(.glue_7t)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH

    /* The main stack sits at the bottom of SRAM, so an overflow runs into the unmapped space
     * below 0x20000000 and faults instead of silently overwriting .data/.bss. Reserving it as
     * a section makes the size report count it and the link fail when it does not fit. */
    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        _sstack = .;
        . = . + HC_STACK_SIZE;
        . = ALIGN(8);
        _estack = .;
    } > RAM

    .data :
    {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    /DISCARD/ : { *(.init) *(.fini) *(.comment) }
}

ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r) && !DEFINED(calloc) && !DEFINED(realloc),
       "hinfcontact MCU image: heap allocation (malloc) was linked in; the firmware has no heap")
