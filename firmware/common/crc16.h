/*
 * CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection, no final
 * XOR. Check value: crc16_ccitt("123456789") == 0x29B1. Used by the radio protocol and
 * the kicker link.
 */
#ifndef SKUBA_FW_CRC16_H
#define SKUBA_FW_CRC16_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CRC16_INIT ((uint16_t)0xFFFFu)

/* Folds one byte into a running CRC (start from CRC16_INIT). */
uint16_t crc16_update(uint16_t crc, uint8_t byte);
/* CRC of a whole buffer. */
uint16_t crc16_ccitt(const uint8_t *data, size_t len);

#ifdef __cplusplus
}
#endif

#endif
