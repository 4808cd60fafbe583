// robot.cpp: see robot.hpp.
#include "codegen/robot/robot.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <limits>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "codegen/lib/sha256.hpp"
#include "spec.hpp"

namespace hc::robot {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& element, const std::string& what, const std::string& kind) {
    throw SpecError(path + ": " + element + ": " + what, kind);
}

// The URDF's elements as KDL's (the conversions ROS's kdl_parser makes; its library is not
// linked: Debian's pulls in ROS's runtime, 40 shared libraries loaded at every start).
KDL::Frame frame_of(const urdf::Pose& p) {
    return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Joint kdl_joint_of(const std::string& path, const urdf::Joint& j) {
    const KDL::Frame f = frame_of(j.parent_to_joint_origin_transform);
    const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
    switch (j.type) {
        case urdf::Joint::FIXED: return KDL::Joint(j.name, KDL::Joint::None);
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: return KDL::Joint(j.name, f.p, f.M * axis, KDL::Joint::RotAxis);
        case urdf::Joint::PRISMATIC: return KDL::Joint(j.name, f.p, f.M * axis, KDL::Joint::TransAxis);
        default: fail(path, "joint '" + j.name + "'", "a joint type KDL's serial chain cannot take", "joint_type");
    }
}

// The inertia about the centre of mass in the link frame: URDF gives it in the <inertial>
// origin's rotated frame
KDL::RigidBodyInertia inertia_of(const urdf::Inertial& i) {
    const KDL::Frame origin = frame_of(i.origin);
    const KDL::RotationalInertia about_com(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz);
    const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), about_com);
    return KDL::RigidBodyInertia(i.mass, origin.p, rotated.getRotationalInertia());
}

// The serial chain from the root link to the tool: one segment per link below the root, in
// order, with its parent joint and its inertia (none: zero).
KDL::Chain chain_of(const std::string& path, const std::vector<urdf::LinkConstSharedPtr>& tool_to_root) {
    KDL::Chain c;
    for (auto it = tool_to_root.rbegin(); it != tool_to_root.rend(); ++it) {
        const urdf::Link& l = **it;
        const urdf::Joint& j = *l.parent_joint;
        c.addSegment(KDL::Segment(l.name, kdl_joint_of(path, j), frame_of(j.parent_to_joint_origin_transform),
                                  l.inertial ? inertia_of(*l.inertial) : KDL::RigidBodyInertia(0)));
    }
    return c;
}

std::string num(double v) {
    std::ostringstream m;
    m.precision(6);
    m << v;
    return m.str();
}

// A link moved by a joint carries mass: a positive mass and a physically possible inertia tensor
// (positive definite, principal moments satisfying the triangle inequality).
void check_inertial(const std::string& path, const urdf::Link& link) {
    const std::string el = "link '" + link.name + "'";
    if (!link.inertial)
        fail(path, el, "no <inertial>: every link moved by a joint needs its mass, centre of mass and inertia tensor",
             "no_inertia");
    const urdf::Inertial& in = *link.inertial;
    if (!std::isfinite(in.mass) || !(in.mass > 0.0))
        fail(path, el, "<mass value> = " + num(in.mass) + " kg: expected a positive mass", "bad_mass");
    Eigen::Matrix3d t;
    t << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!t.allFinite()) fail(path, el, "<inertia>: non-finite entries", "inertia_not_pd");
    const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(t, Eigen::EigenvaluesOnly).eigenvalues();
    if (!(p(0) > 0.0))
        fail(path, el, "<inertia>: not positive definite (principal moments " + num(p(0)) + ", " + num(p(1)) + ", " +
                           num(p(2)) + " kg m^2)", "inertia_not_pd");
    if (p(0) + p(1) < p(2) * (1.0 - 1e-9))
        fail(path, el, "<inertia>: principal moments " + num(p(0)) + ", " + num(p(1)) + ", " + num(p(2)) +
                           " kg m^2 violate I1 + I2 >= I3: no rigid body has them", "inertia_not_pd");
}

Joint joint_of(const std::string& path, const urdf::Joint& j) {
    const std::string el = "joint '" + j.name + "'";
    Joint r;
    r.name = j.name;
    switch (j.type) {
        case urdf::Joint::REVOLUTE: r.type = "revolute"; break;
        case urdf::Joint::CONTINUOUS: r.type = "continuous"; break;
        case urdf::Joint::PRISMATIC: r.type = "prismatic"; break;
        default:
            fail(path, el, "joint type not supported on the chain (revolute, continuous, prismatic and fixed are)",
                 "joint_type");
    }
    if (!j.limits) fail(path, el, "no <limit>: velocity and effort limits are needed by the firmware's guard", "joint_limits");
    r.lower = r.type == "continuous" ? -std::numeric_limits<double>::infinity() : j.limits->lower;
    r.upper = r.type == "continuous" ? std::numeric_limits<double>::infinity() : j.limits->upper;
    r.velocity = j.limits->velocity;
    r.effort = j.limits->effort;
    if (!(r.velocity > 0.0) || !(r.effort > 0.0) || !std::isfinite(r.velocity) || !std::isfinite(r.effort))
        fail(path, el, "<limit velocity> and <limit effort> must be positive and finite (got " + num(r.velocity) + ", " +
                           num(r.effort) + ")", "joint_limits");
    if (r.type != "continuous" && !(r.lower < r.upper))
        fail(path, el, "<limit lower> must be below <limit upper> (got " + num(r.lower) + ", " + num(r.upper) + ")",
             "joint_limits");
    return r;
}

}  // namespace

int task_row(const std::string& axis) {
    if (axis == "x") return 0;
    if (axis == "y") return 1;
    if (axis == "z") return 2;
    if (axis == "rx") return 3;  // KDL's Jacobian: rows 3..5 the angular velocity in the root frame
    if (axis == "ry") return 4;
    if (axis == "rz") return 5;
    return -1;
}

Robot load_robot(const std::string& urdf_path, const std::string& tool_link) {
    const std::string text = read_spec_file(urdf_path, "the robot description");
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
    if (!model) fail(urdf_path, "<robot>", "not a valid URDF robot description (urdfdom could not parse it)", "robot_syntax");
    Robot r;
    r.name = model->getName();
    r.path = urdf_path;
    r.sha256 = sha256_hex(text);
    r.base_link = model->getRoot()->name;
    r.tool_link = tool_link;
    urdf::LinkConstSharedPtr link = model->getLink(tool_link);
    if (!link) {
        std::string names;
        std::vector<urdf::LinkSharedPtr> links;
        model->getLinks(links);
        for (const auto& l : links) names += (names.empty() ? "" : ", ") + l->name;
        fail(urdf_path, "link '" + tool_link + "'", "not in the description (its links: " + names + "); set arm.tool_link",
             "tool_link");
    }
    // Tool to root, then reversed: the moving joints and the links they move.
    std::vector<urdf::LinkConstSharedPtr> chain_links;
    for (urdf::LinkConstSharedPtr l = link; l && l->parent_joint; l = l->getParent()) chain_links.push_back(l);
    bool moved = false;
    for (auto it = chain_links.rbegin(); it != chain_links.rend(); ++it) {
        const urdf::Joint& j = *(*it)->parent_joint;
        if (j.type != urdf::Joint::FIXED) {
            r.joints.push_back(joint_of(urdf_path, j));
            moved = true;
            check_inertial(urdf_path, **it);
        } else if (moved && (*it)->inertial) {
            check_inertial(urdf_path, **it);  // a rigidly attached body: its mass must be sane too
        }
    }
    if (r.joints.empty()) fail(urdf_path, "link '" + tool_link + "'", "no moving joint between the root link and it", "tool_link");
    auto chain = std::make_shared<KDL::Chain>(chain_of(urdf_path, chain_links));
    if (static_cast<size_t>(chain->getNrOfJoints()) != r.joints.size())
        fail(urdf_path, "<robot>", "KDL counts " + std::to_string(chain->getNrOfJoints()) + " joints on the chain, the description " +
                                       std::to_string(r.joints.size()), "robot_syntax");
    r.chain = chain;
    return r;
}

Pose at_pose(const Robot& robot, const std::vector<double>& q, const std::vector<std::string>& task_axes, double max_condition) {
    const unsigned n = robot.chain->getNrOfJoints();
    const std::string el = "chain '" + robot.base_link + "' .. '" + robot.tool_link + "'";
    if (task_axes.size() != n)
        fail(robot.path, el,
             std::to_string(n) + " moving joints for " + std::to_string(task_axes.size()) + " task axes: the method needs a " +
                 "non-redundant arm (as many joints as task axes; eqs 3-4 invert J)",
             "wrong_dimension");
    if (q.size() != n) fail(robot.path, el, "design_q_rad has " + std::to_string(q.size()) + " entries for " + std::to_string(n) + " joints", "wrong_dimension");
    KDL::JntArray jq(n);
    for (unsigned i = 0; i < n; ++i) jq(i) = q[i];
    KDL::Jacobian jk(n);
    KDL::JntSpaceInertiaMatrix mk(n);
    KDL::JntArray gk(n);
    KDL::ChainDynParam dyn(*robot.chain, KDL::Vector(0.0, 0.0, -9.81));
    if (KDL::ChainJntToJacSolver(*robot.chain).JntToJac(jq, jk) < 0 || dyn.JntToMass(jq, mk) < 0 || dyn.JntToGravity(jq, gk) < 0)
        fail(robot.path, el, "KDL could not evaluate the Jacobian or the inertia matrix", "robot_syntax");
    Pose p;
    p.jacobian.resize(n, n);
    for (unsigned a = 0; a < n; ++a) {
        const int row = task_row(task_axes[a]);
        if (row < 0) fail(robot.path, el, "unknown task axis \"" + task_axes[a] + "\" (expected x, y, z, rx, ry or rz)", "bad_option");
        for (unsigned j = 0; j < n; ++j) p.jacobian(a, j) = jk(static_cast<unsigned>(row), j);
    }
    p.mass = mk.data;
    p.gravity_n_m = gk.data;
    const Eigen::JacobiSVD<Mat> sv(p.jacobian);
    const double smin = sv.singularValues().minCoeff(), smax = sv.singularValues().maxCoeff();
    p.jacobian_condition = smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity();
    if (!(p.jacobian_condition <= max_condition))
        fail(robot.path, el, "the design configuration is singular or ill-conditioned: cond(J) = " + num(p.jacobian_condition) +
                                 " above arm.max_jacobian_condition = " + num(max_condition) +
                                 " (choose another arm.design_q_rad, or raise the limit)",
             "singular_jacobian");
    p.lambda = (p.jacobian * p.mass.inverse() * p.jacobian.transpose()).inverse();
    p.lambda = 0.5 * (p.lambda + p.lambda.transpose());
    return p;
}

}  // namespace hc::robot
