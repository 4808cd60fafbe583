// canbudget: bus budget of the message table on classic CAN with 11-bit IDs.
// Usage: canbudget [--rate HZ] [--bitrate BIT_S] [--target PERCENT]
//
// Worst-case length of a standard data frame with n data bytes (Davis, Burns, Bril, Lukkien,
// "Controller Area Network (CAN) schedulability analysis: Refuted, revisited and revised",
// Real-Time Systems 35, 2007, eq 1 with g = 34):
//     bits(n) = 8 n + 47 + floor((34 + 8 n - 1) / 4)
// 34 + 8 n bits (SOF .. CRC) are subject to stuffing, at worst one stuff bit per 4 after the
// first; 47 = 34 + CRC delimiter, ACK slot and delimiter, EOF (7) and intermission (3).
// n = 8 gives 135 bits, n = 0 gives 55.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>

#include "hc_can_table.h"

static unsigned frame_bits(unsigned n)
{
    return 8u * n + 47u + (34u + 8u * n - 1u) / 4u;
}

static double parse_pos(const char *flag, const char *v)
{
    char *end = nullptr;
    double d = std::strtod(v, &end);
    if (!end || *end || !(d > 0) || !std::isfinite(d)) {
        throw std::runtime_error(std::string(flag) + ": expected a positive number, got '" + v +
                                 "'");
    }
    return d;
}

int main(int argc, char **argv)
{
    try {
        double rate = 1000, bitrate = 1e6, target = 40;
        for (int i = 1; i < argc; ++i) {
            std::string a = argv[i];
            if ((a == "--rate" || a == "--bitrate" || a == "--target") && i + 1 < argc) {
                double v = parse_pos(argv[i], argv[i + 1]);
                ++i;
                (a == "--rate" ? rate : a == "--bitrate" ? bitrate : target) = v;
            } else if (a == "-h" || a == "--help") {
                std::cout << "usage: canbudget [--rate HZ] [--bitrate BIT_S] [--target PERCENT]\n";
                return 0;
            } else {
                throw std::runtime_error("unknown argument '" + a + "'");
            }
        }
        std::printf("Classic CAN, 11-bit IDs, %.0f bit/s, control loop %.0f Hz.\n", bitrate, rate);
        std::printf("Worst-case bits per frame = 8n + 47 + floor((34 + 8n - 1)/4), with bit "
                    "stuffing and the 3-bit intermission.\n\n");
        std::printf("| ID    | message          | DLC | bits | rate (Hz) | bit/s   | load %%  |\n");
        std::printf("|-------|------------------|-----|------|-----------|---------|--------|\n");
        unsigned cycle_bits = 0;
        double slow_bps = 0, total_bps = 0;
        for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
            const hc_can_message &m = *hc_can_message_at(i);
            unsigned b = frame_bits(m.dlc);
            double hz = m.period_ms == 0 ? 0 : m.period_ms == 1 ? rate : 1000.0 / m.period_ms;
            double bps = b * hz;
            if (m.period_ms == 1) {
                cycle_bits += b;
            } else {
                slow_bps += bps;
            }
            total_bps += bps;
            if (m.period_ms == 0) {
                std::printf("| 0x%03X | %-16s | %3u | %4u | event     |       - |      - |\n",
                            unsigned(m.id), m.name, unsigned(m.dlc), b);
            } else {
                std::printf("| 0x%03X | %-16s | %3u | %4u | %9.0f | %7.0f | %6.3f |\n",
                            unsigned(m.id), m.name, unsigned(m.dlc), b, hz, bps,
                            100.0 * bps / bitrate);
            }
        }
        double cycle_load = 100.0 * cycle_bits * rate / bitrate;
        std::printf("\nControl cycle (every step: the frames with a 1-step period): %u bits = "
                    "%.1f us of bus time per step = %.2f %% of the bus at %.0f Hz (target <= "
                    "%.0f %%: %s).\n",
                    cycle_bits, 1e6 * cycle_bits / bitrate, cycle_load, rate, target,
                    cycle_load <= target ? "met" : "NOT MET");
        std::printf("Fixed-rate traffic (heartbeat, telemetry): %.0f bit/s = %.2f %%.\n", slow_bps,
                    100.0 * slow_bps / bitrate);
        std::printf("Total cyclic load at %.0f Hz: %.2f %% (operator commands are sporadic, "
                    "not counted).\n",
                    rate, 100.0 * total_bps / bitrate);
        std::printf("Maximum loop rate: %.0f Hz with the control cycle alone at 100 %% of the bus; "
                    "%.0f Hz leaving room for the fixed-rate traffic; %.0f Hz at the %.0f %% "
                    "target.\n",
                    std::floor(bitrate / cycle_bits), std::floor((bitrate - slow_bps) / cycle_bits),
                    std::floor(target / 100.0 * bitrate / cycle_bits), target);
        return cycle_load <= target ? 0 : 2;
    } catch (const std::exception &e) {
        std::cerr << "canbudget: " << e.what() << "\n";
        return 1;
    }
}
