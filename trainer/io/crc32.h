/*
 * crc32.h - CRC-32 (IEEE 802.3, zlib's crc32): the check of the tables file and
 * the scenario hash. One function, below both.
 */
#ifndef RLARM_CRC32_H
#define RLARM_CRC32_H

#include <stddef.h>
#include <stdint.h>

/* CRC-32 (reflected, polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), continued
 * from crc (start with 0). crc32_ieee(0, "123456789", 9) = 0xCBF43926. */
uint32_t crc32_ieee(uint32_t crc, const void *data, size_t n);

#endif /* RLARM_CRC32_H */
