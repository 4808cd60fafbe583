/* lcm_csv.h: LCM log -> CSV for the telemetry channels (the core of the lcm2csv tool).
 *
 * One CSV per channel. Columns: log_utime (the time the event was logged, microseconds since
 * the Unix epoch), then every field of the channel's type in declaration order, arrays as
 * name_0, name_1, ...; doubles printed with %.17g (they read back to the same bits, so the CSV
 * and the log agree exactly), integers in decimal, booleans 0/1. Example, HC_TRUTH:
 *
 *   log_utime,utime,seq,step,t_s,q_rad_0,q_rad_1,...
 *   1700000000001000,1700000000000990,0,0,0,1.0471975511965976,-2.0943951023931953,...
 *
 * Events on channels without a known type are counted and named on err, never guessed at.
 * An event that does not decode as its channel's type (another type, truncated) is an error
 * naming the log file, the event number and the channel; so are bytes that are not LCM events
 * (not an LCM log, a corrupted sync word), a corrupt event header and a last event cut short
 * (a truncated log), each with its byte offset. Conversion goes on where it can, and the call
 * returns the number of such errors so the tool exits non-zero. The log must be a regular
 * file (hc_input.h).
 */
#ifndef HC_LCM_CSV_H
#define HC_LCM_CSV_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Converts log_path. With channel non-NULL only that channel is written, to out. With channel
 * NULL every known channel present in the log is written to outdir/<CHANNEL>.csv (outdir must
 * exist). Messages go to err. Returns the number of decode errors (>= 0), or -errno when the log
 * or an output file cannot be opened (-EINVAL: unknown channel or bad arguments). */
int hc_lcm_csv_convert(const char *log_path, const char *channel, FILE *out, const char *outdir,
                       FILE *err);

/* Per-channel receive statistics of a log, one line per channel (all channels, known or not):
 *
 *   channel          events  missing  restarts  rate_hz
 *   HC_TRUTH           3000        0         0   1000.0
 *
 * missing counts the sequence numbers absent before the first event (every publisher's seq
 * starts at 0) and between consecutive events: messages the publisher counted but the logger
 * never got; restarts counts seq going backwards (another
 * publisher, or a restart). rate_hz is (events - 1) / (last - first log time). Only channels
 * of a known type have a seq (others show "-"). Returns the total missing (>= 0) or -errno
 * (-EBADMSG: the log is not whole: bytes that are not events, a corrupt header, a cut-short
 * last event; the lines printed cover what was read). */
long long hc_lcm_csv_stats(const char *log_path, FILE *out, FILE *err);

/* Writes the CSV header line of a channel's type; -EINVAL for an unknown channel. */
int hc_lcm_csv_header(const char *channel, FILE *out);

#ifdef __cplusplus
}
#endif

#endif
