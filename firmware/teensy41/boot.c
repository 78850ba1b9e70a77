/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file boot.c
 * @brief The boot image header the i.MX RT1062 boot ROM reads from FlexSPI NOR (RM chapter 9,
 *        "System Boot": FlexSPI NOR boot, Image Vector Table and Boot Data):
 * - 0x60000000: FlexSPI NOR configuration block, 512 bytes, tag "FCFB" (0x42464346);
 * - 0x60001000: Image Vector Table, header 0x432000D1 (tag 0xD1, length 32, version 4.3);
 * - 0x60001020: Boot Data (start, length, plugin flag).
 * The Teensy 4.1 flash is a Winbond W25Q64JV (8 MiB, quad I/O, QE set): read command 0xEB with
 * 24 address bits on 4 pads, 6 dummy cycles, data on 4 pads, at 100 MHz.
 * The sections are placed by teensy41.ld.
 */
#include <stdint.h>

extern void Reset_Handler(void);
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8: a linker symbol has no size */
extern const uint8_t _flash_image_len[]; /* linker symbol: image length, bytes */

/* FlexSPI LUT instruction: opcode (bits 15..10), pads (9..8: 0 one, 1 two, 2 four), operand. */
#define LUT_INSTR(op, pads, operand) ((uint32_t)(((uint32_t)(op) << 10) | ((uint32_t)(pads) << 8) | (uint32_t)(operand)))
#define LUT_SEQ(op0, pads0, operand0, op1, pads1, operand1) \
    ((LUT_INSTR((op0), (pads0), (operand0))) | ((LUT_INSTR((op1), (pads1), (operand1))) << 16))
#define LUT_CMD_SDR (0x01U)
#define LUT_RADDR_SDR (0x02U)
#define LUT_READ_SDR (0x09U)
#define LUT_DUMMY_SDR (0x0CU)
#define LUT_STOP (0x00U)
#define PAD1 (0U)
#define PAD4 (2U)

/** The 512-byte configuration block as words (the layout of the RM's FlexSPI NOR configuration
 *  block; word index = byte offset / 4). */
__attribute__((used, section(".flashconfig"))) static const uint32_t flexspi_nor_config[128] = {
    [0x000 / 4] = 0x42464346UL, /* tag "FCFB" */
    [0x004 / 4] = 0x56010400UL, /* version 1.4.0 */
    /* 0x00C: readSampleClkSrc 1 (loopback from the DQS pad), csHoldTime 3, csSetupTime 3, columnAddressWidth 0 */
    [0x00C / 4] = 0x00030301UL,
    /* 0x044: deviceType 1 (serial NOR), sflashPadType 4 (quad), serialClkFreq 6 (100 MHz), lutCustomSeqEnable 0 */
    [0x044 / 4] = 0x00060401UL,
    [0x050 / 4] = 0x00800000UL, /* sflashA1Size: 8 MiB */
    /* 0x080: lookupTable[0], the read sequence: 0xEB, 24-bit address, 6 dummy cycles, read */
    [0x080 / 4] = LUT_SEQ(LUT_CMD_SDR, PAD1, 0xEBU, LUT_RADDR_SDR, PAD4, 24U),
    [0x084 / 4] = LUT_SEQ(LUT_DUMMY_SDR, PAD4, 6U, LUT_READ_SDR, PAD4, 4U),
    [0x088 / 4] = LUT_SEQ(LUT_STOP, PAD1, 0U, LUT_STOP, PAD1, 0U),
    /* serial NOR part: 0x1C0 pageSize 256, 0x1C4 sectorSize 4 KiB, 0x1C8 ipcmdSerialClkFreq 1 (30 MHz),
       isUniformBlockSize 0, 0x1D0 blockSize 64 KiB */
    [0x1C0 / 4] = 256UL,
    [0x1C4 / 4] = 4096UL,
    [0x1C8 / 4] = 0x00000001UL,
    [0x1D0 / 4] = 65536UL,
};

/** Image Vector Table (8 words). */
__attribute__((used, section(".ivt"))) static const uint32_t image_vector_table[8] = {
    0x432000D1UL,                   /* header */
    (uint32_t)&Reset_Handler,       /* entry */
    0UL,                            /* reserved */
    0UL,                            /* DCD: none */
    0x60001020UL,                   /* boot data */
    0x60001000UL,                   /* self */
    0UL,                            /* CSF: none (not signed) */
    0UL};                           /* reserved */

/** Boot Data: the image starts at the beginning of FlexSPI and has _flash_image_len bytes. */
__attribute__((used, section(".bootdata"))) static const uint32_t boot_data[4] = {
    0x60000000UL, (uint32_t)_flash_image_len, 0UL /* not a plugin */, 0UL};
