// canbudget: bus budget of the message table on classic CAN with 11-bit IDs.
// Usage: canbudget [--rate HZ] [--bitrate BIT_S] [--target PERCENT]
// Ranges (usage errors, exit 2, outside them): --rate 1..100000 Hz (a control loop), --bitrate
// 10000..1000000 bit/s (classic CAN, ISO 11898-1: 1 Mbit/s at most), --target (0, 100] %.
// Exit 0 when the control cycle meets the target, 1 when it does not.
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
#include "hc_cli.h"

static unsigned frame_bits(unsigned n)
{
    return 8u * n + 47u + (34u + 8u * n - 1u) / 4u;
}

static const char usage_text[] =
    "usage: canbudget [--rate HZ] [--bitrate BIT_S] [--target PERCENT]\n"
    "  --rate 1..100000 Hz, --bitrate 10000..1000000 bit/s (classic CAN), --target (0, 100] %\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A number in [lo, hi] (lo excluded when lo_open), or a usage error naming the flag and range.
static double parse_in(const char *flag, const char *v, double lo, double hi, bool lo_open,
                       const char *what)
{
    char *end = nullptr;
    double d = std::strtod(v, &end);
    if (end == v || *end || !std::isfinite(d) || d < lo || d > hi || (lo_open && d == lo)) {
        char b[64];
        std::snprintf(b, sizeof b, "%s%g, %g]", lo_open ? "(" : "[", lo, hi);
        throw UsageError(std::string(flag) + ": expected " + what + " in " + b + ", got '" + v + "'");
    }
    return d;
}

int main(int argc, char **argv)
{
    if (hc_cli_info(argc, argv, "canbudget", usage_text)) {
        return 0;
    }
    try {
        double rate = 1000, bitrate = 1e6, target = 40;
        for (int i = 1; i < argc; ++i) {
            std::string a = argv[i];
            if (a == "--rate" && i + 1 < argc) {
                rate = parse_in(argv[i], argv[i + 1], 1, 1e5, false, "a loop rate [Hz]");
            } else if (a == "--bitrate" && i + 1 < argc) {
                bitrate = parse_in(argv[i], argv[i + 1], 1e4, 1e6, false,
                                   "a classic CAN bitrate [bit/s]");
            } else if (a == "--target" && i + 1 < argc) {
                target = parse_in(argv[i], argv[i + 1], 0, 100, true, "a bus load [%]");
            } else {
                throw UsageError("unknown or incomplete argument '" + a + "'");
            }
            ++i;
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
        return cycle_load <= target ? 0 : 1;
    } catch (const UsageError &e) {
        return hc_cli_usage_error("canbudget", usage_text, e.what());
    } catch (const std::exception &e) {
        std::cerr << "canbudget: " << e.what() << "\n";
        return 1;
    }
}
