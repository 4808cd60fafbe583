// arm_world.hpp: the plant of the HIL loop -- the paper's 2-link planar arm as ODE bodies with
// hinge joints, an end-effector sphere on link 2's tip, and a static plane at a height the
// controller is not told. Contact is a physical spring and damper (the environment E of eq 5/6
// with M_E = 0): ODE's per-contact soft parameters are set exactly from k and c (see contact()).
//
// Frames and signs (can/proto/hc_can_msgs.h): base frame x horizontal, z vertical up, the arm
// moves in the x-z plane, hinge axes along -y so that q1 is measured from the x axis towards z
// and q2 is relative to link 1: x = l1 c1 + l2 c12, z = l1 s1 + l2 s12 (tip = sphere centre).
// Force f is the force applied BY the end effector TO the environment (eq 5), so pressing down
// is f_z < 0.
#pragma once

#include <array>
#include <memory>

namespace hc::sim {

using Vec2 = std::array<double, 2>;

// The paper's arm (preamble; same as the firmware's default parameters).
struct ArmParams {
    double l_m[2] = {2.0, 2.0};           // link lengths
    double m_kg[2] = {1.0, 1.0};          // link masses
    double lc_m[2] = {1.0, 1.0};          // joint to centre of mass
    double i_kgm2[2] = {1.0 / 12.0, 1.0 / 12.0};  // inertia about the centre, planar axis
    double gravity_m_s2 = 9.81;           // along -z
};

struct SurfaceParams {
    double z_m = 0.0;                     // plane height (top face)
    double stiffness_n_per_m = 1e5;       // k: the paper's E (eq 24)
    double damping_n_s_per_m = 0.0;       // c
    double friction_mu = 0.0;             // Coulomb, ODE friction pyramid (dContactApprox1)
};

// Simulation truth at one instant (after the last physics substep).
struct ArmState {
    Vec2 q_rad{};          // joint angles
    Vec2 qd_rad_s{};       // joint rates
    Vec2 tip_m{};          // sphere centre (x, z)
    Vec2 tip_vel_m_s{};
    Vec2 f_n{};            // contact force applied by the tool to the surface (x, z), last substep
    double penetration_m = 0.0;  // max(0, surface - lowest point of the sphere)
    bool in_contact = false;     // ODE generated a contact in the last substep
};

// ERP and CFM for ODE's soft contact that realize a spring k and damper c over a step h:
// ERP = h k / (h k + c), CFM = 1 / (h k + c). Throws on k <= 0, c < 0 or h <= 0.
struct SoftContact {
    double erp;
    double cfm;
};
SoftContact soft_contact(double k_n_per_m, double c_n_s_per_m, double h_s);

// Planar kinematics of the arm (tip = sphere centre), used for the start pose and checks.
Vec2 forward_kinematics(const ArmParams &p, const Vec2 &q_rad);
// Elbow-down inverse kinematics (q2 < 0, as at the paper's (60, -120) deg). Throws when the
// point is out of reach.
Vec2 inverse_kinematics(const ArmParams &p, const Vec2 &tip_m);

class ArmWorld {
  public:
    // Builds the world at rest at joint angles q0. physics_step_s is the ODE step h used for
    // the soft-contact mapping; tool_radius_m is the end-effector sphere. Throws on bad input.
    ArmWorld(const ArmParams &arm, const SurfaceParams &surface, double tool_radius_m,
             const Vec2 &q0_rad, double physics_step_s);
    ~ArmWorld();
    ArmWorld(const ArmWorld &) = delete;
    ArmWorld &operator=(const ArmWorld &) = delete;

    // Advances one physics substep of h with joint torques tau (held over the substep).
    // Returns the number of contact-state changes during the substep (0 or 1).
    void step(const Vec2 &tau_nm);
    const ArmState &state() const { return state_; }
    double time_s() const { return time_s_; }
    double physics_step_s() const { return h_s_; }
    // Contact height of the tip (sphere centre) at zero penetration: x_o of eq 5 in z.
    double contact_tip_z_m() const;
    // Moves the plane to height z_m (dGeomPlaneSetParams; a surface that drops away or rises),
    // from the next substep on. Throws on a non-finite height.
    void set_surface_z(double z_m);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    ArmState state_;
    double h_s_;
    double time_s_ = 0.0;
    void update_state();
};

// A single free body (sphere of mass m) resting on or dropped onto the same kind of soft
// contact; used by the tests of the contact mapping (static deflection F/k, restitution).
class BallWorld {
  public:
    BallWorld(double mass_kg, double radius_m, const SurfaceParams &surface, double z0_m,
              double vz0_m_s, double gravity_m_s2, double physics_step_s);
    ~BallWorld();
    BallWorld(const BallWorld &) = delete;
    BallWorld &operator=(const BallWorld &) = delete;
    void step();
    double z_m() const;       // centre height
    double vz_m_s() const;
    bool in_contact() const { return in_contact_; }
    double contact_force_z_n() const { return fz_n_; }  // force the surface applies to the ball

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    bool in_contact_ = false;
    double fz_n_ = 0.0;
};

}  // namespace hc::sim
