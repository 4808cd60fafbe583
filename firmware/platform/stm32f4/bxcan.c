/* bxcan.c: see bxcan.h. Register and bit names as in RM0090 chapter 32. */
#include "bxcan.h"

#include <errno.h>
#include <stddef.h>

/* Single core: the ISR and the main loop see memory in program order; only the compiler must
 * not move the slot write past the index write. */
#define HC_COMPILER_BARRIER() __asm__ volatile("" ::: "memory")

int hc_bxcan_bit_timing(uint32_t pclk_hz, uint32_t bitrate, uint32_t *btr)
{
    if (btr == NULL || bitrate == 0u || pclk_hz == 0u) {
        return -EINVAL;
    }
    /* Every exact split: tq = 1 + ts1 + ts2 quanta per bit, ts1 in 1..16, ts2 in 2..8 (ts2 >
     * SJW = 1). Keep the sample point (1 + ts1) / tq nearest 87.5 %, then the most quanta. */
    uint32_t best_err = UINT32_MAX, best = 0u;
    for (uint32_t tq = 8u; tq <= 25u; ++tq) {
        if (pclk_hz % (bitrate * tq) != 0u) {
            continue;
        }
        const uint32_t brp = pclk_hz / (bitrate * tq);
        if (brp < 1u || brp > 1024u) {
            continue;
        }
        for (uint32_t ts2 = 2u; ts2 <= 8u; ++ts2) {
            const uint32_t ts1 = tq - 1u - ts2;
            if (ts1 < 1u || ts1 > 16u) {
                continue;
            }
            /* |sample point - 87.5 %| in units of 1/(8 tq) of a bit, scaled to a common base */
            const int32_t num = (int32_t)(8u * (1u + ts1)) - (int32_t)(7u * tq);
            const uint32_t err = (uint32_t)(num < 0 ? -num : num) * (10000u / tq);
            if (err <= best_err) {
                best_err = err;
                best = ((brp - 1u) << CAN_BTR_BRP_Pos) | ((ts1 - 1u) << CAN_BTR_TS1_Pos) |
                       ((ts2 - 1u) << CAN_BTR_TS2_Pos) | (0u << CAN_BTR_SJW_Pos);
            }
        }
    }
    if (best_err == UINT32_MAX) {
        return -EINVAL;
    }
    *btr = best;
    return 0;
}

static int wait_msr(const hc_bxcan_config *cfg, CAN_TypeDef *can, uint32_t mask, uint32_t want)
{
    if (!cfg->wait_ready) {
        return 0;
    }
    for (uint32_t i = 0; i < cfg->ready_timeout; ++i) {
        if ((can->MSR & mask) == want) {
            return 0;
        }
    }
    return -ETIMEDOUT;
}

/* 16-bit filter image of a standard data-frame ID: STID[10:0] RTR IDE EXID[17:15]. */
static uint32_t filter16(uint16_t id)
{
    return ((uint32_t)id & 0x7FFu) << 5;
}

int hc_bxcan_init(hc_bxcan *d, CAN_TypeDef *can, const hc_bxcan_config *cfg)
{
    uint32_t btr;
    if (d == NULL || can == NULL || cfg == NULL || cfg->accept_ids == NULL ||
        cfg->n_accept_ids == 0u || cfg->n_accept_ids > 14u * 4u) {
        return -EINVAL;
    }
    for (unsigned i = 0; i < cfg->n_accept_ids; ++i) {
        if (cfg->accept_ids[i] > 0x7FFu) {
            return -EINVAL;
        }
    }
    int rc = hc_bxcan_bit_timing(cfg->pclk_hz, cfg->bitrate, &btr);
    if (rc < 0) {
        return rc;
    }
    d->can = can;
    d->rx.head = d->rx.tail = 0u;
    d->rx_frames = d->rx_ring_full = d->rx_fifo_overrun = 0u;
    d->bus_off_events = d->error_irqs = 0u;
    d->tx_frames = d->tx_busy = 0u;

    can->MCR = CAN_MCR_INRQ;                       /* leave sleep, request initialization */
    if ((rc = wait_msr(cfg, can, CAN_MSR_INAK | CAN_MSR_SLAK, CAN_MSR_INAK)) < 0) {
        return rc;
    }
    can->MCR = CAN_MCR_INRQ | CAN_MCR_ABOM | CAN_MCR_TXFP;
    can->BTR = btr | (cfg->loopback ? CAN_BTR_LBKM : 0u);

    /* Filters: banks 0.. of CAN1 (CAN2SB stays at its reset value 14). */
    const unsigned banks = (cfg->n_accept_ids + 3u) / 4u;
    can->FMR = (14u << CAN_FMR_CAN2SB_Pos) | CAN_FMR_FINIT;
    const uint32_t bank_mask = (1u << banks) - 1u;
    can->FA1R &= ~bank_mask;
    can->FM1R |= bank_mask;                        /* identifier list */
    can->FS1R &= ~bank_mask;                       /* 16-bit scale */
    can->FFA1R &= ~bank_mask;                      /* FIFO 0 */
    for (unsigned b = 0; b < banks; ++b) {
        uint32_t v[4];
        for (unsigned k = 0; k < 4u; ++k) {
            const unsigned i = 4u * b + k;         /* pad a short last bank with its last ID */
            v[k] = filter16(cfg->accept_ids[i < cfg->n_accept_ids ? i : cfg->n_accept_ids - 1u]);
        }
        can->sFilterRegister[b].FR1 = v[0] | (v[1] << 16);
        can->sFilterRegister[b].FR2 = v[2] | (v[3] << 16);
    }
    can->FA1R |= bank_mask;
    can->FMR = (14u << CAN_FMR_CAN2SB_Pos);        /* filters active */

    can->IER = CAN_IER_FMPIE0 | CAN_IER_FOVIE0 | CAN_IER_BOFIE | CAN_IER_ERRIE;
    can->MCR = CAN_MCR_ABOM | CAN_MCR_TXFP;        /* leave initialization */
    return wait_msr(cfg, can, CAN_MSR_INAK, 0u);
}

void hc_bxcan_rx0_isr(hc_bxcan *d)
{
    CAN_TypeDef *can = d->can;
    const uint32_t rf0r = can->RF0R;
    if (rf0r & CAN_RF0R_FOVR0) {
        ++d->rx_fifo_overrun;
        can->RF0R = CAN_RF0R_FOVR0 | CAN_RF0R_FULL0;   /* rc_w1: clear */
    }
    /* Frames pending now; later arrivals raise the interrupt again. */
    for (uint32_t n = rf0r & CAN_RF0R_FMP0_Msk; n > 0u; --n) {
        const CAN_FIFOMailBox_TypeDef *mb = &can->sFIFOMailBox[0];
        const uint32_t rir = mb->RIR, rdtr = mb->RDTR, rdlr = mb->RDLR, rdhr = mb->RDHR;
        can->RF0R = CAN_RF0R_RFOM0;                /* release the output mailbox */
        ++d->rx_frames;
        if (rir & (CAN_RIR_IDE | CAN_RIR_RTR)) {
            continue;                              /* filters admit neither; never deliver */
        }
        const uint32_t head = d->rx.head;
        if (head - d->rx.tail >= HC_BXCAN_RING_LEN) {
            ++d->rx_ring_full;
            continue;
        }
        hc_can_frame *f = &d->rx.buf[head & (HC_BXCAN_RING_LEN - 1u)];
        f->id = (rir >> CAN_RIR_STID_Pos) & 0x7FFu;
        const uint32_t len = rdtr & CAN_RDTR_DLC_Msk;
        f->len = (uint8_t)(len > 8u ? 8u : len);
        for (unsigned i = 0; i < 4u; ++i) {
            f->data[i] = (uint8_t)(rdlr >> (8u * i));
            f->data[4u + i] = (uint8_t)(rdhr >> (8u * i));
        }
        HC_COMPILER_BARRIER();
        d->rx.head = head + 1u;
    }
}

void hc_bxcan_sce_isr(hc_bxcan *d)
{
    CAN_TypeDef *can = d->can;
    ++d->error_irqs;
    if (can->ESR & CAN_ESR_BOFF) {
        ++d->bus_off_events;
    }
    can->MSR = (1u << 2);                          /* ERRI, rc_w1: acknowledge */
}

int hc_bxcan_recv(hc_bxcan *d, hc_can_frame *f)
{
    const uint32_t tail = d->rx.tail;
    if (d->rx.head == tail) {
        return 0;
    }
    HC_COMPILER_BARRIER();
    *f = d->rx.buf[tail & (HC_BXCAN_RING_LEN - 1u)];
    HC_COMPILER_BARRIER();
    d->rx.tail = tail + 1u;
    return 1;
}

int hc_bxcan_send(hc_bxcan *d, const hc_can_frame *f)
{
    if (f == NULL || f->id > 0x7FFu || f->len > 8u) {
        return -EINVAL;
    }
    CAN_TypeDef *can = d->can;
    if (can->ESR & CAN_ESR_BOFF) {
        return -ENETDOWN;
    }
    const uint32_t tsr = can->TSR;
    int mb;
    if (tsr & CAN_TSR_TME0) {
        mb = 0;
    } else if (tsr & CAN_TSR_TME1) {
        mb = 1;
    } else if (tsr & CAN_TSR_TME2) {
        mb = 2;
    } else {
        ++d->tx_busy;
        return -EAGAIN;
    }
    uint32_t lo = 0u, hi = 0u;
    for (unsigned i = 0; i < 4u; ++i) {
        lo |= (uint32_t)f->data[i] << (8u * i);
        hi |= (uint32_t)f->data[4u + i] << (8u * i);
    }
    CAN_TxMailBox_TypeDef *t = &can->sTxMailBox[mb];
    t->TDTR = f->len;
    t->TDLR = lo;
    t->TDHR = hi;
    t->TIR = (f->id << CAN_TIR_STID_Pos) | CAN_TIR_TXRQ;   /* last: requests transmission */
    ++d->tx_frames;
    return mb;
}

int hc_bxcan_bus_off(const hc_bxcan *d)
{
    return (d->can->ESR & CAN_ESR_BOFF) ? 1 : 0;
}

void hc_bxcan_error_counters(const hc_bxcan *d, uint8_t *tec, uint8_t *rec)
{
    const uint32_t esr = d->can->ESR;
    *tec = (uint8_t)(esr >> CAN_ESR_TEC_Pos);
    *rec = (uint8_t)(esr >> CAN_ESR_REC_Pos);
}
