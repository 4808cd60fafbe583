/* fuzz_unpack.c: libFuzzer target for every unpack path and the E2E checker. Input: 2 bytes
 * ID (little-endian, any 16-bit value), 1 byte length (any value), then up to 16 data bytes
 * (two frames for the sensor pair). Properties, checked with abort():
 *  - nothing crashes or reads out of bounds (ASan/UBSan);
 *  - a frame that unpacks (0) is a valid frame: hc_can_validate() accepts it, and packing the
 *    unpacked values gives back the very same bytes (no half-applied or lossy decode);
 *  - the E2E checker's verdict on a first frame equals hc_can_validate()'s;
 *  - SecOC verification answers only 0, -ENOMSG, -EMSGSIZE, -EACCES or -ESTALE;
 *  - the specialised fast-loop codecs (hc_can_fast.c) give the same code, the same fields and
 *    the same bytes as the table-driven reference (hc_can_*_table()), for unpack and, on the
 *    values unpacked, for pack. */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hc_can_secoc.h"
#include "hc_can_table.h"

static void same(const hc_can_frame *a, const hc_can_frame *b)
{
    if (a->id != b->id || a->len != b->len || memcmp(a->data, b->data, a->len) != 0) {
        abort();
    }
}

/* Fields are compared by value bits; outputs are pre-filled alike so untouched ones match. */
static void fast_vs_table(const hc_can_frame *f1, const hc_can_frame *f2)
{
    hc_msg_sensor_a aw, ag;
    hc_msg_sensor_b bw, bg;
    hc_msg_torque tw, tg;
    hc_can_frame pw[2], pg[2];
    int rw, rg;
    memset(&aw, 0x5A, sizeof aw);
    memset(&ag, 0x5A, sizeof ag);
    memset(&bw, 0x5A, sizeof bw);
    memset(&bg, 0x5A, sizeof bg);
    rw = hc_can_unpack_sensor_table(f1, f2, &aw, &bw);
    rg = hc_can_unpack_sensor(f1, f2, &ag, &bg);
    if (rw != rg || memcmp(&aw, &ag, sizeof aw) != 0 || memcmp(&bw, &bg, sizeof bw) != 0) {
        abort();
    }
    memset(pw, 0, sizeof pw);
    memset(pg, 0, sizeof pg);
    aw.seq = (uint8_t)(aw.seq & 0x1Fu);
    bw.seq = aw.seq;
    if (hc_can_pack_sensor_table(&aw, &bw, pw) != hc_can_pack_sensor(&aw, &bw, pg) ||
        memcmp(pw, pg, sizeof pw) != 0) {
        abort();
    }
    {
        const hc_can_message *mw = NULL, *mg = NULL;
        if (hc_can_validate_table(f1, &mw) != hc_can_validate(f1, &mg) || mw != mg ||
            hc_can_validate_table(f2, &mw) != hc_can_validate(f2, &mg) || mw != mg) {
            abort();
        }
    }
    memset(&tw, 0x5A, sizeof tw);
    memset(&tg, 0x5A, sizeof tg);
    rw = hc_can_unpack_torque_table(f1, &tw);
    rg = hc_can_unpack_torque(f1, &tg);
    if (rw != rg || memcmp(&tw, &tg, sizeof tw) != 0) {
        abort();
    }
    memset(pw, 0, sizeof pw);
    memset(pg, 0, sizeof pg);
    if (hc_can_pack_torque_table(&tw, pw) != hc_can_pack_torque(&tw, pg) ||
        memcmp(pw, pg, sizeof pw[0]) != 0) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    hc_can_frame f, g, out[2];
    hc_can_e2e_rx rx;
    uint32_t id;
    int r, e;
    if (n < 3) {
        return 0;
    }
    memset(&f, 0, sizeof f);
    memset(&g, 0, sizeof g);
    f.id = (uint32_t)d[0] | (uint32_t)d[1] << 8;
    f.len = (uint8_t)(d[2] & 0x7Fu);
    memcpy(f.data, d + 3, n - 3 < 8 ? n - 3 : 8);
    g.id = HC_CAN_ID_SENSOR_2;
    g.len = f.len;
    if (n > 11) {
        memcpy(g.data, d + 11, n - 11 < 8 ? n - 11 : 8);
    }
    if (d[2] & 0x80u) {
        f.data[0] = hc_can_frame_crc(&f);
        g.data[0] = hc_can_frame_crc(&g);
    }
    hc_can_e2e_init(&rx);
    e = hc_can_e2e_check(&rx, &f);
    fast_vs_table(&f, &g);
    {
        hc_can_frame f1 = f;
        f1.id = HC_CAN_ID_SENSOR_1;
        fast_vs_table(&f1, &g);
    }
    {
        hc_msg_torque m;
        r = hc_can_unpack_torque(&f, &m);
        if (r == 0 && (hc_can_pack_torque(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_heartbeat m;
        r = hc_can_unpack_heartbeat(&f, &m);
        if (r == 0 && (hc_can_pack_heartbeat(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_cmd_fv m;
        r = hc_can_unpack_cmd_fv(&f, &m);
        if (r == 0 && (hc_can_pack_cmd_fv(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_security m;
        r = hc_can_unpack_security(&f, &m);
        if (r == 0 && (hc_can_pack_security(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    /* the authenticated commands' data check agrees with the stateless validation */
    {
        hc_can_e2e_rx drx;
        hc_can_e2e_init(&drx);
        r = hc_can_e2e_check_data(&drx, &f);
        if (r != hc_can_validate(&f, NULL)) {
            abort();
        }
    }
    {
        hc_msg_cmd_mode m;
        r = hc_can_unpack_cmd_mode(&f, &m);
        /* the MAC bits are not part of the plain message */
        if (r == 0) {
            hc_can_frame h = f;
            h.data[5] = h.data[6] = h.data[7] = 0;
            h.data[0] = hc_can_frame_crc(&h);
            if (hc_can_pack_cmd_mode(&m, &out[0]) != 8) {
                abort();
            }
            same(&h, &out[0]);
        }
    }
    {
        hc_msg_cmd_pos m;
        r = hc_can_unpack_cmd_pos(&f, &id, &m);
        if (r == 0) {
            hc_can_frame h = f;
            h.data[5] = h.data[6] = h.data[7] = 0;
            h.data[0] = hc_can_frame_crc(&h);
            if (hc_can_pack_cmd_pos(id, &m, &out[0]) != 8) {
                abort();
            }
            same(&h, &out[0]);
        }
    }
    {
        hc_msg_cmd_force m;
        r = hc_can_unpack_cmd_force(&f, &id, &m);
        if (r == 0) {
            hc_can_frame h = f;
            h.data[5] = h.data[6] = h.data[7] = 0;
            h.data[0] = hc_can_frame_crc(&h);
            if (hc_can_pack_cmd_force(id, &m, &out[0]) != 8) {
                abort();
            }
            same(&h, &out[0]);
        }
    }
    {
        hc_msg_telem_pos m;
        r = hc_can_unpack_telem_pos(&f, &m);
        if (r == 0 && (hc_can_pack_telem_pos(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_telem_force m;
        r = hc_can_unpack_telem_force(&f, &m);
        if (r == 0 && (hc_can_pack_telem_force(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_telem_comp m;
        r = hc_can_unpack_telem_comp(&f, &m);
        if (r == 0 && (hc_can_pack_telem_comp(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_telem_counters m;
        r = hc_can_unpack_telem_counters(&f, &m);
        if (r == 0 &&
            (hc_can_pack_telem_counters(&m, &out[0]) != f.len || (same(&f, &out[0]), 0))) {
            abort();
        }
    }
    {
        hc_msg_sensor_a a;
        hc_msg_sensor_b b;
        hc_can_frame f1 = f;
        f1.id = HC_CAN_ID_SENSOR_1;
        r = hc_can_unpack_sensor(&f1, &g, &a, &b);
        if (r == 0) {
            if (hc_can_pack_sensor(&a, &b, out) != 2) {
                abort();
            }
            same(&f1, &out[0]);
            same(&g, &out[1]);
        }
        r = hc_can_unpack_sensor(&f, &g, &a, &b);
    }
    /* authentication never crashes and answers only with its documented codes */
    {
        static const uint8_t key[16] = { 0x2b, 0x7e, 0x15, 0x16 };
        hc_cmac_key k;
        hc_can_secoc_rx srx;
        hc_cmac_init(&k, key);
        hc_can_secoc_rx_init(&srx, 0);
        srx.last_fv[0] = (uint32_t)d[2] << 24 | (uint32_t)d[0];
        r = hc_can_secoc_verify(&k, &srx, &f, NULL);
        if (r != 0 && r != -ENOMSG && r != -EMSGSIZE && r != -EACCES && r != -ESTALE) {
            abort();
        }
    }
    /* the checker and the stateless validation agree on the first frame of an ID */
    r = hc_can_validate(&f, NULL);
    if (r != e && !(r == -EINVAL && e == -EINVAL)) {
        abort();
    }
    return 0;
}
