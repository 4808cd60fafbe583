// state_space.hpp: the state-space type every codegen stage passes around.
//
//   continuous (ts == 0):  x' = A x + B u,        y = C x + D u
//   discrete   (ts  > 0):  x[k+1] = A x[k] + B u, y = C x + D u,  step ts seconds
//
// Plain data; operations (series, parallel, feedback, LFT, minimal realization, frequency
// response, norms) live in their own files beside this one.
#pragma once

#include <Eigen/Dense>

namespace hc {

struct StateSpace {
    Eigen::MatrixXd A, B, C, D;
    double ts = 0.0;  // 0: continuous; > 0: discrete with this step in seconds

    Eigen::Index nx() const { return A.rows(); }
    Eigen::Index nu() const { return B.cols(); }
    Eigen::Index ny() const { return C.rows(); }
    bool is_discrete() const { return ts > 0.0; }
};

}  // namespace hc
