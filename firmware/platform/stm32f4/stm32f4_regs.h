/* stm32f4_regs.h: the few STM32F405 and Cortex-M4 registers this platform uses, named as in
 * the reference manual RM0090 (rev 19) and the Cortex-M4 generic user guide, because Debian
 * packages neither CMSIS nor libopencm3. Peripherals are structs laid over their base address;
 * drivers take a pointer to the struct (a base address), so a test can hand them a fake block.
 *
 * Add a register: put it in its struct at the RM0090 offset (the _Static_asserts below check
 * the offsets that matter), name its bits PERIPH_REG_FIELD as in RM0090.
 */
#ifndef STM32F4_REGS_H
#define STM32F4_REGS_H

#include <stdint.h>

#define HC_REG volatile uint32_t

/* ---- RCC, RM0090 section 7.3 ------------------------------------------------------------ */
typedef struct {
    HC_REG CR;          /* 0x00 */
    HC_REG PLLCFGR;     /* 0x04 */
    HC_REG CFGR;        /* 0x08 */
    HC_REG CIR;         /* 0x0C */
    HC_REG AHB1RSTR;    /* 0x10 */
    HC_REG AHB2RSTR;    /* 0x14 */
    HC_REG AHB3RSTR;    /* 0x18 */
    HC_REG RESERVED0;
    HC_REG APB1RSTR;    /* 0x20 */
    HC_REG APB2RSTR;    /* 0x24 */
    HC_REG RESERVED1[2];
    HC_REG AHB1ENR;     /* 0x30 */
    HC_REG AHB2ENR;     /* 0x34 */
    HC_REG AHB3ENR;     /* 0x38 */
    HC_REG RESERVED2;
    HC_REG APB1ENR;     /* 0x40 */
    HC_REG APB2ENR;     /* 0x44 */
} RCC_TypeDef;

#define RCC_CR_HSEON        (1u << 16)
#define RCC_CR_HSERDY       (1u << 17)
#define RCC_CR_PLLON        (1u << 24)
#define RCC_CR_PLLRDY       (1u << 25)
#define RCC_PLLCFGR_PLLM_Pos 0
#define RCC_PLLCFGR_PLLN_Pos 6
#define RCC_PLLCFGR_PLLP_Pos 16  /* 00: /2, 01: /4, 10: /6, 11: /8 */
#define RCC_PLLCFGR_PLLSRC_HSE (1u << 22)
#define RCC_PLLCFGR_PLLQ_Pos 24
#define RCC_CFGR_SW_PLL     (2u << 0)
#define RCC_CFGR_SWS_Msk    (3u << 2)
#define RCC_CFGR_SWS_PLL    (2u << 2)
#define RCC_CFGR_HPRE_Pos   4    /* AHB prescaler, 0xxx: /1 */
#define RCC_CFGR_PPRE1_Pos  10   /* APB1 prescaler, 100: /2, 101: /4 */
#define RCC_CFGR_PPRE2_Pos  13   /* APB2 prescaler */
#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_AHB1ENR_GPIOBEN (1u << 1)
#define RCC_AHB1ENR_GPIODEN (1u << 3)
#define RCC_AHB1ENR_BKPSRAMEN (1u << 18)
#define RCC_APB1ENR_TIM2EN  (1u << 0)
#define RCC_APB1ENR_PWREN   (1u << 28)
#define RCC_APB1ENR_CAN1EN  (1u << 25)
#define RCC_APB1RSTR_CAN1RST (1u << 25)

/* ---- FLASH interface, RM0090 section 3.9 ------------------------------------------------ */
typedef struct {
    HC_REG ACR;         /* 0x00 */
    HC_REG KEYR;
    HC_REG OPTKEYR;
    HC_REG SR;
    HC_REG CR;
    HC_REG OPTCR;
} FLASH_TypeDef;

#define FLASH_ACR_LATENCY_Msk 0x7u
#define FLASH_ACR_PRFTEN    (1u << 8)
#define FLASH_ACR_ICEN      (1u << 9)
#define FLASH_ACR_DCEN      (1u << 10)

/* ---- PWR, RM0090 section 5.4 -------------------------------------------------------------- */
typedef struct {
    HC_REG CR;          /* 0x00 */
    HC_REG CSR;
} PWR_TypeDef;
#define PWR_CR_VOS          (1u << 14)  /* scale 1: needed for 168 MHz */
#define PWR_CR_DBP          (1u << 8)   /* backup domain write access */
#define PWR_CSR_BRR         (1u << 3)   /* backup regulator ready */
#define PWR_CSR_BRE         (1u << 9)   /* backup regulator on: backup SRAM kept on VBAT */

/* ---- GPIO, RM0090 section 8.4 ------------------------------------------------------------ */
typedef struct {
    HC_REG MODER;       /* 0x00 */
    HC_REG OTYPER;      /* 0x04 */
    HC_REG OSPEEDR;     /* 0x08 */
    HC_REG PUPDR;       /* 0x0C */
    HC_REG IDR;         /* 0x10 */
    HC_REG ODR;         /* 0x14 */
    HC_REG BSRR;        /* 0x18 */
    HC_REG LCKR;        /* 0x1C */
    HC_REG AFR[2];      /* 0x20 AFRL, 0x24 AFRH */
} GPIO_TypeDef;
#define GPIO_MODER_AF       2u

/* ---- bxCAN, RM0090 section 32.9 ---------------------------------------------------------- */
typedef struct {
    HC_REG TIR;         /* identifier */
    HC_REG TDTR;        /* length, time stamp */
    HC_REG TDLR;        /* data bytes 0..3 */
    HC_REG TDHR;        /* data bytes 4..7 */
} CAN_TxMailBox_TypeDef;

typedef struct {
    HC_REG RIR;
    HC_REG RDTR;
    HC_REG RDLR;
    HC_REG RDHR;
} CAN_FIFOMailBox_TypeDef;

typedef struct {
    HC_REG FR1;
    HC_REG FR2;
} CAN_FilterRegister_TypeDef;

typedef struct {
    HC_REG MCR;         /* 0x000 */
    HC_REG MSR;         /* 0x004 */
    HC_REG TSR;         /* 0x008 */
    HC_REG RF0R;        /* 0x00C */
    HC_REG RF1R;        /* 0x010 */
    HC_REG IER;         /* 0x014 */
    HC_REG ESR;         /* 0x018 */
    HC_REG BTR;         /* 0x01C */
    HC_REG RESERVED0[88];
    CAN_TxMailBox_TypeDef sTxMailBox[3];     /* 0x180 */
    CAN_FIFOMailBox_TypeDef sFIFOMailBox[2]; /* 0x1B0 */
    HC_REG RESERVED1[12];
    HC_REG FMR;         /* 0x200 */
    HC_REG FM1R;        /* 0x204 */
    HC_REG RESERVED2;
    HC_REG FS1R;        /* 0x20C */
    HC_REG RESERVED3;
    HC_REG FFA1R;       /* 0x214 */
    HC_REG RESERVED4;
    HC_REG FA1R;        /* 0x21C */
    HC_REG RESERVED5[8];
    CAN_FilterRegister_TypeDef sFilterRegister[28]; /* 0x240 */
} CAN_TypeDef;

#define CAN_MCR_INRQ        (1u << 0)
#define CAN_MCR_SLEEP       (1u << 1)
#define CAN_MCR_TXFP        (1u << 2)   /* transmit in request order */
#define CAN_MCR_RFLM        (1u << 3)
#define CAN_MCR_NART        (1u << 4)
#define CAN_MCR_AWUM        (1u << 5)
#define CAN_MCR_ABOM        (1u << 6)   /* automatic bus-off management */
#define CAN_MCR_TTCM        (1u << 7)
#define CAN_MCR_RESET       (1u << 15)
#define CAN_MCR_DBF         (1u << 16)
#define CAN_MSR_INAK        (1u << 0)
#define CAN_MSR_SLAK        (1u << 1)
#define CAN_TSR_RQCP0       (1u << 0)
#define CAN_TSR_ABRQ0       (1u << 7)
#define CAN_TSR_TME0        (1u << 26)
#define CAN_TSR_TME1        (1u << 27)
#define CAN_TSR_TME2        (1u << 28)
#define CAN_RF0R_FMP0_Msk   (3u << 0)
#define CAN_RF0R_FULL0      (1u << 3)
#define CAN_RF0R_FOVR0      (1u << 4)
#define CAN_RF0R_RFOM0      (1u << 5)
#define CAN_IER_TMEIE       (1u << 0)
#define CAN_IER_FMPIE0      (1u << 1)
#define CAN_IER_FOVIE0      (1u << 3)
#define CAN_IER_BOFIE       (1u << 10)
#define CAN_IER_ERRIE       (1u << 15)
#define CAN_ESR_EWGF        (1u << 0)
#define CAN_ESR_EPVF        (1u << 1)
#define CAN_ESR_BOFF        (1u << 2)
#define CAN_ESR_TEC_Pos     16
#define CAN_ESR_REC_Pos     24
#define CAN_BTR_BRP_Pos     0
#define CAN_BTR_TS1_Pos     16
#define CAN_BTR_TS2_Pos     20
#define CAN_BTR_SJW_Pos     24
#define CAN_BTR_LBKM        (1u << 30)
#define CAN_BTR_SILM        (1u << 31)
#define CAN_TIR_TXRQ        (1u << 0)
#define CAN_TIR_RTR         (1u << 1)
#define CAN_TIR_IDE         (1u << 2)
#define CAN_TIR_STID_Pos    21
#define CAN_RIR_RTR         (1u << 1)
#define CAN_RIR_IDE         (1u << 2)
#define CAN_RIR_STID_Pos    21
#define CAN_RDTR_DLC_Msk    0xFu
#define CAN_FMR_FINIT       (1u << 0)
#define CAN_FMR_CAN2SB_Pos  8

/* ---- General-purpose timer TIM2..TIM5, RM0090 section 18.4 ------------------------------- */
typedef struct {
    HC_REG CR1;         /* 0x00 */
    HC_REG CR2;         /* 0x04 */
    HC_REG SMCR;        /* 0x08 */
    HC_REG DIER;        /* 0x0C */
    HC_REG SR;          /* 0x10 */
    HC_REG EGR;         /* 0x14 */
    HC_REG CCMR1;       /* 0x18 */
    HC_REG CCMR2;       /* 0x1C */
    HC_REG CCER;        /* 0x20 */
    HC_REG CNT;         /* 0x24 */
    HC_REG PSC;         /* 0x28 */
    HC_REG ARR;         /* 0x2C */
} TIM_TypeDef;
#define TIM_CR1_CEN         (1u << 0)
#define TIM_CR1_URS         (1u << 2)
#define TIM_DIER_UIE        (1u << 0)
#define TIM_SR_UIF          (1u << 0)
#define TIM_EGR_UG          (1u << 0)

/* ---- Cortex-M4 system control space ---------------------------------------------------- */
typedef struct {
    HC_REG CPUID;       /* 0xE000ED00 */
    HC_REG ICSR;
    HC_REG VTOR;        /* 0xE000ED08 */
    HC_REG AIRCR;
    HC_REG SCR;
    HC_REG CCR;
    volatile uint8_t SHPR[12];
    HC_REG SHCSR;       /* 0xE000ED24 */
    HC_REG CFSR;        /* 0xE000ED28 */
    HC_REG HFSR;
    HC_REG DFSR;
    HC_REG MMFAR;
    HC_REG BFAR;        /* 0xE000ED38 */
    HC_REG AFSR;
    HC_REG RESERVED0[18];
    HC_REG CPACR;       /* 0xE000ED88 */
} SCB_TypeDef;
#define SCB_AIRCR_VECTKEY   (0x05FAu << 16)
#define SCB_AIRCR_SYSRESETREQ (1u << 2)
#define SCB_CPACR_CP10_CP11_FULL (0xFu << 20)

typedef struct {
    HC_REG CTRL;        /* 0xE000E010 SYST_CSR */
    HC_REG LOAD;        /* SYST_RVR */
    HC_REG VAL;         /* SYST_CVR */
    HC_REG CALIB;
} SysTick_TypeDef;

typedef struct {
    HC_REG ISER[8];     /* 0xE000E100 */
    HC_REG RESERVED0[24];
    HC_REG ICER[8];     /* 0xE000E180 */
    HC_REG RESERVED1[24];
    HC_REG ISPR[8];     /* 0xE000E200 */
    HC_REG RESERVED2[24];
    HC_REG ICPR[8];     /* 0xE000E280 */
    HC_REG RESERVED3[24];
    HC_REG IABR[8];     /* 0xE000E300 */
    HC_REG RESERVED4[56];
    volatile uint8_t IPR[240]; /* 0xE000E400 */
} NVIC_TypeDef;

typedef struct {
    HC_REG CTRL;        /* 0xE0001000 */
    HC_REG CYCCNT;      /* 0xE0001004 */
} DWT_TypeDef;
#define DWT_CTRL_CYCCNTENA  (1u << 0)
#define DEMCR               (*(HC_REG *)0xE000EDFCu)
#define DEMCR_TRCENA        (1u << 24)

/* ---- Interrupt numbers (RM0090 table 61) used here ------------------------------------- */
enum {
    CAN1_TX_IRQn = 19,
    CAN1_RX0_IRQn = 20,
    CAN1_RX1_IRQn = 21,
    CAN1_SCE_IRQn = 22,
    TIM2_IRQn = 28,
    HC_STM32F405_IRQ_COUNT = 82
};

/* ---- Base addresses, RM0090 table 1 ------------------------------------------------------ */
#define TIM2_BASE   0x40000000u
#define PWR_BASE    0x40007000u
#define CAN1_BASE   0x40006400u
#define GPIOA_BASE  0x40020000u
#define GPIOB_BASE  0x40020400u
#define GPIOD_BASE  0x40020C00u
#define RCC_BASE    0x40023800u
#define FLASH_R_BASE 0x40023C00u
#define BKPSRAM_BASE 0x40024000u   /* 4 KB backup SRAM, RM0090 5.1.2 */

#define TIM2   ((TIM_TypeDef *)TIM2_BASE)
#define PWR    ((PWR_TypeDef *)PWR_BASE)
#define CAN1   ((CAN_TypeDef *)CAN1_BASE)
#define GPIOA  ((GPIO_TypeDef *)GPIOA_BASE)
#define GPIOB  ((GPIO_TypeDef *)GPIOB_BASE)
#define GPIOD  ((GPIO_TypeDef *)GPIOD_BASE)
#define RCC    ((RCC_TypeDef *)RCC_BASE)
#define FLASH  ((FLASH_TypeDef *)FLASH_R_BASE)
#define SCB    ((SCB_TypeDef *)0xE000ED00u)
#define SysTick ((SysTick_TypeDef *)0xE000E010u)
#define NVIC   ((NVIC_TypeDef *)0xE000E100u)
#define DWT    ((DWT_TypeDef *)0xE0001000u)

/* Layout checks against RM0090 offsets (C99: a negative array size fails the build). */
#include <stddef.h>
#define HC_REG_CHECK(name, cond) typedef char hc_reg_check_##name[(cond) ? 1 : -1]
HC_REG_CHECK(RCC_TypeDef_APB1ENR, offsetof(RCC_TypeDef, APB1ENR) == 0x40);
HC_REG_CHECK(CAN_TypeDef_sTxMailBox, offsetof(CAN_TypeDef, sTxMailBox) == 0x180);
HC_REG_CHECK(CAN_TypeDef_sFIFOMailBox, offsetof(CAN_TypeDef, sFIFOMailBox) == 0x1B0);
HC_REG_CHECK(CAN_TypeDef_FMR, offsetof(CAN_TypeDef, FMR) == 0x200);
HC_REG_CHECK(CAN_TypeDef_FA1R, offsetof(CAN_TypeDef, FA1R) == 0x21C);
HC_REG_CHECK(CAN_TypeDef_sFilterRegister, offsetof(CAN_TypeDef, sFilterRegister) == 0x240);
HC_REG_CHECK(TIM_TypeDef_ARR, offsetof(TIM_TypeDef, ARR) == 0x2C);
HC_REG_CHECK(SCB_TypeDef_CFSR, offsetof(SCB_TypeDef, CFSR) == 0x28);
HC_REG_CHECK(SCB_TypeDef_CPACR, offsetof(SCB_TypeDef, CPACR) == 0x88);
HC_REG_CHECK(NVIC_TypeDef_IPR, offsetof(NVIC_TypeDef, IPR) == 0x300);

static inline void hc_nvic_enable(unsigned irq, uint8_t prio)
{
    NVIC->IPR[irq] = (uint8_t)(prio << 4);   /* STM32F4 implements the top 4 priority bits */
    NVIC->ISER[irq >> 5] = 1u << (irq & 31u);
}

static inline void hc_nvic_disable(unsigned irq)
{
    NVIC->ICER[irq >> 5] = 1u << (irq & 31u);
}

#endif
