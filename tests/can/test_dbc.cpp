// test_dbc.cpp: the generated DBC (build/can/hinfcontact.dbc) parsed here with a strict,
// independent reader of the DBC grammar, then compared with the message table signal by
// signal, and used to decode hand-computed golden frames.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hc_can_msgs.h"
#include "hc_can_table.h"

#ifndef HC_DBC_PATH
#error "HC_DBC_PATH must name the generated DBC"
#endif

namespace {

struct Sig {
    std::string name;
    int start = 0, len = 0;
    bool is_signed = false;
    double scale = 0, offset = 0, min = 0, max = 0;
    std::string unit;
    std::set<std::string> receivers;
    std::string comment;
    std::map<long long, std::string> values;
};
struct Msg {
    unsigned id = 0;
    std::string name, sender, comment;
    int dlc = 0;
    int cycle_ms = 0;
    std::vector<Sig> sigs;
    Sig *find(const std::string &n)
    {
        for (auto &s : sigs) {
            if (s.name == n) {
                return &s;
            }
        }
        return nullptr;
    }
};
struct Dbc {
    std::string version;
    std::vector<std::string> nodes;
    std::map<unsigned, Msg> msgs;
    std::string network_comment;
};

std::set<std::string> split_commas(const std::string &s)
{
    std::set<std::string> out;
    std::stringstream ss(s);
    std::string t;
    while (std::getline(ss, t, ',')) {
        out.insert(t);
    }
    return out;
}

// Parses the subset of the DBC grammar a DBC with our content uses; any other line is an error
// (reported with its line number), so the file cannot drift away from the grammar unnoticed.
Dbc parse(const std::string &path)
{
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error(path + ": cannot open");
    }
    const std::string id = R"re([A-Za-z_][A-Za-z0-9_]*)re";
    const std::string numre = R"re([-+]?[0-9]+(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?)re";
    const std::regex re_version(R"re(^VERSION "([^"]*)"$)re");
    const std::regex re_ns(R"re(^NS_ :$)re"), re_ns_item("^\t(" + id + ")$");
    const std::regex re_bs(R"re(^BS_:$)re");
    const std::regex re_bu("^BU_:((?: " + id + ")*)$");
    const std::regex re_bo("^BO_ ([0-9]+) (" + id + "): ([0-9]) (" + id + ")$");
    const std::regex re_sg("^ SG_ (" + id + ") : ([0-9]+)\\|([0-9]+)@1([+-]) \\((" + numre +
                           "),(" + numre + ")\\) \\[(" + numre + ")\\|(" + numre +
                           ")\\] \"([^\"]*)\" (" + id + "(?:," + id + ")*)$");
    const std::regex re_cm_net(R"re(^CM_ "([^"]*)";$)re");
    const std::regex re_cm_bo(R"re(^CM_ BO_ ([0-9]+) "([^"]*)";$)re");
    const std::regex re_cm_sg("^CM_ SG_ ([0-9]+) (" + id + ") \"([^\"]*)\";$");
    const std::regex re_ba_def(R"re(^BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;$)re");
    const std::regex re_ba_def_def(R"re(^BA_DEF_DEF_ "GenMsgCycleTime" 0;$)re");
    const std::regex re_ba(R"re(^BA_ "GenMsgCycleTime" BO_ ([0-9]+) ([0-9]+);$)re");
    const std::regex re_val("^VAL_ ([0-9]+) (" + id + ")((?: -?[0-9]+ \"[^\"]*\")+) ;$");
    const std::regex re_val_item(R"re((-?[0-9]+) "([^"]*)")re");
    enum { HEAD, NS, BODY } state = HEAD;
    int section = 0; // enforces the grammar's order: 0 VERSION 1 NS_ 2 BS_ 3 BU_ 4 BO_ 5 CM_
                     // 6 BA_DEF_ 7 BA_DEF_DEF_ 8 BA_ 9 VAL_
    Dbc d;
    Msg *cur = nullptr;
    std::string line;
    int n = 0;
    auto fail = [&](const std::string &why) {
        throw std::runtime_error(path + ":" + std::to_string(n) + ": " + why + ": '" + line +
                                 "'");
    };
    auto order = [&](int s) {
        if (s < section) {
            fail("section out of the DBC grammar's order");
        }
        section = s;
    };
    while (std::getline(in, line)) {
        ++n;
        std::smatch m;
        if (state == NS) {
            if (std::regex_match(line, m, re_ns_item)) {
                continue;
            }
            if (!line.empty()) {
                fail("bad NS_ entry");
            }
            state = BODY;
            continue;
        }
        if (line.empty()) {
            cur = nullptr;
            continue;
        }
        if (n == 1) {
            if (!std::regex_match(line, m, re_version)) {
                fail("first line must be VERSION");
            }
            d.version = m[1];
            continue;
        }
        if (std::regex_match(line, m, re_ns)) {
            order(1);
            state = NS;
        } else if (std::regex_match(line, m, re_bs)) {
            order(2);
        } else if (std::regex_match(line, m, re_bu)) {
            order(3);
            std::stringstream ss(m[1]);
            std::string t;
            while (ss >> t) {
                d.nodes.push_back(t);
            }
        } else if (std::regex_match(line, m, re_bo)) {
            order(4);
            Msg msg;
            msg.id = static_cast<unsigned>(std::stoul(m[1]));
            msg.name = m[2];
            msg.dlc = std::stoi(m[3]);
            msg.sender = m[4];
            if (d.msgs.count(msg.id)) {
                fail("duplicate BO_ id");
            }
            cur = &(d.msgs[msg.id] = msg);
        } else if (std::regex_match(line, m, re_sg)) {
            if (!cur) {
                fail("SG_ outside a BO_");
            }
            Sig s;
            s.name = m[1];
            s.start = std::stoi(m[2]);
            s.len = std::stoi(m[3]);
            s.is_signed = m[4] == "-";
            s.scale = std::stod(m[5]);
            s.offset = std::stod(m[6]);
            s.min = std::stod(m[7]);
            s.max = std::stod(m[8]);
            s.unit = m[9];
            s.receivers = split_commas(m[10]);
            if (cur->find(s.name)) {
                fail("duplicate signal name");
            }
            cur->sigs.push_back(s);
        } else if (std::regex_match(line, m, re_cm_net)) {
            order(5);
            d.network_comment = m[1];
        } else if (std::regex_match(line, m, re_cm_bo)) {
            order(5);
            auto it = d.msgs.find(static_cast<unsigned>(std::stoul(m[1])));
            if (it == d.msgs.end()) {
                fail("CM_ BO_ of an unknown message");
            }
            it->second.comment = m[2];
        } else if (std::regex_match(line, m, re_cm_sg)) {
            order(5);
            auto it = d.msgs.find(static_cast<unsigned>(std::stoul(m[1])));
            Sig *s = it == d.msgs.end() ? nullptr : it->second.find(m[2]);
            if (!s) {
                fail("CM_ SG_ of an unknown signal");
            }
            s->comment = m[3];
        } else if (std::regex_match(line, m, re_ba_def)) {
            order(6);
        } else if (std::regex_match(line, m, re_ba_def_def)) {
            order(7);
        } else if (std::regex_match(line, m, re_ba)) {
            order(8);
            auto it = d.msgs.find(static_cast<unsigned>(std::stoul(m[1])));
            if (it == d.msgs.end()) {
                fail("BA_ of an unknown message");
            }
            it->second.cycle_ms = std::stoi(m[2]);
        } else if (std::regex_match(line, m, re_val)) {
            order(9);
            auto it = d.msgs.find(static_cast<unsigned>(std::stoul(m[1])));
            Sig *s = it == d.msgs.end() ? nullptr : it->second.find(m[2]);
            if (!s) {
                fail("VAL_ of an unknown signal");
            }
            const std::string items = m[3];
            for (std::sregex_iterator v(items.begin(), items.end(), re_val_item), e; v != e; ++v) {
                s->values[std::stoll((*v)[1])] = (*v)[2];
            }
        } else {
            fail("line matches no DBC statement");
        }
    }
    return d;
}

const Dbc &dbc()
{
    static const Dbc d = parse(HC_DBC_PATH);
    return d;
}

double ratio(long long a, long long b)
{
    return static_cast<double>(a) / static_cast<double>(b);
}

// Decode with the DBC's own numbers (Intel byte order, bit i in byte i / 8).
double dbc_decode(const Sig &s, const std::vector<uint8_t> &data)
{
    unsigned long long raw = 0;
    for (int i = 0; i < s.len; ++i) {
        int bit = s.start + i;
        raw |= static_cast<unsigned long long>((data.at(bit / 8) >> (bit % 8)) & 1u) << i;
    }
    long long v = static_cast<long long>(raw);
    if (s.is_signed && (raw >> (s.len - 1)) & 1u) {
        v -= 1ll << s.len;
    }
    return static_cast<double>(v) * s.scale + s.offset;
}

std::vector<uint8_t> hexbytes(const std::string &h)
{
    std::vector<uint8_t> b;
    for (size_t i = 0; i + 1 < h.size(); i += 2) {
        b.push_back(static_cast<uint8_t>(std::stoul(h.substr(i, 2), nullptr, 16)));
    }
    return b;
}

}  // namespace

TEST(Dbc, ParsesStrictly)
{
    ASSERT_NO_THROW(dbc());
    EXPECT_EQ(dbc().version, "hinfcontact protocol " + std::to_string(HC_PROTOCOL_VERSION));
    EXPECT_EQ(dbc().nodes, (std::vector<std::string>{ "PLANT", "CONTROLLER", "OPERATOR" }));
    EXPECT_NE(dbc().network_comment.find("GENERATED FILE"), std::string::npos);
    EXPECT_NE(dbc().network_comment.find("candbc"), std::string::npos);
}

TEST(Dbc, AgreesWithTableSignalBySignal)
{
    ASSERT_EQ(dbc().msgs.size(), HC_CAN_N_MESSAGES);
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_message &t = *hc_can_message_at(i);
        SCOPED_TRACE(t.name);
        auto it = dbc().msgs.find(t.id);
        ASSERT_NE(it, dbc().msgs.end());
        Msg m = it->second;
        EXPECT_EQ(m.name, t.name);
        EXPECT_EQ(m.dlc, t.dlc);
        EXPECT_EQ(m.sender, hc_can_node_name(t.sender));
        EXPECT_EQ(m.comment, t.comment);
        EXPECT_EQ(m.cycle_ms, t.period_ms);
        ASSERT_EQ(m.sigs.size(), t.n_signals);
        std::set<std::string> rcv;
        for (unsigned b = 1; b < 8; b <<= 1) {
            if (t.receivers & b) {
                rcv.insert(hc_can_node_name(b));
            }
        }
        for (size_t j = 0; j < t.n_signals; ++j) {
            const hc_can_signal &ts = t.signals[j];
            SCOPED_TRACE(ts.name);
            const Sig *s = m.find(ts.name);
            ASSERT_NE(s, nullptr);
            EXPECT_EQ(s->start, ts.start_bit);
            EXPECT_EQ(s->len, ts.bit_len);
            EXPECT_EQ(s->is_signed, ts.is_signed != 0);
            EXPECT_DOUBLE_EQ(s->scale, ratio(ts.scale_num, ts.scale_den));
            EXPECT_DOUBLE_EQ(s->offset, ratio(ts.offset_num, ts.scale_den));
            EXPECT_DOUBLE_EQ(s->min, ratio(ts.raw_min * ts.scale_num + ts.offset_num,
                                           ts.scale_den));
            EXPECT_DOUBLE_EQ(s->max, ratio(ts.raw_max * ts.scale_num + ts.offset_num,
                                           ts.scale_den));
            EXPECT_EQ(s->unit, ts.unit);
            EXPECT_EQ(s->receivers, rcv);
            EXPECT_EQ(s->comment, ts.comment);
            EXPECT_EQ(s->values.size(), ts.n_values);
            for (size_t k = 0; k < ts.n_values; ++k) {
                auto v = s->values.find(ts.values[k].raw);
                ASSERT_NE(v, s->values.end());
                EXPECT_EQ(v->second, ts.values[k].name);
            }
        }
    }
}

TEST(Dbc, SignalsFitTheirFramesWithoutOverlap)
{
    for (const auto &kv : dbc().msgs) {
        SCOPED_TRACE(kv.second.name);
        std::vector<int> owner(64, 0);
        for (const Sig &s : kv.second.sigs) {
            ASSERT_LE(s.start + s.len, 8 * kv.second.dlc) << s.name;
            for (int b = s.start; b < s.start + s.len; ++b) {
                EXPECT_EQ(owner[b]++, 0) << s.name << " overlaps at bit " << b;
            }
        }
        EXPECT_EQ(kv.second.sigs.at(0).name, "crc");
        EXPECT_EQ(kv.second.sigs.at(1).name, "seq");
    }
}

// The hand-computed golden frames of test_proto.c, decoded with the DBC's numbers.
TEST(Dbc, DecodesGoldenFrames)
{
    Msg s1 = dbc().msgs.at(HC_CAN_ID_SENSOR_1), s2 = dbc().msgs.at(HC_CAN_ID_SENSOR_2),
        tq = dbc().msgs.at(HC_CAN_ID_TORQUE), hb = dbc().msgs.at(HC_CAN_ID_HEARTBEAT);
    auto f1 = hexbytes("19056A180CFED204"), f2 = hexbytes("5205DECCFA0018FC");
    auto ft = hexbytes("93532C0160F012"), fh = hexbytes("81192A0115CD5B07");
    EXPECT_NEAR(dbc_decode(*s1.find("q1"), f1), 1.0, 1e-12);
    EXPECT_NEAR(dbc_decode(*s1.find("q1dot"), f1), -0.5, 1e-12);
    EXPECT_NEAR(dbc_decode(*s1.find("fx"), f1), 12.34, 1e-12);
    EXPECT_NEAR(dbc_decode(*s1.find("seq"), f1), 5, 0);
    EXPECT_NEAR(dbc_decode(*s2.find("q2"), f2), -2.0944, 1e-12);
    EXPECT_NEAR(dbc_decode(*s2.find("q2dot"), f2), 0.25, 1e-12);
    EXPECT_NEAR(dbc_decode(*s2.find("fz"), f2), -10.0, 1e-12);
    EXPECT_NEAR(dbc_decode(*tq.find("tau1"), ft), 1.5, 1e-12);
    EXPECT_NEAR(dbc_decode(*tq.find("tau2"), ft), -20.0, 1e-12);
    EXPECT_EQ(tq.find("mode")->values.at(static_cast<long long>(dbc_decode(*tq.find("mode"), ft))),
              "RUNNING");
    EXPECT_NEAR(dbc_decode(*tq.find("echo_seq"), ft), 5, 0);
    EXPECT_NEAR(dbc_decode(*hb.find("uptime"), fh), 123456789, 0);
    EXPECT_NEAR(dbc_decode(*hb.find("protocol_version"), fh), 1, 0);  // the golden frame's byte 3
}
