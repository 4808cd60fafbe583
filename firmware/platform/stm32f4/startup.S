/* startup.S: STM32F405 (Cortex-M4F) vector table and reset handler.
 *
 * Reset_Handler runs before any C code and, in this order: enables the FPU (CPACR CP10/CP11
 * full access, then DSB/ISB, because the hard-float ABI lets any C function touch s0..s31),
 * copies .data from flash, zeroes .bss, paints the stack with HC_STACK_PAINT so the self-test
 * can measure its high-water mark, and calls main(). If main returns, hc_stm32_halt() runs.
 * Handlers not defined in C are weak aliases of Default_Handler, which reports the active
 * exception number to hc_stm32_fault() (defined by the image: self-test or flight).
 */
    .syntax unified
    .cpu cortex-m4
    .fpu fpv4-sp-d16
    .thumb

    .equ CPACR, 0xE000ED88
    .equ HC_STACK_PAINT, 0x5AA5C33C

    .section .isr_vector,"a",%progbits
    .align 2
    .global g_pfnVectors
    .type g_pfnVectors, %object
g_pfnVectors:
    .word _estack                /*  0 */
    .word Reset_Handler          /*  1 */
    .word NMI_Handler            /*  2 */
    .word HardFault_Handler      /*  3 */
    .word MemManage_Handler      /*  4 */
    .word BusFault_Handler       /*  5 */
    .word UsageFault_Handler     /*  6 */
    .word 0                      /*  7 */
    .word 0                      /*  8 */
    .word 0                      /*  9 */
    .word 0                      /* 10 */
    .word SVC_Handler            /* 11 */
    .word DebugMon_Handler       /* 12 */
    .word 0                      /* 13 */
    .word PendSV_Handler         /* 14 */
    .word SysTick_Handler        /* 15 */
    .word Default_Handler        /* IRQ  0 */
    .word Default_Handler        /* IRQ  1 */
    .word Default_Handler        /* IRQ  2 */
    .word Default_Handler        /* IRQ  3 */
    .word Default_Handler        /* IRQ  4 */
    .word Default_Handler        /* IRQ  5 */
    .word Default_Handler        /* IRQ  6 */
    .word Default_Handler        /* IRQ  7 */
    .word Default_Handler        /* IRQ  8 */
    .word Default_Handler        /* IRQ  9 */
    .word Default_Handler        /* IRQ 10 */
    .word Default_Handler        /* IRQ 11 */
    .word Default_Handler        /* IRQ 12 */
    .word Default_Handler        /* IRQ 13 */
    .word Default_Handler        /* IRQ 14 */
    .word Default_Handler        /* IRQ 15 */
    .word Default_Handler        /* IRQ 16 */
    .word Default_Handler        /* IRQ 17 */
    .word Default_Handler        /* IRQ 18 */
    .word CAN1_TX_IRQHandler     /* IRQ 19 */
    .word CAN1_RX0_IRQHandler    /* IRQ 20 */
    .word CAN1_RX1_IRQHandler    /* IRQ 21 */
    .word CAN1_SCE_IRQHandler    /* IRQ 22 */
    .word Default_Handler        /* IRQ 23 */
    .word Default_Handler        /* IRQ 24 */
    .word Default_Handler        /* IRQ 25 */
    .word Default_Handler        /* IRQ 26 */
    .word Default_Handler        /* IRQ 27 */
    .word TIM2_IRQHandler        /* IRQ 28 */
    .word Default_Handler        /* IRQ 29 */
    .word Default_Handler        /* IRQ 30 */
    .word Default_Handler        /* IRQ 31 */
    .word Default_Handler        /* IRQ 32 */
    .word Default_Handler        /* IRQ 33 */
    .word Default_Handler        /* IRQ 34 */
    .word Default_Handler        /* IRQ 35 */
    .word Default_Handler        /* IRQ 36 */
    .word Default_Handler        /* IRQ 37 */
    .word Default_Handler        /* IRQ 38 */
    .word Default_Handler        /* IRQ 39 */
    .word Default_Handler        /* IRQ 40 */
    .word Default_Handler        /* IRQ 41 */
    .word Default_Handler        /* IRQ 42 */
    .word Default_Handler        /* IRQ 43 */
    .word Default_Handler        /* IRQ 44 */
    .word Default_Handler        /* IRQ 45 */
    .word Default_Handler        /* IRQ 46 */
    .word Default_Handler        /* IRQ 47 */
    .word Default_Handler        /* IRQ 48 */
    .word Default_Handler        /* IRQ 49 */
    .word Default_Handler        /* IRQ 50 */
    .word Default_Handler        /* IRQ 51 */
    .word Default_Handler        /* IRQ 52 */
    .word Default_Handler        /* IRQ 53 */
    .word Default_Handler        /* IRQ 54 */
    .word Default_Handler        /* IRQ 55 */
    .word Default_Handler        /* IRQ 56 */
    .word Default_Handler        /* IRQ 57 */
    .word Default_Handler        /* IRQ 58 */
    .word Default_Handler        /* IRQ 59 */
    .word Default_Handler        /* IRQ 60 */
    .word Default_Handler        /* IRQ 61 */
    .word Default_Handler        /* IRQ 62 */
    .word Default_Handler        /* IRQ 63 */
    .word Default_Handler        /* IRQ 64 */
    .word Default_Handler        /* IRQ 65 */
    .word Default_Handler        /* IRQ 66 */
    .word Default_Handler        /* IRQ 67 */
    .word Default_Handler        /* IRQ 68 */
    .word Default_Handler        /* IRQ 69 */
    .word Default_Handler        /* IRQ 70 */
    .word Default_Handler        /* IRQ 71 */
    .word Default_Handler        /* IRQ 72 */
    .word Default_Handler        /* IRQ 73 */
    .word Default_Handler        /* IRQ 74 */
    .word Default_Handler        /* IRQ 75 */
    .word Default_Handler        /* IRQ 76 */
    .word Default_Handler        /* IRQ 77 */
    .word Default_Handler        /* IRQ 78 */
    .word Default_Handler        /* IRQ 79 */
    .word Default_Handler        /* IRQ 80 */
    .word Default_Handler        /* IRQ 81 */
    .size g_pfnVectors, . - g_pfnVectors

    .section .text.Reset_Handler,"ax",%progbits
    .thumb_func
    .global Reset_Handler
    .type Reset_Handler, %function
Reset_Handler:
    ldr   r0, =CPACR            /* FPU on, before any C code */
    ldr   r1, [r0]
    orr   r1, r1, #(0xF << 20)
    str   r1, [r0]
    dsb
    isb
    ldr   r0, =_sdata           /* .data: copy from its load address in flash */
    ldr   r1, =_edata
    ldr   r2, =_sidata
1:  cmp   r0, r1
    bhs   2f
    ldr   r3, [r2], #4
    str   r3, [r0], #4
    b     1b
2:  ldr   r0, =_sbss            /* .bss: zero */
    ldr   r1, =_ebss
    movs  r2, #0
3:  cmp   r0, r1
    bhs   4f
    str   r2, [r0], #4
    b     3b
4:  ldr   r0, =_sstack          /* stack: paint up to 64 bytes below the live sp */
    mov   r1, sp
    sub   r1, r1, #64
    ldr   r2, =HC_STACK_PAINT
5:  cmp   r0, r1
    bhs   6f
    str   r2, [r0], #4
    b     5b
6:  bl    main
    bl    hc_stm32_halt
7:  b     7b
    .size Reset_Handler, . - Reset_Handler

    .section .text.Default_Handler,"ax",%progbits
    .thumb_func
    .global Default_Handler
    .type Default_Handler, %function
Default_Handler:
    mrs   r0, ipsr              /* exception number */
    mov   r1, lr                /* EXC_RETURN: which stack holds the frame */
    tst   r1, #4
    ite   eq
    mrseq r1, msp
    mrsne r1, psp               /* r1 = stacked frame (r0-r3, r12, lr, pc, xpsr) */
    b     hc_stm32_fault
    .size Default_Handler, . - Default_Handler

    .weak NMI_Handler
    .thumb_set NMI_Handler, Default_Handler
    .weak HardFault_Handler
    .thumb_set HardFault_Handler, Default_Handler
    .weak MemManage_Handler
    .thumb_set MemManage_Handler, Default_Handler
    .weak BusFault_Handler
    .thumb_set BusFault_Handler, Default_Handler
    .weak UsageFault_Handler
    .thumb_set UsageFault_Handler, Default_Handler
    .weak SVC_Handler
    .thumb_set SVC_Handler, Default_Handler
    .weak DebugMon_Handler
    .thumb_set DebugMon_Handler, Default_Handler
    .weak PendSV_Handler
    .thumb_set PendSV_Handler, Default_Handler
    .weak SysTick_Handler
    .thumb_set SysTick_Handler, Default_Handler
    .weak CAN1_TX_IRQHandler
    .thumb_set CAN1_TX_IRQHandler, Default_Handler
    .weak CAN1_RX0_IRQHandler
    .thumb_set CAN1_RX0_IRQHandler, Default_Handler
    .weak CAN1_RX1_IRQHandler
    .thumb_set CAN1_RX1_IRQHandler, Default_Handler
    .weak CAN1_SCE_IRQHandler
    .thumb_set CAN1_SCE_IRQHandler, Default_Handler
    .weak TIM2_IRQHandler
    .thumb_set TIM2_IRQHandler, Default_Handler
