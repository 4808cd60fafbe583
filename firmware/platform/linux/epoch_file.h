/* epoch_file.h: fw-linux's store of the boot epoch (firmware/glue/hc_boot_epoch.h): one file
 * holding the two 12-byte slots (24 bytes; a missing or empty file is two blank slots, any other
 * size two corrupt ones). At start: lock the folder (flock, so two controllers starting at once
 * get different epochs), read, decide (hc_boot_epoch_start), write the whole file to PATH.tmp.PID,
 * fsync it, rename it over PATH, fsync the folder. A crash or power loss at any point leaves
 * either the old file or the new one, never a mix: the old epoch is read again and the same new
 * epoch is written again at the next start.
 */
#ifndef EPOCH_FILE_H
#define EPOCH_FILE_H

#include <stddef.h>
#include <stdint.h>

/* The epoch of this boot, made durable. Returns 0 (*epoch set; *status gets the
 * hc_boot_epoch_status), -EBADMSG / -ERANGE (the store refuses: *epoch = HC_BOOT_EPOCH_NONE,
 * nothing written), or -errno of the file system (*epoch = HC_BOOT_EPOCH_NONE). why (n bytes)
 * gets a one-line explanation naming the path. The folder is created (0700) when missing. */
int epoch_file_start(const char *path, uint32_t *epoch, int *status, char *why, size_t n);

/* The default path: $HC_STATE_DIR/boot_epoch, else $HOME/.local/state/hinfcontact/boot_epoch.
 * Returns 0, or -ENOENT when neither variable is set. */
int epoch_file_default_path(char *out, size_t n);

#endif
