// dbc_writer.hpp: renders the message table (can/proto/hc_can_table.h) as a DBC file that
// follows the Vector DBC grammar: VERSION, NS_, BS_, BU_, BO_/SG_, CM_, BA_DEF_, BA_DEF_DEF_,
// BA_, VAL_, in that order. Numbers are printed exactly from the table's ratios.
#pragma once

#include <string>

#include "hc_can_table.h"

namespace hc::can {

// Physical value of a raw count of signal s, in double (exact for our ratios to ~1e-15).
double phys_of(const hc_can_signal &s, long long raw);
// Shortest decimal that reads back as the same double ("%.15g" then "%.17g" if needed).
std::string num(double v);
// The DBC text, with a generated-file banner (tool, protocol version, source, content hash).
std::string dbc_text();

}  // namespace hc::can
