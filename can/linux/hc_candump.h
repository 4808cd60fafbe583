/* hc_candump.h: candump log files, the format can-utils' `candump -L` writes and `canplayer`
 * replays, one frame per line:
 *     (1700000000.123456) vcan0 123#11223344
 * i.e. "(" seconds "." 6-digit microseconds ") " interface " " ID "#" data, with a 3-hex-digit
 * standard ID (8 digits = extended) and 0..8 data bytes as 2 hex digits each, uppercase on
 * output, either case on input. Every HIL run keeps every frame on the bus with this logger.
 *
 * The reader accepts what can-utils' canplayer accepts: blanks (spaces, tabs) of any width
 * between the fields (candump pads interface names when it logs several), candump -x's
 * direction suffix " R" / " T", newer can-utils' "_<dlc>" after 8 data bytes (DLC 9..F), e.g.
 *     (1700000000.123456)  vcan0  123#1122334455667788_C R
 * CAN FD lines ("123##1...") are recognized and refused with their own code.
 *
 * Writer: each line is formatted whole and written with one write(2), so a killed process
 * leaves every completed line and no partial one. Reader/parser: used by candecode and the
 * telemetry bridge (can2lcm); reports bad lines with their line numbers.
 */
#ifndef HC_CANDUMP_H
#define HC_CANDUMP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hc_can_msgs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HC_CANDUMP_LINE_MAX 96u   /* longest line we write, with newline and NUL */

/* Format one line (with '\n') into buf. Returns its length (> 0) or -EINVAL (NULL, bad frame:
 * id > 0x7ff or len > 8, ifname empty/too long/with spaces, t_ns < 0) or -ENOSPC. */
int hc_candump_format(char *buf, size_t n, int64_t t_ns, const char *ifname,
                      const hc_can_frame *f);

typedef struct hc_candump_rec {
    int64_t t_ns;          /* time stamp, ns since the epoch (microsecond resolution) */
    char ifname[17];
    hc_can_frame frame;
} hc_candump_rec;

/* Parse one line (trailing '\n' / "\r\n" allowed; after the frame only blanks and " R"/" T").
 * Returns 0 with *rec filled, 1 for a blank line (nothing to decode), -EINVAL for a malformed
 * line, -ENOTSUP for a well-formed frame we do not carry (extended ID, RTR, error frame),
 * -EPROTONOSUPPORT for a CAN FD frame. *rec is written only on 0. A NUL byte is malformed. */
int hc_candump_parse(const char *line, size_t len, hc_candump_rec *rec);

/* Words for the negative returns of hc_candump_parse / hc_candump_next, for messages. */
const char *hc_candump_strerror(int rc);

/* Logger: caller-owned, one per file. */
typedef struct hc_candump_log {
    int fd;                /* -1 when closed */
    int own_fd;            /* 1 when we opened it */
    char ifname[17];
    uint64_t lines;
    uint64_t write_errors;
} hc_candump_log;

/* path "-" writes to stdout. The file is created or truncated. 0 or -errno. */
int hc_candump_open(hc_candump_log *lg, const char *path, const char *ifname);
/* Log one frame. 0 or -errno (the error is also counted). */
int hc_candump_write(hc_candump_log *lg, int64_t t_ns, const hc_can_frame *f);
int hc_candump_close(hc_candump_log *lg);

/* Reader over a FILE* (file or stdin), one record at a time. */
typedef struct hc_candump_reader {
    FILE *fp;
    unsigned long line_no; /* number of the line last returned (1-based) */
    char buf[256];
} hc_candump_reader;

void hc_candump_reader_init(hc_candump_reader *r, FILE *fp);
/* Next frame: 1 = *rec filled, 0 = end of file, -EINVAL / -ENOTSUP / -EPROTONOSUPPORT = line
 * r->line_no is bad (the caller reports it and may go on), -EIO = read error. Blank lines are
 * skipped. A line longer than the buffer is malformed (read to its end, never kept). */
int hc_candump_next(hc_candump_reader *r, hc_candump_rec *rec);

#ifdef __cplusplus
}
#endif

#endif
