/* hc_input.h: how every host tool opens an input file (the rule: can/linux/README.md).
 *
 * An input is opened once, must be a regular file (a FIFO, a device such as /dev/zero, a folder
 * is refused before a byte is read: they block or never end), and is read whole only up to a
 * stated bound. The file is opened first and checked on the open descriptor (fstat), so what was
 * checked is what is read. Opening never blocks: O_NONBLOCK on open, cleared once the file is
 * known to be regular.
 *
 * Errors are -errno, with two of their own meanings here:
 *   -ESPIPE  not a regular file (FIFO, socket, device, folder)
 *   -EFBIG   larger than max_bytes
 * hc_input_strerror() words them for messages ("not a regular file", "larger than the bound").
 */
#ifndef HC_INPUT_H
#define HC_INPUT_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Opens path for reading as a stream ("rb"); *fp is set on success. 0 or -errno. */
int hc_input_fopen(const char *path, FILE **fp);

/* Reads the whole of path, which must hold at most max_bytes. *text is malloc'd, NUL-terminated
 * (the caller frees it), *len its length without the NUL. 0 or -errno; on error *text is NULL. */
int hc_input_read(const char *path, size_t max_bytes, char **text, size_t *len);

/* Message for a return value of the two functions above. */
const char *hc_input_strerror(int rc);

#ifdef __cplusplus
}
#endif

#endif
