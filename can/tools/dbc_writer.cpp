// dbc_writer.cpp: see dbc_writer.hpp.
#include "dbc_writer.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "hc_can_msgs.h"
#include "hc_can_table.h"

namespace hc::can {

double phys_of(const hc_can_signal &s, long long raw)
{
    return (static_cast<double>(raw) * s.scale_num + s.offset_num) / s.scale_den;
}

std::string num(double v)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    if (std::strtod(buf, nullptr) != v) {
        std::snprintf(buf, sizeof buf, "%.17g", v);
    }
    return buf;
}

static std::string receivers(unsigned mask)
{
    std::string r;
    for (unsigned b = 1; b < (1u << HC_CAN_N_NODES); b <<= 1) {
        if (mask & b) {
            if (!r.empty()) {
                r += ",";
            }
            r += hc_can_node_name(b);
        }
    }
    return r.empty() ? "Vector__XXX" : r;
}

static uint64_t fnv1a64(const std::string &s)
{
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) {
        h = (h ^ c) * 1099511628211ull;
    }
    return h;
}

// head: NS_ .. BO_/SG_; tail: CM_ .. VAL_ (the banner CM_ goes between them, first of CM_).
static void body(std::string &head, std::string &tail)
{
    std::ostringstream o;
    o << "NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\n";
    o << "BS_:\n\n";
    o << "BU_:";
    for (unsigned b = 1; b < (1u << HC_CAN_N_NODES); b <<= 1) {
        o << " " << hc_can_node_name(b);
    }
    o << "\n\n";
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_message &m = *hc_can_message_at(i);
        o << "BO_ " << m.id << " " << m.name << ": " << unsigned(m.dlc) << " "
          << hc_can_node_name(m.sender) << "\n";
        for (size_t j = 0; j < m.n_signals; ++j) {
            const hc_can_signal &s = m.signals[j];
            o << " SG_ " << s.name << " : " << unsigned(s.start_bit) << "|"
              << unsigned(s.bit_len) << "@1" << (s.is_signed ? "-" : "+") << " ("
              << num(static_cast<double>(s.scale_num) / s.scale_den) << ","
              << num(static_cast<double>(s.offset_num) / s.scale_den) << ") ["
              << num(phys_of(s, s.raw_min)) << "|" << num(phys_of(s, s.raw_max)) << "] \""
              << s.unit << "\" " << receivers(m.receivers) << "\n";
        }
        o << "\n";
    }
    head = o.str();
    o.str("");
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_message &m = *hc_can_message_at(i);
        o << "CM_ BO_ " << m.id << " \"" << m.comment << "\";\n";
        for (size_t j = 0; j < m.n_signals; ++j) {
            o << "CM_ SG_ " << m.id << " " << m.signals[j].name << " \"" << m.signals[j].comment
              << "\";\n";
        }
    }
    o << "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n";
    o << "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n";
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_message &m = *hc_can_message_at(i);
        if (m.period_ms) {
            o << "BA_ \"GenMsgCycleTime\" BO_ " << m.id << " " << m.period_ms << ";\n";
        }
    }
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_message &m = *hc_can_message_at(i);
        for (size_t j = 0; j < m.n_signals; ++j) {
            const hc_can_signal &s = m.signals[j];
            if (!s.values) {
                continue;
            }
            o << "VAL_ " << m.id << " " << s.name;
            for (size_t k = 0; k < s.n_values; ++k) {
                o << " " << s.values[k].raw << " \"" << s.values[k].name << "\"";
            }
            o << " ;\n";
        }
    }
    tail = o.str();
}

std::string dbc_text()
{
    std::string head, tail;
    body(head, tail);
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016" PRIx64, fnv1a64(head + tail));
    std::ostringstream o;
    o << "VERSION \"hinfcontact protocol " << HC_PROTOCOL_VERSION << "\"\n\n" << head;
    // DBC has no comment syntax but CM_; the banner is the network comment, first of CM_.
    o << "CM_ \"GENERATED FILE, do not edit. Tool: candbc (hinfcontact can/tools), protocol "
         "version "
      << HC_PROTOCOL_VERSION
      << ". Source: can/proto/hc_can_table.c. Content hash (FNV-1a 64 of the NS_ to BO_ and "
         "CM_ BO_ to VAL_ text): "
      << hash << "\";\n";
    o << tail;
    return o.str();
}

}  // namespace hc::can
