// candecode: candump log (file or stdin) -> CSV of physical values per message, using the
// message table. Usage:
//     candecode -m MESSAGE [LOG|-]     CSV of one message on stdout
//     candecode -o DIR [LOG|-]         DIR/<MESSAGE>.csv for every message in the log
// Columns: t_s, iface, seq, every data signal as name_unit, e2e. e2e is the receive-side check
// of that frame in log order ("ok", "lost N" after a counter gap, or the error, e.g. "CRC
// mismatch"); frames that fail it keep their time and e2e but leave the values empty.
// The E2E check keeps one receive state per interface: a log of several buses checks each
// bus's counters on their own. Malformed lines (and CAN FD lines, named as such) are reported
// as FILE:LINE on stderr and skipped; the exit status is then 1. A LOG must be a regular file
// (can/linux/hc_input.h); usage errors exit 2; --help, --version (can/linux/hc_cli.h).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hc_can_e2e.h"
#include "hc_can_table.h"
#include "hc_candump.h"
#include "hc_cli.h"
#include "hc_input.h"

#include "dbc_writer.hpp"

namespace {

// Column name: signal name and unit, CSV- and identifier-safe: "rad/s" -> "rad_per_s",
// "N.m" -> "Nm", "m/s^2" -> "m_per_s2".
std::string column(const hc_can_signal &s)
{
    std::string c = s.name;
    if (*s.unit) {
        c += "_";
        for (const char *u = s.unit; *u; ++u) {
            if (*u == '/') {
                c += "_per_";
            } else if (*u != '^' && *u != '.') {
                c += *u;
            }
        }
    }
    return c;
}

std::string header(const hc_can_message &m)
{
    std::string h = "t_s,iface,seq";
    for (size_t j = 0; j < m.n_signals; ++j) {
        const hc_can_signal &s = m.signals[j];
        if (s.kind != HC_SIG_CRC && s.kind != HC_SIG_COUNTER) {
            h += "," + column(s);
        }
    }
    return h + ",e2e\n";
}

std::string row(const hc_can_message &m, const hc_candump_rec &r, int e2e)
{
    char t[40];
    std::snprintf(t, sizeof t, "%lld.%06lld", static_cast<long long>(r.t_ns / 1000000000),
                  static_cast<long long>((r.t_ns % 1000000000) / 1000));
    std::ostringstream o;
    o << t << "," << r.ifname << ",";
    if (e2e >= 0) {
        o << unsigned(r.frame.data[1] & 0x0F);
    }
    for (size_t j = 0; j < m.n_signals; ++j) {
        const hc_can_signal &s = m.signals[j];
        if (s.kind == HC_SIG_CRC || s.kind == HC_SIG_COUNTER) {
            continue;
        }
        o << ",";
        if (e2e >= 0) {
            o << hc::can::num(hc::can::phys_of(s, hc_can_signal_get_raw(&s, r.frame.data)));
        }
    }
    o << ",";
    if (e2e == 0) {
        o << "ok";
    } else if (e2e > 0) {
        o << "lost " << e2e;
    } else {
        o << hc_can_unpack_error_name(e2e);
    }
    o << "\n";
    return o.str();
}

const char usage_text[] = "usage: candecode -m MESSAGE [LOG|-]  |  candecode -o DIR [LOG|-]\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace

int main(int argc, char **argv)
{
    if (hc_cli_info(argc, argv, "candecode", usage_text)) {
        return 0;
    }
    try {
        std::string only, dir, in = "-";
        bool have_in = false;
        for (int i = 1; i < argc; ++i) {
            std::string a = argv[i];
            if (a == "-m" && i + 1 < argc) {
                only = argv[++i];
            } else if (a == "-o" && i + 1 < argc) {
                dir = argv[++i];
            } else if (!a.empty() && a[0] == '-' && a != "-") {
                throw UsageError("unknown option '" + a + "'");
            } else if (have_in) {
                throw UsageError("more than one LOG given");
            } else {
                in = a;
                have_in = true;
            }
        }
        if (only.empty() == dir.empty()) {
            throw UsageError("give exactly one of -m MESSAGE or -o DIR");
        }
        const hc_can_message *want = nullptr;
        if (!only.empty()) {
            for (size_t i = 0; i < HC_CAN_N_MESSAGES && !want; ++i) {
                if (only == hc_can_message_at(i)->name) {
                    want = hc_can_message_at(i);
                }
            }
            if (!want) {
                throw UsageError("no message named '" + only + "' in the table");
            }
        }
        FILE *fp = stdin;
        if (in != "-") {
            const int orc = hc_input_fopen(in.c_str(), &fp);
            if (orc < 0) {
                throw std::runtime_error(in + ": " + hc_input_strerror(orc));
            }
        }
        const std::string src = in == "-" ? "<stdin>" : in;
        hc_candump_reader rd;
        hc_candump_reader_init(&rd, fp);
        std::map<std::string, hc_can_e2e_rx> rx; // per interface: each bus has its own counters
        std::map<uint32_t, std::unique_ptr<std::ofstream>> files;
        unsigned long bad = 0, skipped = 0, foreign = 0, frames = 0;
        if (want) {
            std::cout << header(*want);
        }
        for (;;) {
            hc_candump_rec r;
            int res = hc_candump_next(&rd, &r);
            if (res == 0) {
                break;
            }
            if (res == -EIO) {
                throw std::runtime_error(src + ":" + std::to_string(rd.line_no + 1) +
                                         ": read error");
            }
            if (res == -EINVAL || res == -EPROTONOSUPPORT) {
                std::cerr << "candecode: " << src << ":" << rd.line_no << ": "
                          << hc_candump_strerror(res) << ", skipped\n";
                ++bad;
                continue;
            }
            if (res == -ENOTSUP) {
                ++skipped; // extended, RTR or FD frame: not on our bus layout
                continue;
            }
            const hc_can_message *m = hc_can_find(r.frame.id, nullptr);
            if (!m) {
                ++foreign;
                continue;
            }
            ++frames;
            auto it = rx.find(r.ifname);
            if (it == rx.end()) {
                it = rx.emplace(r.ifname, hc_can_e2e_rx{}).first;
                hc_can_e2e_init(&it->second);
            }
            int e2e = hc_can_e2e_check(&it->second, &r.frame);
            if (want) {
                if (m == want) {
                    std::cout << row(*m, r, e2e);
                }
                continue;
            }
            auto &f = files[m->id];
            if (!f) {
                const std::string path = dir + "/" + m->name + ".csv";
                f = std::make_unique<std::ofstream>(path, std::ios::trunc);
                if (!*f) {
                    throw std::runtime_error(path + ": cannot open for writing");
                }
                *f << header(*m);
            }
            *f << row(*m, r, e2e);
        }
        if (fp != stdin) {
            std::fclose(fp);
        }
        for (auto &kv : files) {
            kv.second->flush();
            if (!*kv.second) {
                throw std::runtime_error(dir + ": write failed");
            }
        }
        unsigned long e2e_errors = 0;
        for (const auto &kv : rx) {
            e2e_errors += hc_can_e2e_total_errors(&kv.second);
        }
        std::cerr << "candecode: " << src << ": " << rd.line_no << " lines, " << frames
                  << " frames of ours on " << rx.size() << " interface(s), " << foreign
                  << " other IDs, " << skipped << " extended/RTR/error frames, " << bad
                  << " bad lines, " << e2e_errors << " frames failing E2E\n";
        return bad ? 1 : 0;
    } catch (const UsageError &e) {
        return hc_cli_usage_error("candecode", usage_text, e.what());
    } catch (const std::exception &e) {
        std::cerr << "candecode: " << e.what() << "\n";
        return 1;
    }
}
