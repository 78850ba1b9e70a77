/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lpuart.h
 * @brief Interrupt-driven LPUART driver of the Teensy 4.1 image: RX and TX ring buffers,
 *        8N1 or 8E2, optional RX/TX inversion (SBUS needs no external inverter).
 */
#ifndef FW_LPUART_H
#define FW_LPUART_H

#include <stdint.h>

/** @brief The UARTs the image uses. */
typedef enum {
    FW_UART_RX = 0,  /**< LPUART6 (Teensy Serial1): receiver in on pin 0, flight controller out on pin 1. */
    FW_UART_NAV = 1, /**< LPUART4 (Serial2): VN-200 TX1 on pin 7, VN-200 RX1 on pin 8. */
    FW_UART_TEL = 2, /**< LPUART2 (Serial3): telemetry out on pin 14. */
    FW_UART_RADIO = 3, /**< LPUART3 (Serial4): CRSF telemetry toward the receiver (the radio's screen) on pin 17. */
    FW_UART_COUNT = 4
} fw_uart_t;

/**
 * @brief Configure a UART (clock gate, pins, baud, framing, interrupt).
 * @param[in] u the UART.
 * @param[in] baud baud rate (from the 24 MHz UART clock; the best oversampling is chosen).
 * @param[in] even_parity_2stop 1: 8E2 (SBUS), 0: 8N1.
 * @param[in] invert 1: RX and TX inverted (SBUS).
 */
void lpuart_init(fw_uart_t u, uint32_t baud, uint32_t even_parity_2stop, uint32_t invert);

/**
 * @brief Take received bytes, in order, up to the first byte received with a parity, framing or
 *        noise error: that byte is consumed, not copied, and *byte_error is set to 1 (0 otherwise).
 * @param[in] u the UART.
 * @param[out] buf received bytes.
 * @param[out] stamps the DWT cycle counter (600 MHz) when the receive interrupt took each byte,
 *             so that arrival times and idle gaps do not depend on when the main loop reads;
 *             after an errored byte, stamps[return value] is that byte's. May be NULL.
 * @param[in] n capacity of buf and stamps.
 * @param[out] byte_error 1 when the read stopped at an errored byte; may be NULL.
 * @return bytes copied to buf (at most n).
 */
uint32_t lpuart_read(fw_uart_t u, uint8_t *buf, uint32_t *stamps, uint32_t n, uint32_t *byte_error);

/**
 * @brief Queue bytes for transmission; drops what does not fit.
 * @return bytes queued.
 */
uint32_t lpuart_write(fw_uart_t u, const uint8_t *buf, uint32_t n);

/**
 * @brief Wait until every queued byte has left the UART (bounded: at most about 100 ms).
 * @param[in] u the UART.
 * @return 1 when the transmitter is idle, 0 after the bound.
 */
uint32_t lpuart_flush(fw_uart_t u);

/** @brief What a UART lost since boot (each counter wraps modulo 2^32). */
typedef struct {
    uint32_t rx_overflow; /**< Received bytes dropped because the RX ring was full (the main loop fell behind). */
    uint32_t rx_overrun;  /**< Hardware receiver overruns (STAT OR: the interrupt came too late). */
    uint32_t tx_dropped;  /**< Bytes lpuart_write could not queue (TX ring full). */
} fw_uart_counters_t;

/**
 * @brief The loss counters of a UART.
 * @param[in] u the UART.
 * @param[out] c the counters.
 */
void lpuart_counters(fw_uart_t u, fw_uart_counters_t *c);

/** @brief Interrupt handlers (vector table). */
void lpuart2_irq(void);
/** @brief Interrupt handler of LPUART3. */
void lpuart3_irq(void);
/** @brief Interrupt handler of LPUART4. */
void lpuart4_irq(void);
/** @brief Interrupt handler of LPUART6. */
void lpuart6_irq(void);

#endif
