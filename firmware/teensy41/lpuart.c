/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lpuart.c
 * @brief LPUART driver (RM chapter 49) for the four UARTs of the Teensy 4.1 image.
 */
#include "lpuart.h"

#include <stddef.h>

#include "imxrt1062.h"

#define RING (512U) /* power of two */
#define UART_CLOCK_HZ (24000000U)

typedef struct {
    uint32_t base;
    uint32_t irq;
    volatile uint32_t rx_head; /* written by the interrupt */
    volatile uint32_t rx_tail; /* written by the main loop */
    volatile uint32_t tx_head; /* written by the main loop */
    volatile uint32_t tx_tail; /* written by the interrupt */
    uint16_t rx[RING]; /* the byte, and RX_BYTE_ERROR when it came with a parity, framing or noise error */
    uint8_t tx[RING];
    volatile uint32_t rx_overflow; /* written by the interrupt: bytes dropped, ring full */
    volatile uint32_t rx_overrun;  /* written by the interrupt: hardware overruns (STAT OR) */
    uint32_t tx_dropped;           /* written by the main loop: bytes lpuart_write could not queue */
} port_t;

static port_t ports[FW_UART_COUNT] = {
    {LPUART6_BASE, LPUART6_IRQ, 0U, 0U, 0U, 0U, {0}, {0}, 0U, 0U, 0U},
    {LPUART4_BASE, LPUART4_IRQ, 0U, 0U, 0U, 0U, {0}, {0}, 0U, 0U, 0U},
    {LPUART2_BASE, LPUART2_IRQ, 0U, 0U, 0U, 0U, {0}, {0}, 0U, 0U, 0U},
    {LPUART3_BASE, LPUART3_IRQ, 0U, 0U, 0U, 0U, {0}, {0}, 0U, 0U, 0U},
};
/* the DWT cycle counter when the interrupt took each byte of a port's RX ring (zero-initialised,
 * apart from ports so that it takes no flash) */
static uint32_t rx_cycles[FW_UART_COUNT][RING];

#define RX_BYTE_ERROR (0x100U)
/* LPUART DATA: NOISY (15), PARITYE (14), FRETSC (13: framing error on a read) of the word read */
#define DATA_ERRORS ((1UL << 15) | (1UL << 14) | (1UL << 13))
#define STAT_RXINV (0x10000000U) /* bit 28 */
#define STAT_TDRE (0x00800000U) /* bit 23 */
#define STAT_TC (0x00400000U) /* bit 22 */
#define FLUSH_LIMIT (60000000UL) /* status reads: about 100 ms at 600 MHz, far longer than a 512-byte ring at 115200 baud */
#define STAT_RDRF (0x00200000U) /* bit 21 */
#define STAT_ERRORS (0x001F0000U) /* bits 20..16: IDLE, OR, NF, FE, PF */
#define STAT_OR (0x00080000U) /* bit 19 */
#define CTRL_TXINV (0x10000000U) /* bit 28 */
#define CTRL_TIE (0x00800000U) /* bit 23 */
#define CTRL_RIE (0x00200000U) /* bit 21 */
#define CTRL_TE (0x00080000U) /* bit 19 */
#define CTRL_RE (0x00040000U) /* bit 18 */
#define CTRL_M (0x00000010U) /* bit 4 */
#define CTRL_PE (0x00000002U) /* bit 1 */
#define BAUD_BOTHEDGE (0x00020000U) /* bit 17 */
#define BAUD_SBNS (0x00002000U) /* bit 13 */
#define FIFO_TXFE (1UL << 7)
#define FIFO_RXFE (1UL << 3)
#define FIFO_RXIDEN_1 (1UL << 10)

static void pins(fw_uart_t u)
{
    CCM_CCGR4 |= (3UL << 2); /* IOMUXC clock */
    if (u == FW_UART_RX) {
        CCM_CCGR3 |= (3UL << 6); /* LPUART6 */
        IOMUXC_MUX_GPIO_AD_B0_03 = IOMUXC_MUX_ALT2;
        IOMUXC_PAD_GPIO_AD_B0_03 = IOMUXC_PAD_UART;
        IOMUXC_LPUART6_RX_SELECT_INPUT = 1U;
        IOMUXC_MUX_GPIO_AD_B0_02 = IOMUXC_MUX_ALT2;
        IOMUXC_PAD_GPIO_AD_B0_02 = IOMUXC_PAD_UART;
        IOMUXC_LPUART6_TX_SELECT_INPUT = 1U;
    } else if (u == FW_UART_NAV) {
        CCM_CCGR1 |= (3UL << 24); /* LPUART4 */
        IOMUXC_MUX_GPIO_B1_01 = IOMUXC_MUX_ALT2;
        IOMUXC_PAD_GPIO_B1_01 = IOMUXC_PAD_UART;
        IOMUXC_LPUART4_RX_SELECT_INPUT = 2U;
        IOMUXC_MUX_GPIO_B1_00 = IOMUXC_MUX_ALT2;
        IOMUXC_PAD_GPIO_B1_00 = IOMUXC_PAD_UART;
    } else if (u == FW_UART_TEL) {
        CCM_CCGR0 |= (3UL << 28); /* LPUART2 */
        IOMUXC_MUX_GPIO_AD_B1_02 = IOMUXC_MUX_ALT2;
        IOMUXC_PAD_GPIO_AD_B1_02 = IOMUXC_PAD_UART;
    } else {
        CCM_CCGR0 |= (3UL << 12); /* LPUART3: transmit only, its RX pad is not routed */
        IOMUXC_MUX_GPIO_AD_B1_06 = IOMUXC_MUX_ALT2;
        IOMUXC_PAD_GPIO_AD_B1_06 = IOMUXC_PAD_UART;
    }
}

/** BAUD register for a rate: oversampling ratio 4..32 and divider with the smallest error (the
 *  highest ratio among equals, for the best sampling of each bit). */
static uint32_t baud_reg(uint32_t baud)
{
    uint32_t best_osr = 16U;
    uint32_t best_sbr = 1U;
    uint32_t best_err = 0xFFFFFFFFU;
    uint32_t osr;
    for (osr = 32U; osr >= 4U; osr--) {
        const uint32_t div = osr * baud;
        uint32_t sbr = (UART_CLOCK_HZ + (div / 2U)) / div;
        if (sbr < 1U) {
            sbr = 1U;
        }
        if (sbr > 8191U) {
            sbr = 8191U;
        }
        {
            const uint32_t actual = UART_CLOCK_HZ / (osr * sbr);
            const uint32_t above = actual - baud; /* the one of the two that does not wrap is used */
            const uint32_t below = baud - actual;
            const uint32_t err = (actual > baud) ? above : below;
            if (err < best_err) {
                best_err = err;
                best_osr = osr;
                best_sbr = sbr;
            }
        }
    }
    return ((best_osr - 1U) << 24) | best_sbr | ((best_osr < 8U) ? BAUD_BOTHEDGE : 0U);
}

void lpuart_init(fw_uart_t u, uint32_t baud, uint32_t even_parity_2stop, uint32_t invert)
{
    port_t *p = &ports[u];
    const uint32_t b = p->base;
    pins(u);
    LPUART_GLOBAL(b) = (1UL << 1); /* software reset */
    LPUART_GLOBAL(b) = 0U;
    LPUART_BAUD(b) = baud_reg(baud) | ((even_parity_2stop != 0U) ? BAUD_SBNS : 0U);
    LPUART_FIFO(b) = FIFO_TXFE | FIFO_RXFE | FIFO_RXIDEN_1; /* RDRF also after one idle character */
    LPUART_WATER(b) = 0U;
    LPUART_STAT(b) = STAT_ERRORS | ((invert != 0U) ? STAT_RXINV : 0U);
    /* 8E2: 9-bit frames with the parity as the ninth bit (M, PE, PT = 0 even) */
    LPUART_CTRL(b) = CTRL_TE | CTRL_RE | CTRL_RIE | ((even_parity_2stop != 0U) ? (CTRL_M | CTRL_PE) : 0U) |
                     ((invert != 0U) ? CTRL_TXINV : 0U);
    NVIC_IPR_BYTE(p->irq) = 0x40U;
    NVIC_ISER(p->irq / 32U) = (1UL << (p->irq % 32U));
}

static void service(port_t *p, uint32_t *stamp)
{
    const uint32_t b = p->base;
    uint32_t n;
    /* bounded: the RX FIFO has 4 entries, the TX FIFO 4 */
    for (n = 0U; (n < 8U) && ((LPUART_STAT(b) & STAT_RDRF) != 0U); n++) {
        const uint32_t w = LPUART_DATA(b);
        const uint16_t d = (uint16_t)((w & 0xFFU) | (((w & DATA_ERRORS) != 0U) ? RX_BYTE_ERROR : 0U));
        const uint32_t h = p->rx_head;
        if (((h + 1U) & (RING - 1U)) != p->rx_tail) {
            p->rx[h] = d;
            stamp[h] = DWT_CYCCNT; /* read only: safe in the interrupt */
            p->rx_head = (h + 1U) & (RING - 1U);
        } else {
            p->rx_overflow++;
        }
    }
    if ((LPUART_STAT(b) & STAT_OR) != 0U) {
        p->rx_overrun++;
    }
    LPUART_STAT(b) = (LPUART_STAT(b) & STAT_RXINV) | STAT_ERRORS; /* clear error flags, keep RXINV */
    if ((LPUART_CTRL(b) & CTRL_TIE) != 0U) {
        for (n = 0U; (n < 8U) && ((LPUART_STAT(b) & STAT_TDRE) != 0U) && (p->tx_tail != p->tx_head); n++) {
            LPUART_DATA(b) = p->tx[p->tx_tail];
            p->tx_tail = (p->tx_tail + 1U) & (RING - 1U);
        }
        if (p->tx_tail == p->tx_head) {
            LPUART_CTRL(b) &= ~CTRL_TIE;
        }
    }
}

void lpuart2_irq(void) { service(&ports[FW_UART_TEL], rx_cycles[FW_UART_TEL]); }
void lpuart3_irq(void) { service(&ports[FW_UART_RADIO], rx_cycles[FW_UART_RADIO]); }
void lpuart4_irq(void) { service(&ports[FW_UART_NAV], rx_cycles[FW_UART_NAV]); }
void lpuart6_irq(void) { service(&ports[FW_UART_RX], rx_cycles[FW_UART_RX]); }

uint32_t lpuart_read(fw_uart_t u, uint8_t *buf, uint32_t *stamps, uint32_t n, uint32_t *byte_error)
{
    port_t *p = &ports[u];
    uint32_t k = 0U;
    uint32_t stop = 0U;
    if (byte_error != NULL) {
        *byte_error = 0U;
    }
    while ((k < n) && (stop == 0U) && (p->rx_tail != p->rx_head)) {
        const uint16_t d = p->rx[p->rx_tail];
        if (stamps != NULL) {
            stamps[k] = rx_cycles[u][p->rx_tail]; /* k < n: an errored byte leaves its stamp after the bytes */
        }
        p->rx_tail = (p->rx_tail + 1U) & (RING - 1U);
        if ((d & RX_BYTE_ERROR) != 0U) {
            /* the errored byte is consumed, not returned */
            if (byte_error != NULL) {
                *byte_error = 1U;
            }
            stop = 1U;
        } else {
            buf[k] = (uint8_t)(d & 0xFFU);
            k++;
        }
    }
    return k;
}

uint32_t lpuart_flush(fw_uart_t u)
{
    const port_t *p = &ports[u];
    uint32_t n;
    for (n = 0U; (n < FLUSH_LIMIT) && ((p->tx_tail != p->tx_head) || ((LPUART_STAT(p->base) & STAT_TC) == 0U)); n++) {
    }
    return ((p->tx_tail == p->tx_head) && ((LPUART_STAT(p->base) & STAT_TC) != 0U)) ? 1U : 0U;
}

uint32_t lpuart_write(fw_uart_t u, const uint8_t *buf, uint32_t n)
{
    port_t *p = &ports[u];
    uint32_t k = 0U;
    while ((k < n) && (((p->tx_head + 1U) & (RING - 1U)) != p->tx_tail)) {
        p->tx[p->tx_head] = buf[k];
        p->tx_head = (p->tx_head + 1U) & (RING - 1U);
        k++;
    }
    p->tx_dropped += n - k;
    /* enable the transmit interrupt with interrupts masked (the handler clears TIE) */
    __asm__ volatile("cpsid i" ::: "memory");
    LPUART_CTRL(p->base) |= CTRL_TIE;
    __asm__ volatile("cpsie i" ::: "memory");
    return k;
}

void lpuart_counters(fw_uart_t u, fw_uart_counters_t *c)
{
    const port_t *p = &ports[u];
    c->rx_overflow = p->rx_overflow;
    c->rx_overrun = p->rx_overrun;
    c->tx_dropped = p->tx_dropped;
}
