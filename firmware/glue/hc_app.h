/* hc_app.h: the portable glue between the bus (can/proto messages) and the core (hc_ctrl).
 * It owns everything a platform would otherwise duplicate: E2E checking of every received frame,
 * pairing the two sensor frames of a step, operator commands and setpoints, the torque frame
 * that answers each step (echoing the sensor counter), the heartbeat and divided-rate telemetry.
 * C99, no allocation, no globals, no OS calls: the platform provides hc_port (firmware/port).
 *
 * Received frames (hc_app_rx), each first through hc_can_e2e_check (ID, length, CRC, ranges,
 * counter not repeated); a frame that fails is dropped and counted, never half-applied:
 *   SENSOR_1 + SENSOR_2 with the same counter -> one sample (hc_can_unpack_sensor); a frame
 *     whose partner never comes is replaced by the next one of its ID (the core sees the lost
 *     step as a counter gap: bridged up to max_missed_steps, then HC_FAULT_SENSOR_TIMEOUT)
 *   CMD_MODE  -> hc_ctrl_command;  CMD_X_D, CMD_Z_D, CMD_FX_D, CMD_FZ_D -> hc_ctrl_set_setpoint
 * Operator commands are authenticated (can/proto/hc_can_secoc.h: AES-128-CMAC truncated to 24
 * bits over ID, payload and a per-ID 32-bit freshness value): after the E2E data check (CRC,
 * length, reserved bits, ranges; hc_can_e2e_check_data, no counter rule since the counter is
 * the truncated FV) every command goes through hc_can_secoc_verify, and only an authentic,
 * fresh one reaches the core. Forged (-EACCES) and replayed or stale (-ESTALE) commands are
 * dropped and counted (cmds_forged, cmds_stale) and change nothing else. Cyclic sensor frames
 * keep CRC + counter only (firmware/glue/README.md says why).
 *
 * Sent: TORQUE once per step; HEARTBEAT every heartbeat_div steps (and from hc_app_idle when no
 * step ran for a heartbeat period), each followed by one CMD_FV (in turn the boot epoch, first,
 * the rejection counts and the last accepted FV of each command ID: how an operator
 * resynchronises; signed with the command key, hc_can_secoc_sign_report) and one
 * SECURITY (the verification budget: latched event, active lockouts, counts);
 * TELEM_POS/FORCE/COMP/COUNTERS every telem_div steps.
 */
#ifndef HC_APP_H
#define HC_APP_H

#include <stdint.h>

#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hc_boot_epoch.h"
#include "hc_can_secoc.h"
#include "hc_cmd_budget.h"
#include "hc_ctrl.h"
#include "hc_port.h"

typedef struct hc_app_config {
    hc_ctrl_config ctrl;
    uint16_t heartbeat_div;   /* steps per heartbeat; default 100 (10 Hz at 1 kHz) */
    uint16_t telem_div;       /* steps per telemetry burst; default 20 (50 Hz at 1 kHz) */
    const uint8_t *secoc_key; /* the 16-byte AES-128 command key, provisioned at build time
                                 (required: NULL fails hc_app_init; the default is NULL). Only
                                 its CMAC subkeys are kept; the platform owns the bytes. */
    uint32_t boot_epoch;      /* this boot's epoch (hc_boot_epoch.h), covered by every command
                                 MAC and reported in CMD_FV; the platform's store gives it, made
                                 durable before hc_app_init. 0 (default): a platform without a
                                 store (the unit tests). HC_BOOT_EPOCH_NONE: the store could not
                                 give one, and every command is refused (-ESTALE,
                                 cmds_no_epoch). */
    uint32_t secoc_fv_floor;  /* every command FV <= this is stale from the start; 0 (default)
                                 is the fresh-start rule: the first command of each ID may carry
                                 FV 1..16. See firmware/glue/README.md, "Resynchronisation". */
    uint16_t max_cmd_failures_per_ms; /* failed verifications (forged or stale, two AES blocks
                                 each) allowed per millisecond; further command frames in that
                                 millisecond are dropped unverified (-EBUSY, cmds_throttled), so
                                 a flood of forged commands costs a bounded CPU share. Default 2;
                                 0: no limit. Genuine commands never use up the budget. */
    hc_cmd_budget_config cmd_budget; /* failed verifications per command ID and overall before
                                 a doubling lockout (hc_cmd_budget.h; hc_cmd_budget_config_default) */
} hc_app_config;

typedef struct hc_app_counters {
    uint32_t rx_frames;       /* frames offered to hc_app_rx */
    uint32_t rx_dropped;      /* failed E2E/unpack, or an ID the controller does not take */
    uint32_t rx_unknown;      /* of those: IDs the controller does not take (-ENOMSG) */
    uint32_t samples;         /* complete sensor steps assembled */
    uint32_t cmds;            /* operator commands and setpoints accepted */
    uint32_t cmds_rejected;   /* refused by the core (mode or range) */
    uint32_t cmds_forged;     /* failed the MAC (-EACCES): wrong key, tampered, lost sync */
    uint32_t cmds_stale;      /* authentic but not fresh (-ESTALE): replayed or old FV */
    uint32_t cmds_throttled;  /* dropped unverified (-EBUSY): failure budget of the ms used */
    uint32_t cmds_locked;     /* dropped unverified (-EPERM): the ID or all IDs locked out */
    uint32_t cmds_no_epoch;   /* dropped unverified (-ESTALE): no trusted boot epoch */
    uint32_t cmd_fv_forged;   /* CMD_FV reports received: this controller sends them and does
                                 not receive its own, so each is another node's (forged or
                                 replayed); each latches the SECURITY event (-EACCES) */
    uint32_t tx_frames;
    uint32_t tx_drops;        /* port->can_send failed */
    uint32_t overruns;        /* reported by the platform */
    uint32_t late;            /* sensor samples that arrived after their step (platform) */
} hc_app_counters;

/* Index of each transmitted message in hc_app.tx_seq */
enum { HC_APP_TX_TORQUE, HC_APP_TX_HEARTBEAT, HC_APP_TX_POS, HC_APP_TX_FORCE, HC_APP_TX_COMP,
       HC_APP_TX_COUNTERS, HC_APP_TX_CMD_FV, HC_APP_TX_SECURITY, HC_APP_TX_N };

typedef struct hc_app {
    hc_port port;
    hc_ctrl ctrl;
    hc_can_e2e_rx e2e;
    hc_cmac_key cmac;          /* CMAC subkeys of the command key */
    hc_can_secoc_rx secoc;     /* last accepted FV per command ID */
    hc_cmd_budget budget;      /* failed verifications, lockouts, the SECURITY event */
    uint8_t fv_report;         /* cmd_index of the next CMD_FV frame (the epoch first) */
    uint16_t max_cmd_failures_per_ms;
    uint16_t cmd_failures;     /* failed verifications in the window starting at cmd_window_us */
    uint64_t cmd_window_us;
    uint16_t heartbeat_div, telem_div;
    hc_can_frame s1, s2;
    uint8_t have_s1, have_s2;
    uint8_t sample_ready;
    hc_ctrl_input sample;
    uint8_t tx_seq[HC_APP_TX_N];
    uint32_t since_heartbeat, since_telem;
    uint64_t t_start_us, t_last_heartbeat_us;
    uint16_t loop_time_us;
    hc_ctrl_output out;       /* of the last step */
    hc_app_counters count;
} hc_app;

/* Defaults for the given design (hc_ctrl_config_default), 100 and 20 step dividers. */
void hc_app_config_default(hc_app_config *cfg, const hc_design *design);

/* 0, or -EINVAL (bad config, design or port: every hook is required). */
int hc_app_init(hc_app *app, const hc_app_config *cfg, const hc_port *port);

/* One received frame. 1: a complete sensor sample is now ready (hc_app_sample_ready); 0: taken
 * (command, setpoint, or half a sample); < 0: dropped (the E2E/unpack errno, -ENOMSG for an ID
 * the controller does not receive, -EACCES for a command whose MAC fails, -ESTALE for an
 * authentic command that is not fresh, -EBUSY for a command dropped unverified because this
 * millisecond's budget of failed verifications is used up, -EPERM for a command dropped
 * unverified because its ID or all IDs are locked out (hc_cmd_budget.h), -EACCES for a CMD_FV
 * frame (another node's: counted in cmd_fv_forged, the SECURITY event latched), or the core's
 * refusal).
 * An authentic, fresh CLEAR_FAULT clears the latched SECURITY event (in any mode, also when
 * the core refuses the clear itself). */
int hc_app_rx(hc_app *app, const hc_can_frame *f);

int hc_app_sample_ready(const hc_app *app);

/* One control step: uses the ready sample (then consumed) or none (a missed step), sends the
 * torque frame echoing the sample's counter, and the heartbeat/telemetry when due. */
void hc_app_step(hc_app *app);

/* Call when no step has run for a while (lockstep waiting for the plant): sends a heartbeat if
 * the last one is at least HC_CAN_HEARTBEAT_PERIOD_MS old. */
void hc_app_idle(hc_app *app);

/* Platform events: a step deadline missed / a sample that came after its step. */
void hc_app_report_overrun(hc_app *app);
void hc_app_report_late(hc_app *app);

#endif
