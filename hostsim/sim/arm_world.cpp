// arm_world.cpp: ODE model of the arm and the contact (see arm_world.hpp).
#include "arm_world.hpp"

#include <ode/ode.h>

#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>

#if !defined(dDOUBLE)
#error "hostsim needs ODE built in double precision (dDOUBLE)"
#endif

namespace hc::sim {
namespace {

constexpr int kMaxContacts = 4;

void init_ode_once() {
    static std::once_flag once;
    std::call_once(once, [] {
        // dInitODE2 first: ODE must be initialised before any world or space exists.
        if (!dInitODE2(0)) throw std::runtime_error("arm_world: dInitODE2 failed");
        if (!dAllocateODEDataForThread(dAllocateMaskAll))
            throw std::runtime_error("arm_world: dAllocateODEDataForThread failed");
    });
}

[[noreturn]] void bad(const char *what, double v) {
    std::ostringstream os;
    os << "arm_world: " << what << " (got " << v << ")";
    throw std::invalid_argument(os.str());
}

void check_surface(const SurfaceParams &s) {
    if (!std::isfinite(s.z_m)) bad("surface height must be finite", s.z_m);
    if (!(s.stiffness_n_per_m > 0.0) || !std::isfinite(s.stiffness_n_per_m))
        bad("surface stiffness must be > 0 and finite", s.stiffness_n_per_m);
    if (!(s.damping_n_s_per_m >= 0.0) || !std::isfinite(s.damping_n_s_per_m))
        bad("surface damping must be >= 0 and finite", s.damping_n_s_per_m);
    if (!(s.friction_mu >= 0.0) || !std::isfinite(s.friction_mu))
        bad("friction mu must be >= 0 and finite", s.friction_mu);
}

// Rotation taking the body x axis to (cos a, 0, sin a): a rotation by a about -y.
void planar_rotation(dMatrix3 r, double a) { dRFromAxisAndAngle(r, 0, -1, 0, a); }

// Angle of the body x axis in the x-z plane, measured from x towards z.
double body_angle(dBodyID b) {
    const dReal *r = dBodyGetRotation(b);
    return std::atan2(r[8], r[0]);  // column 0 of the 3x4 row-major rotation: (r0, r4, r8)
}

double unwrap_near(double a, double ref) {
    while (a - ref > M_PI) a -= 2.0 * M_PI;
    while (a - ref < -M_PI) a += 2.0 * M_PI;
    return a;
}

// The soft contact of a sphere geom against the plane: creates contact joints in group with
// surface.mode = dContactSoftERP | dContactSoftCFM (without these flags ODE silently uses the
// world ERP/CFM), joint feedback in fb. Returns the number of contacts.
int make_contacts(dWorldID world, dJointGroupID group, dGeomID sphere, dGeomID plane,
                  const SurfaceParams &s, const SoftContact &soft, dJointFeedback *fb,
                  dJointID *joints) {
    dContact c[kMaxContacts];
    int n = dCollide(sphere, plane, kMaxContacts, &c[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
        c[i].surface.mode = dContactSoftERP | dContactSoftCFM;
        c[i].surface.soft_erp = soft.erp;
        c[i].surface.soft_cfm = soft.cfm;
        if (s.friction_mu > 0.0) {
            c[i].surface.mode |= dContactApprox1;  // friction pyramid scaled by normal force
            c[i].surface.mu = s.friction_mu;
        } else {
            c[i].surface.mu = 0.0;
        }
        c[i].surface.bounce = 0.0;
        joints[i] = dJointCreateContact(world, group, &c[i]);
        dJointAttach(joints[i], dGeomGetBody(c[i].geom.g1), dGeomGetBody(c[i].geom.g2));
        dJointSetFeedback(joints[i], &fb[i]);
    }
    return n;
}

// Force that the joints' contacts applied to body b during the last step.
Vec2 force_on_body(dBodyID b, const dJointID *joints, const dJointFeedback *fb, int n) {
    Vec2 f{0.0, 0.0};
    for (int i = 0; i < n; ++i) {
        const dReal *fi = dJointGetBody(joints[i], 0) == b ? fb[i].f1 : fb[i].f2;
        f[0] += fi[0];
        f[1] += fi[2];
    }
    return f;
}

}  // namespace

SoftContact soft_contact(double k, double c, double h) {
    if (!(k > 0.0) || !std::isfinite(k)) bad("contact stiffness must be > 0", k);
    if (!(c >= 0.0) || !std::isfinite(c)) bad("contact damping must be >= 0", c);
    if (!(h > 0.0) || !std::isfinite(h)) bad("physics step must be > 0", h);
    return SoftContact{h * k / (h * k + c), 1.0 / (h * k + c)};
}

Vec2 forward_kinematics(const ArmParams &p, const Vec2 &q) {
    return {p.l_m[0] * std::cos(q[0]) + p.l_m[1] * std::cos(q[0] + q[1]),
            p.l_m[0] * std::sin(q[0]) + p.l_m[1] * std::sin(q[0] + q[1])};
}

Vec2 inverse_kinematics(const ArmParams &p, const Vec2 &t) {
    const double l1 = p.l_m[0], l2 = p.l_m[1];
    const double c2 = (t[0] * t[0] + t[1] * t[1] - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if (!std::isfinite(c2) || c2 < -1.0 || c2 > 1.0) {
        std::ostringstream os;
        os << "arm_world: tip (" << t[0] << ", " << t[1] << ") m is out of the arm's reach";
        throw std::invalid_argument(os.str());
    }
    const double q2 = -std::acos(c2);
    const double q1 = std::atan2(t[1], t[0]) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
    return {q1, q2};
}

struct ArmWorld::Impl {
    dWorldID world = nullptr;
    dSpaceID space = nullptr;
    dJointGroupID contacts = nullptr;
    dBodyID link[2] = {nullptr, nullptr};
    dJointID hinge[2] = {nullptr, nullptr};
    dGeomID tool = nullptr;
    dGeomID plane = nullptr;
    dJointFeedback fb[kMaxContacts];
    dJointID cj[kMaxContacts];
    int ncontacts = 0;
    ArmParams arm;
    SurfaceParams surface;
    SoftContact soft{};
    double radius = 0.0;
    ~Impl() {
        if (contacts) dJointGroupDestroy(contacts);
        if (space) dSpaceDestroy(space);  // destroys the geoms in it
        if (world) dWorldDestroy(world);
    }
};

ArmWorld::ArmWorld(const ArmParams &arm, const SurfaceParams &surface, double tool_radius_m,
                   const Vec2 &q0, double h) : impl_(std::make_unique<Impl>()), h_s_(h) {
    init_ode_once();
    check_surface(surface);
    if (!(tool_radius_m > 0.0) || !std::isfinite(tool_radius_m)) bad("tool radius must be > 0", tool_radius_m);
    if (!std::isfinite(q0[0]) || !std::isfinite(q0[1])) bad("start angles must be finite", q0[0]);
    for (int i = 0; i < 2; ++i) {
        if (!(arm.l_m[i] > 0.0) || !(arm.m_kg[i] > 0.0) || !(arm.i_kgm2[i] > 0.0))
            bad("arm lengths, masses and inertias must be > 0", arm.l_m[i]);
    }
    Impl &w = *impl_;
    w.arm = arm;
    w.surface = surface;
    w.radius = tool_radius_m;
    w.soft = soft_contact(surface.stiffness_n_per_m, surface.damping_n_s_per_m, h);

    w.world = dWorldCreate();
    dWorldSetGravity(w.world, 0, 0, -arm.gravity_m_s2);
    dWorldSetERP(w.world, 0.2);       // hinge drift correction only; contacts use their own
    dWorldSetCFM(w.world, 1e-10);     // rigid hinges
    dWorldSetContactSurfaceLayer(w.world, 0.0);  // any layer would offset the deflection F/k
    w.space = dSimpleSpaceCreate(nullptr);
    w.contacts = dJointGroupCreate(0);

    // Link i: centre of mass at lc along the link, body x axis along the link.
    const double a1 = q0[0], a12 = q0[0] + q0[1];
    const double ang[2] = {a1, a12};
    const double base_x[2] = {0.0, arm.l_m[0] * std::cos(a1)};
    const double base_z[2] = {0.0, arm.l_m[0] * std::sin(a1)};
    for (int i = 0; i < 2; ++i) {
        w.link[i] = dBodyCreate(w.world);
        dMass m;
        // Planar inertia about body y; the axis along the link gets a small positive value
        // (it never moves) so the tensor stays valid (triangle inequality).
        dMassSetParameters(&m, arm.m_kg[i], 0, 0, 0, 1e-4, arm.i_kgm2[i], arm.i_kgm2[i], 0, 0, 0);
        dBodySetMass(w.link[i], &m);
        dBodySetPosition(w.link[i], base_x[i] + arm.lc_m[i] * std::cos(ang[i]), 0,
                         base_z[i] + arm.lc_m[i] * std::sin(ang[i]));
        dMatrix3 r;
        planar_rotation(r, ang[i]);
        dBodySetRotation(w.link[i], r);
    }
    // Hinge 1: link 1 to the world at the origin. Hinge 2: link 2 (body 1) to link 1, so that
    // dJointAddHingeTorque(tau2) turns link 2 by +tau2 and link 1 by -tau2 about -y.
    w.hinge[0] = dJointCreateHinge(w.world, nullptr);
    dJointAttach(w.hinge[0], w.link[0], nullptr);
    dJointSetHingeAnchor(w.hinge[0], 0, 0, 0);
    dJointSetHingeAxis(w.hinge[0], 0, -1, 0);
    w.hinge[1] = dJointCreateHinge(w.world, nullptr);
    dJointAttach(w.hinge[1], w.link[1], w.link[0]);
    dJointSetHingeAnchor(w.hinge[1], base_x[1], 0, base_z[1]);
    dJointSetHingeAxis(w.hinge[1], 0, -1, 0);

    w.tool = dCreateSphere(w.space, tool_radius_m);
    dGeomSetBody(w.tool, w.link[1]);
    dGeomSetOffsetPosition(w.tool, arm.l_m[1] - arm.lc_m[1], 0, 0);
    w.plane = dCreatePlane(w.space, 0, 0, 1, surface.z_m);
    state_.q_rad = q0;
    update_state();
}

ArmWorld::~ArmWorld() = default;

double ArmWorld::contact_tip_z_m() const { return impl_->surface.z_m + impl_->radius; }

void ArmWorld::set_surface_z(double z_m) {
    if (!std::isfinite(z_m)) throw std::invalid_argument("ArmWorld: surface height must be finite");
    impl_->surface.z_m = z_m;
    dGeomPlaneSetParams(impl_->plane, 0, 0, 1, z_m);
}

void ArmWorld::step(const Vec2 &tau) {
    Impl &w = *impl_;
    dJointGroupEmpty(w.contacts);
    w.ncontacts = make_contacts(w.world, w.contacts, w.tool, w.plane, w.surface, w.soft, w.fb, w.cj);
    dJointAddHingeTorque(w.hinge[0], tau[0]);
    dJointAddHingeTorque(w.hinge[1], tau[1]);
    dWorldStep(w.world, h_s_);
    time_s_ += h_s_;
    update_state();
}

void ArmWorld::update_state() {
    Impl &w = *impl_;
    const double a1 = unwrap_near(body_angle(w.link[0]), state_.q_rad[0]);
    const double a12 = unwrap_near(body_angle(w.link[1]), state_.q_rad[0] + state_.q_rad[1]);
    state_.q_rad = {a1, a12 - a1};
    const dReal *w1 = dBodyGetAngularVel(w.link[0]);
    const dReal *w2 = dBodyGetAngularVel(w.link[1]);
    state_.qd_rad_s = {-w1[1], -(w2[1] - w1[1])};  // rates about -y
    dVector3 p, v;
    dBodyGetRelPointPos(w.link[1], w.arm.l_m[1] - w.arm.lc_m[1], 0, 0, p);
    dBodyGetRelPointVel(w.link[1], w.arm.l_m[1] - w.arm.lc_m[1], 0, 0, v);
    state_.tip_m = {p[0], p[2]};
    state_.tip_vel_m_s = {v[0], v[2]};
    const Vec2 on_arm = force_on_body(w.link[1], w.cj, w.fb, w.ncontacts);
    state_.f_n = {-on_arm[0], -on_arm[1]};  // by the tool to the surface
    state_.in_contact = w.ncontacts > 0;
    state_.penetration_m = std::max(0.0, w.surface.z_m - (p[2] - w.radius));
}

struct BallWorld::Impl {
    dWorldID world = nullptr;
    dSpaceID space = nullptr;
    dJointGroupID contacts = nullptr;
    dBodyID body = nullptr;
    dGeomID sphere = nullptr;
    dGeomID plane = nullptr;
    dJointFeedback fb[kMaxContacts];
    dJointID cj[kMaxContacts];
    SurfaceParams surface;
    SoftContact soft{};
    double h = 0.0;
    ~Impl() {
        if (contacts) dJointGroupDestroy(contacts);
        if (space) dSpaceDestroy(space);
        if (world) dWorldDestroy(world);
    }
};

BallWorld::BallWorld(double mass, double radius, const SurfaceParams &surface, double z0,
                     double vz0, double g, double h) : impl_(std::make_unique<Impl>()) {
    init_ode_once();
    check_surface(surface);
    if (!(mass > 0.0) || !(radius > 0.0)) bad("ball mass and radius must be > 0", mass);
    Impl &w = *impl_;
    w.surface = surface;
    w.soft = soft_contact(surface.stiffness_n_per_m, surface.damping_n_s_per_m, h);
    w.h = h;
    w.world = dWorldCreate();
    dWorldSetGravity(w.world, 0, 0, -g);
    dWorldSetContactSurfaceLayer(w.world, 0.0);
    w.space = dSimpleSpaceCreate(nullptr);
    w.contacts = dJointGroupCreate(0);
    w.body = dBodyCreate(w.world);
    dMass m;
    dMassSetSphereTotal(&m, mass, radius);
    dBodySetMass(w.body, &m);
    dBodySetPosition(w.body, 0, 0, z0);
    dBodySetLinearVel(w.body, 0, 0, vz0);
    w.sphere = dCreateSphere(w.space, radius);
    dGeomSetBody(w.sphere, w.body);
    w.plane = dCreatePlane(w.space, 0, 0, 1, surface.z_m);
}

BallWorld::~BallWorld() = default;

void BallWorld::step() {
    Impl &w = *impl_;
    dJointGroupEmpty(w.contacts);
    const int n = make_contacts(w.world, w.contacts, w.sphere, w.plane, w.surface, w.soft, w.fb, w.cj);
    dWorldStep(w.world, w.h);
    in_contact_ = n > 0;
    fz_n_ = force_on_body(w.body, w.cj, w.fb, n)[1];
}

double BallWorld::z_m() const { return dBodyGetPosition(impl_->body)[2]; }
double BallWorld::vz_m_s() const { return dBodyGetLinearVel(impl_->body)[2]; }

}  // namespace hc::sim
