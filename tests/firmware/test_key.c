/* test_key.c: the command key of test builds (fw-linux-testdesign, the glue tests): the example
 * key of RFC 4493 section 4, 2b7e1516 28aed2a6 abf71588 09cf4f3c, public on purpose. The real
 * images link the key generated from HC_KEY_FILE (firmware/port/gen-key.sh). */
#include "hc_secoc_key.h"

const uint8_t hc_secoc_key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                  0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
