// robot.hpp: a serial arm from its robot description (URDF): the chain from the description's
// root link to a named tool link, its joints with their limits, and at a joint configuration q
// the task Jacobian J(q), the joint-space inertia M(q) and the task-space inertia
// Lambda(q) = (J M^-1 J^T)^-1 (the paper's eqs 1-4 and 20 for n joints and m = n task axes).
//
// urdfdom parses the file; KDL (orocos_kdl, on the chain robot.cpp builds from urdfdom's model)
// computes J (ChainJntToJacSolver) and M
// (ChainDynParam). Task axes are translations of the tool link's origin along the root frame's
// x, y or z, or rotations of the tool link about them (rx, ry, rz). Every refusal is an hc::SpecError naming the URDF element and what to change.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "linalg.hpp"

namespace KDL {
class Chain;
}

namespace hc::robot {

struct Joint {
    std::string name, type;  // "revolute", "continuous" or "prismatic"
    double lower = 0, upper = 0;        // position limits (rad or m); continuous: -inf, inf
    double velocity = 0, effort = 0;    // rad/s or m/s, N m or N (URDF <limit>)
};

struct Robot {
    std::string name;         // <robot name="...">
    std::string path;         // the file (messages)
    std::string sha256;       // of its text
    std::string base_link, tool_link;
    std::vector<Joint> joints;  // moving joints, base to tool
    std::shared_ptr<const KDL::Chain> chain;
};

// Reads and checks the description (a regular file of at most 1 MiB, read once): tool_link on the
// chain from the root link; every joint on it revolute, continuous, prismatic or fixed; every link
// after the first moving joint with an <inertial> of positive mass and a positive definite
// inertia tensor; every moving joint with positive velocity and effort limits.
Robot load_robot(const std::string& urdf_path, const std::string& tool_link);

// Task axis names: "x", "y", "z" (translation of the tool origin along the root frame's axis,
// rows 0..2) and "rx", "ry", "rz" (rotation of the tool link about it: the angular rows 3..5).
// Returns the row of the 6-row KDL Jacobian, or -1 for an unknown name.
int task_row(const std::string& axis);

struct Pose {
    Mat jacobian;  // m x n: the task rows of J(q)
    Mat mass;      // n x n: M(q)
    Mat lambda;    // m x m: (J M^-1 J^T)^-1
    Vec gravity_n_m;  // n: the joint torques that hold the arm against gravity, 9.81 m/s^2 along the root's -z
    double jacobian_condition = 0;  // sigma_max(J) / sigma_min(J)
};

// J, M and Lambda at q (q.size() == joints) for the task axes (rows of task_row). Throws
// SpecError [singular_jacobian] when cond(J) > max_condition, [wrong_dimension] when the axes and
// joints do not match (a redundant or an under-actuated arm).
Pose at_pose(const Robot& robot, const std::vector<double>& q, const std::vector<std::string>& task_axes,
             double max_condition);

}  // namespace hc::robot
