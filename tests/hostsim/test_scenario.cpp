// Scenario parsing: the shipped files load, `base` overlays key by key, and every kind of bad
// input is refused with a message naming the file, the line and the condition.
#include <cmath>
#include <gtest/gtest.h>

#include <string>

#include "scenario.hpp"

using hc::sim::parse_scenario;
using hc::sim::Scenario;

namespace {
const char *kGood = R"(name = "t"
duration_s = 1.0
[arm]
start_m = [2.0, 0.02]
[surface]
z_m = -0.01
[[setpoint]]
t_s = 0.0
x_m = 2.0
z_m = 0.02
[[setpoint]]
t_s = 0.5
x_m = 2.0
z_m = -0.001
fz_n = -10.0
ramp_s = 0.2
[figures]
hold_s = [0.5, 1.0]
slide_s = [0.5, 1.0]
contact_end_s = 1.0
)";

// Parses text, expects a failure whose message contains every piece of want.
void expect_error(const std::string &text, const std::vector<std::string> &want) {
    try {
        parse_scenario(text, "x.toml");
        ADD_FAILURE() << "expected an error containing '" << want[0] << "', got none";
    } catch (const std::runtime_error &e) {
        for (const auto &w : want)
            EXPECT_NE(std::string(e.what()).find(w), std::string::npos)
                << "expected '" << w << "' in: " << e.what();
    }
}

std::string replace(std::string s, const std::string &from, const std::string &to) {
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
}
}  // namespace

TEST(Scenario, GoodTextParsesWithDefaults) {
    const Scenario s = parse_scenario(kGood, "x.toml");
    EXPECT_EQ(s.name, "t");
    EXPECT_EQ(s.design, "lee_yae_example");
    EXPECT_DOUBLE_EQ(s.surface.stiffness_n_per_m, 1e5);
    EXPECT_DOUBLE_EQ(s.control_step_s, 1e-3);
    EXPECT_DOUBLE_EQ(s.physics_step_s, 1e-4);
    ASSERT_EQ(s.setpoints.size(), 2u);
    EXPECT_DOUBLE_EQ(s.setpoints[1].fz_n, -10.0);
    EXPECT_DOUBLE_EQ(s.setpoints[1].ramp_s, 0.2);
}

TEST(Scenario, ShippedFilesLoadAndBaseOverlays) {
    const Scenario p = hc::sim::load_scenario("hostsim/scenarios/paper_contact.toml");
    EXPECT_EQ(p.name, "paper_contact");
    EXPECT_DOUBLE_EQ(p.surface.stiffness_n_per_m, 1e5);
    for (const char *k : {"1e4", "1e6"}) {
        const Scenario s = hc::sim::load_scenario(std::string("hostsim/scenarios/stiffness_") + k + ".toml");
        EXPECT_EQ(s.name, std::string("stiffness_") + k);
        EXPECT_DOUBLE_EQ(s.surface.stiffness_n_per_m, std::stod(k));
        EXPECT_DOUBLE_EQ(s.surface.z_m, p.surface.z_m);  // from the base
        EXPECT_EQ(s.setpoints.size(), p.setpoints.size());
        EXPECT_EQ(s.description.find("paper_contact on"), 0u);
    }
}

TEST(Scenario, ErrorsNameFileLineAndCondition) {
    expect_error(replace(kGood, "z_m = -0.01", "z_m = -0.01\nstifness_n_per_m = 1e5"),
                 {"x.toml:7:", "unknown key 'stifness_n_per_m' in [surface]"});
    expect_error(replace(kGood, "duration_s = 1.0\n", ""), {"x.toml", "missing key 'duration_s'"});
    expect_error(replace(kGood, "duration_s = 1.0", "duration_s = \"long\""), {"x.toml:2:", "'duration_s' must be a number"});
    expect_error(replace(kGood, "duration_s = 1.0", "duration_s = -1.0"), {"x.toml:2:", "out of range"});
    expect_error(replace(kGood, "z_m = -0.01", "z_m = -0.01\nstiffness_n_per_m = 0"), {"x.toml:7:", "'stiffness_n_per_m'"});
    expect_error(replace(kGood, "t_s = 0.5", "t_s = 0.0"), {"strictly increasing t_s"});
    expect_error(replace(kGood, "t_s = 0.0", "t_s = 0.1"), {"first [[setpoint]] must be at t_s = 0"});
    expect_error(replace(kGood, "z_m = 0.02", "z_m = 0.02\nfz_n = nan"), {"'fz_n' must be finite"});
    expect_error(replace(kGood, "hold_s = [0.5, 1.0]", "hold_s = [0.5]"), {"'hold_s' must be an array of 2 numbers"});
    expect_error(replace(kGood, "hold_s = [0.5, 1.0]", "hold_s = [0.9, 0.5]"), {"hold_s must be [begin, end]"});
    expect_error(replace(kGood, "name = \"t\"", "name = \"a b\""), {"'name' may hold only"});
    expect_error(replace(kGood, "[surface]\nz_m = -0.01", "[surface]\nz_m = 0.05"), {"start_m must put the tool above the surface"});
    expect_error(std::string(kGood) + "[sim]\nphysics_step_s = 0.0003\n", {"whole multiple"});
    expect_error(replace(kGood, "start_m = [2.0, 0.02]", "start_m = [5.0, 0.0]"), {"x.toml", "out of the arm's reach"});
    expect_error("name = \"t\"\nduration_s = [", {"x.toml:2:", "TOML syntax error"});
    expect_error(replace(kGood, "[figures]", "[figurs]"), {"unknown key 'figurs'"});
    expect_error("base = \"does_not_exist.toml\"\n", {"does_not_exist.toml: cannot open scenario file"});
}

// [[fault]] entries (hostsim/faults/README.md): parsed with the same strictness.
TEST(Scenario, FaultEntriesParseAndBadOnesNameLineAndCondition) {
    const std::string good = std::string(kGood) + R"(
[[fault]]
kind = "sensor_loss"
t_s = 0.6
duration_s = 0.2
probability = 0.05
frame = "s2"
seed = 7
[[fault]]
kind = "sensor_burst"
t_s = 0.7
count = 3
)";
    const Scenario s = parse_scenario(good, "x.toml");
    ASSERT_EQ(s.faults.size(), 2u);
    EXPECT_EQ(s.faults[0].kind, "sensor_loss");
    EXPECT_DOUBLE_EQ(s.faults[0].t_s, 0.6);
    EXPECT_DOUBLE_EQ(s.faults[0].duration_s, 0.2);
    EXPECT_DOUBLE_EQ(s.faults[0].probability, 0.05);
    EXPECT_EQ(s.faults[0].frame, "s2");
    EXPECT_EQ(s.faults[0].seed, 7u);
    EXPECT_EQ(s.faults[1].count, 3);
    EXPECT_EQ(s.faults[1].line, 29);
    const std::string base = std::string(kGood) + "\n[[fault]]\nkind = \"sensor_burst\"\nt_s = 0.6\n";
    expect_error(replace(base, "sensor_burst", "sensor_lost"), {"x.toml:23", "unknown fault kind 'sensor_lost'", "sensor_burst"});
    expect_error(base + "probabilty = 0.1\n", {"x.toml:25", "unknown key 'probabilty' in [[fault]]"});
    expect_error(base + "count = 2\nduration_s = 0.1\n", {"x.toml:22", "'duration_s' or 'count', not both"});
    expect_error(base + "count = 2.5\n", {"x.toml:25", "'count' must be a whole number"});
    expect_error(base + "probability = 1.5\n", {"x.toml:25", "'probability' = 1.5 is out of range [0, 1]"});
    expect_error(base + "frame = \"s3\"\n", {"x.toml:25", "'frame' must be"});
    expect_error(replace(base, "t_s = 0.6\n", "t_s = 2.0\n"), {"x.toml:24", "'t_s' = 2 is out of range [0, 1]"});
    expect_error(replace(base, "t_s = 0.6\n", ""), {"missing key 't_s' in [[fault]]"});
    expect_error(replace(base, "sensor_burst", "spike"), {"kind 'spike' needs 'value'"});
    expect_error(replace(base, "sensor_burst", "range") + "value = 3.0\n", {"x.toml:25", "outside [-pi, pi]"});
    expect_error(std::string(kGood) + "\n[fault]\nkind = \"crc\"\n", {"'fault' must be an array of tables"});
}

// [expect]: a fault case's required outcome, typed at the gate; bad keys and types name the line.
TEST(Scenario, ExpectTableParsesAndBadOnesNameLineAndCondition) {
    const std::string base = std::string(kGood) + "\n[[fault]]\nkind = \"crc\"\nt_s = 0.6\n[expect]\n";
    const Scenario none = parse_scenario(std::string(kGood), "x.toml");
    EXPECT_FALSE(none.expect.present);
    const Scenario s = parse_scenario(base + R"(detected_by = ["crc", "latch:Q_RANGE", "plant:torque_frames_lost"]
detected_pct_min = 100
final_mode = "RUNNING"
fault = "none"
excursion_max_n = 0.01
contact_held = true
reaction_max_steps = "watchdog"
security_event = true
)", "x.toml");
    ASSERT_TRUE(s.expect.present);
    EXPECT_EQ(s.expect.measure, "run");
    ASSERT_EQ(s.expect.detected_by.size(), 3u);
    EXPECT_EQ(s.expect.detected_by[1], "latch:Q_RANGE");
    EXPECT_DOUBLE_EQ(s.expect.detected_pct_min, 100.0);
    EXPECT_EQ(s.expect.final_mode, "RUNNING");
    EXPECT_EQ(s.expect.fault, "none");
    EXPECT_DOUBLE_EQ(s.expect.excursion_max_n, 0.01);
    EXPECT_EQ(s.expect.contact_held, 1);
    EXPECT_TRUE(s.expect.reaction_max_watchdog);
    EXPECT_TRUE(std::isnan(s.expect.reaction_max_steps));
    EXPECT_EQ(s.expect.security_event, 1);
    EXPECT_EQ(s.expect.hostsim_exit, 0);
    EXPECT_EQ(none.expect.security_event, 0);   // no false alarm unless a case expects one
    expect_error(base + "detected_pc_min = 100\n", {"x.toml:26", "unknown key 'detected_pc_min' in [expect]"});
    expect_error(base + "final_mode = \"RUN\"\n", {"x.toml:26", "final_mode must be DISABLED, ARMED, RUNNING or FAULT"});
    expect_error(base + "detected_by = \"crc\"\n", {"x.toml:26", "'detected_by' must be an array of strings"});
    expect_error(base + "reaction_max_steps = \"soon\"\n", {"x.toml:26", "a number or \"watchdog\""});
    expect_error(base + "contact_held = 1\n", {"x.toml:26", "'contact_held' must be true or false"});
    expect_error(base + "measure = \"kill\"\n", {"x.toml:26", "[expect] measure must be"});
    expect_error(base + "detected_pct_min = 101\n", {"x.toml:26", "out of range [0, 100]"});
}

// Every shipped fault case loads and states its required outcome.
TEST(Scenario, ShippedFaultCasesLoad) {
    const char *names[] = {"burst_3", "loss_10pct", "kill_plant", "recover", "flood", "nan"};
    for (const char *n : names) {
        const Scenario s = hc::sim::load_scenario(std::string("hostsim/faults/cases/") + n + ".toml");
        EXPECT_EQ(s.name, n);
        ASSERT_FALSE(s.faults.empty()) << n;
        EXPECT_DOUBLE_EQ(s.faults[0].t_s, 0.6) << n;
        EXPECT_DOUBLE_EQ(s.duration_s, 0.9) << n;
        EXPECT_TRUE(s.expect.present) << n;
    }
}
