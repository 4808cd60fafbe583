/* hc_secoc_key.h: the command key a platform image links in (AES-128, 16 bytes) and hands to
 * hc_app_config.secoc_key. The definition is generated at build time from the key file
 * (firmware/port/gen-key.sh: HC_KEY_FILE, default build/keys/hc_cmac.key, 16 random bytes made
 * by make when missing); tests link tests/firmware/test_key.c instead (RFC 4493's example key).
 * The bytes are never printed, logged or sent; only hc_cmac_init reads them. */
#ifndef HC_SECOC_KEY_H
#define HC_SECOC_KEY_H

#include <stdint.h>

extern const uint8_t hc_secoc_key[16];

#endif
