/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imxrt1062.h
 * @brief The i.MX RT1062 registers the Teensy 4.1 image uses, with the reference-manual
 *        register and bit of each (IMXRT1060RM: i.MX RT1060 Processor Reference Manual;
 *        ARMv7-M ARM for the core's System Control Space). Only what the image touches.
 */
#ifndef FW_IMXRT1062_H
#define FW_IMXRT1062_H

#include <stdint.h>

/** @brief A 32-bit memory-mapped register. */
#define REG32(addr) (*(volatile uint32_t *)(addr))

/* ---- Cortex-M7 System Control Space (ARMv7-M ARM B3.2) ---- */
#define SCB_VTOR REG32(0xE000ED08UL)  /**< Vector table offset register. */
#define SCB_CPACR REG32(0xE000ED88UL) /**< Coprocessor access: CP10/CP11 at bits 20..23 (0xF = full access). */
#define SCB_CPACR_FPU_FULL (0xFUL << 20)
#define NVIC_ISER(n) REG32(0xE000E100UL + (4UL * (n))) /**< Interrupt set-enable, 32 IRQs per word. */
#define NVIC_ICER(n) REG32(0xE000E180UL + (4UL * (n))) /**< Interrupt clear-enable, 32 IRQs per word. */
#define NVIC_ICPR(n) REG32(0xE000E280UL + (4UL * (n))) /**< Interrupt clear-pending, 32 IRQs per word. */
#define SCB_ICSR REG32(0xE000ED04UL)  /**< PENDSTCLR bit 25: clear a pending SysTick. */
#define SCB_ICSR_PENDSTCLR (1UL << 25)
#define SYST_CSR REG32(0xE000E010UL)  /**< SysTick control: ENABLE bit 0, TICKINT bit 1 (0: stopped). */
#define NVIC_IPR_BYTE(irq) (*(volatile uint8_t *)(0xE000E400UL + (irq))) /**< Priority, upper 4 bits used. */
/* DWT cycle counter (ARMv7-M ARM C1.8): DEMCR.TRCENA enables the DWT, DWT_CTRL.CYCCNTENA the
 * counter; the Cortex-M7 also needs its lock access register unlocked with 0xC5ACCE55. */
#define DEMCR REG32(0xE000EDFCUL)
#define DEMCR_TRCENA (1UL << 24)
#define DWT_CTRL REG32(0xE0001000UL)
#define DWT_CTRL_CYCCNTENA (1UL << 0)
#define DWT_CYCCNT REG32(0xE0001004UL)
#define DWT_LAR REG32(0xE0001FB0UL)
#define DWT_LAR_KEY (0xC5ACCE55UL)

/* ---- IOMUXC_GPR (RM chapter 11, IOMUXC GPR): FlexRAM banks ---- */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D10: the startup's assembly writes these three */
#define IOMUXC_GPR_GPR14 REG32(0x400AC038UL) /**< CM7_CFGDTCMSZ bits 23..20, CM7_CFGITCMSZ bits 19..16. */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D10 */
#define IOMUXC_GPR_GPR16 REG32(0x400AC040UL) /**< bit 2 FLEXRAM_BANK_CFG_SEL (1: banks from GPR17), bit 1 INIT_DTCM_EN, bit 0 INIT_ITCM_EN. */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D10 */
#define IOMUXC_GPR_GPR17 REG32(0x400AC044UL) /**< FLEXRAM_BANK_CFG: 2 bits per 32 KiB bank, 00 off, 01 OCRAM, 10 DTCM, 11 ITCM. */

/* ---- IOMUXC pads (RM chapter 11, SW_MUX_CTL_PAD_*, SW_PAD_CTL_PAD_*, *_SELECT_INPUT) ---- */
#define IOMUXC_MUX_GPIO_AD_B0_02 REG32(0x401F80C4UL) /**< Teensy pin 1: ALT2 = LPUART6_TX. */
#define IOMUXC_MUX_GPIO_AD_B0_03 REG32(0x401F80C8UL) /**< Teensy pin 0: ALT2 = LPUART6_RX. */
#define IOMUXC_MUX_GPIO_AD_B1_02 REG32(0x401F8104UL) /**< Teensy pin 14: ALT2 = LPUART2_TX. */
#define IOMUXC_MUX_GPIO_AD_B1_06 REG32(0x401F8114UL) /**< Teensy pin 17: ALT2 = LPUART3_TX. */
#define IOMUXC_MUX_GPIO_B1_00 REG32(0x401F817CUL)    /**< Teensy pin 8: ALT2 = LPUART4_TX. */
#define IOMUXC_MUX_GPIO_B1_01 REG32(0x401F8180UL)    /**< Teensy pin 7: ALT2 = LPUART4_RX. */
#define IOMUXC_PAD_GPIO_AD_B0_02 REG32(0x401F82B4UL)
#define IOMUXC_PAD_GPIO_AD_B0_03 REG32(0x401F82B8UL)
#define IOMUXC_PAD_GPIO_AD_B1_02 REG32(0x401F82F4UL)
#define IOMUXC_PAD_GPIO_AD_B1_06 REG32(0x401F8304UL)
#define IOMUXC_PAD_GPIO_B1_00 REG32(0x401F836CUL)
#define IOMUXC_PAD_GPIO_B1_01 REG32(0x401F8370UL)
#define IOMUXC_LPUART4_RX_SELECT_INPUT REG32(0x401F8540UL) /**< 2: GPIO_B1_01. */
#define IOMUXC_LPUART6_RX_SELECT_INPUT REG32(0x401F8550UL) /**< 1: GPIO_AD_B0_03. */
#define IOMUXC_LPUART6_TX_SELECT_INPUT REG32(0x401F8554UL) /**< 1: GPIO_AD_B0_02. */
#define IOMUXC_MUX_GPIO_B0_03 REG32(0x401F8148UL)    /**< Teensy pin 13 (the LED): ALT5 = GPIO2_IO03. */
#define IOMUXC_PAD_GPIO_B0_03 REG32(0x401F8338UL)
#define IOMUXC_MUX_ALT2 (2UL)
#define IOMUXC_MUX_ALT5 (5UL)
/** Pad of the LED output: DSE 6 (bits 5..3), SPEED 2 (bits 7..6), no pull. */
#define IOMUXC_PAD_LED ((6UL << 3) | (2UL << 6))
/** Pad: DSE 6 (bits 5..3), SPEED 2 (bits 7..6), PKE (bit 12), PUE (bit 13), PUS 3 = 22k pull-up (bits 15..14), HYS (bit 16). */
#define IOMUXC_PAD_UART ((6UL << 3) | (2UL << 6) | (1UL << 12) | (1UL << 13) | (3UL << 14) | (1UL << 16))

/* ---- CCM (RM chapter 14) ---- */
#define CCM_CACRR REG32(0x400FC010UL)  /**< ARM_PODF bits 2..0: PLL1 divider. */
#define CCM_CBCDR REG32(0x400FC014UL)  /**< PERIPH_CLK_SEL bit 25, AHB_PODF bits 12..10, IPG_PODF bits 9..8. */
#define CCM_CBCMR REG32(0x400FC018UL)  /**< PRE_PERIPH_CLK_SEL bits 19..18 (3: PLL1 / ARM_PODF), PERIPH_CLK2_SEL bits 13..12 (1: oscillator). */
#define CCM_CSCDR1 REG32(0x400FC024UL) /**< UART_CLK_SEL bit 6 (1: 24 MHz oscillator), UART_CLK_PODF bits 5..0. */
#define CCM_CDHIPR REG32(0x400FC048UL) /**< Handshake busy: PERIPH_CLK_SEL_BUSY bit 5, ARM_PODF_BUSY bit 16, AHB_PODF_BUSY bit 1. */
#define CCM_CCGR0 REG32(0x400FC068UL)  /**< CG6 bits 13..12: LPUART3; CG14 bits 29..28: LPUART2; CG15 bits 31..30: GPIO2. */
#define CCM_CCGR0_GPIO2 (3UL << 30)    /**< CCGR0 CG15: GPIO2. */

/* ---- GPIO2 (RM chapter 12; IOMUXC_GPR_GPR27 at its reset value 0 gives the pads to GPIO2, not GPIO7) ---- */
#define GPIO2_GDIR REG32(0x401BC004UL)     /**< Direction, 1 output. */
#define GPIO2_DR_SET REG32(0x401BC084UL)   /**< Write 1: output high. */
#define GPIO2_DR_CLEAR REG32(0x401BC088UL) /**< Write 1: output low. */
#define GPIO2_LED (1UL << 3)               /**< GPIO2_IO03: Teensy pin 13, the LED. */
#define CCM_CCGR1 REG32(0x400FC06CUL)  /**< CG12 bits 25..24: LPUART4. */
#define CCM_CCGR3 REG32(0x400FC074UL)  /**< CG3 bits 7..6: LPUART6. */
#define CCM_CCGR4 REG32(0x400FC078UL)  /**< CG1 bits 3..2: IOMUXC. */
#define CCM_CCGR6 REG32(0x400FC080UL)  /**< CG3 bits 7..6: DCDC. */
#define CCM_CCGR1_PIT (3UL << 12)      /**< CCGR1 CG6: PIT. */
#define CCM_CCGR6_DCDC (3UL << 6)      /**< CCGR6 CG3: DCDC. */
#define CCM_CDHIPR_PERIPH2_CLK_SEL_BUSY (1UL << 3)
#define CCM_CDHIPR_PERIPH_CLK_SEL_BUSY (1UL << 5)
#define CCM_ANALOG_PLL_ARM REG32(0x400D8000UL) /**< LOCK bit 31, BYPASS bit 16, ENABLE bit 13, POWERDOWN bit 12, DIV_SELECT bits 6..0 (Fout = 24 MHz x DIV_SELECT / 2). */
#define PLL_ARM_LOCK (1UL << 31)
#define PLL_ARM_BYPASS (1UL << 16)
#define PLL_ARM_ENABLE (1UL << 13)
#define PLL_ARM_POWERDOWN (1UL << 12)

/* ---- PIT (RM chapter 53): may be left running by the boot ROM ---- */
#define PIT_MCR REG32(0x40084000UL)                           /**< MDIS bit 1 (module disabled). */
#define PIT_TCTRL(n) REG32(0x40084108UL + (0x10UL * (n)))     /**< TEN bit 0, TIE bit 1. */
#define PIT_TFLG(n) REG32(0x4008410CUL + (0x10UL * (n)))      /**< TIF bit 0 (w1c). */
#define PIT_CHANNELS (4U)
#define DCDC_REG0 REG32(0x40080000UL) /**< STS_DC_OK bit 31. */
#define DCDC_REG3 REG32(0x4008000CUL) /**< TRG bits 4..0: VDD_SOC = 0.8 V + 25 mV x TRG. */

/* ---- RTWDOG (WDOG3, RM chapter 57): may be enabled out of reset ---- */
#define RTWDOG_CS REG32(0x400BC000UL)    /**< EN bit 7, UPDATE bit 5, CLK bits 9..8 (1: LPO 32 kHz), RCS bit 10, ULK bit 11, CMD32EN bit 13. */
#define RTWDOG_CS_EN (1UL << 7)
#define RTWDOG_CS_UPDATE (1UL << 5)
#define RTWDOG_CS_CLK_LPO (1UL << 8)
#define RTWDOG_CS_RCS (1UL << 10)
#define RTWDOG_CS_ULK (1UL << 11)
#define RTWDOG_CS_CMD32EN (1UL << 13)
#define RTWDOG_UNLOCK (0xD928C520UL)
#define RTWDOG_REFRESH (0xB480A602UL)
#define RTWDOG_LPO_HZ (32000UL)
#define RTWDOG_CNT REG32(0x400BC004UL)   /**< Unlock: 0xD928C520 in 32-bit command mode. */
#define RTWDOG_TOVAL REG32(0x400BC008UL) /**< Timeout value. */

/* ---- LPUART (RM chapter 49): base addresses and register offsets ---- */
#define LPUART2_BASE (0x40188000UL)
#define LPUART3_BASE (0x4018C000UL)
#define LPUART4_BASE (0x40190000UL)
#define LPUART6_BASE (0x40198000UL)
#define LPUART2_IRQ (21U) /**< NVIC interrupt numbers (RM chapter 4, interrupts table). */
#define LPUART3_IRQ (22U)
#define LPUART4_IRQ (23U)
#define LPUART6_IRQ (25U)
#define LPUART_GLOBAL(b) REG32((b) + 0x08UL) /**< RST bit 1: software reset. */
#define LPUART_BAUD(b) REG32((b) + 0x10UL)   /**< OSR bits 28..24 (ratio - 1), BOTHEDGE bit 17, SBNS bit 13 (2 stop bits), SBR bits 12..0. */
#define LPUART_STAT(b) REG32((b) + 0x14UL)   /**< RXINV bit 28, TDRE bit 23, RDRF bit 21, IDLE bit 20, OR bit 19, NF 18, FE 17, PF 16 (w1c). */
#define LPUART_CTRL(b) REG32((b) + 0x18UL)   /**< TXINV bit 28, TIE bit 23, RIE bit 21, TE bit 19, RE bit 18, M bit 4 (9 bits), PE bit 1, PT bit 0 (0 even). */
#define LPUART_DATA(b) REG32((b) + 0x1CUL)   /**< Bits 7..0 data; RXEMPT bit 12 on read. */
#define LPUART_FIFO(b) REG32((b) + 0x28UL)   /**< TXFE bit 7, RXFE bit 3, RXIDEN bits 12..10, RXFLUSH bit 14, TXFLUSH bit 15. */
#define LPUART_WATER(b) REG32((b) + 0x2CUL)  /**< RXWATER bits 17..16, TXWATER bits 1..0. */

#endif
