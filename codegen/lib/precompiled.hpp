// precompiled.hpp: the third-party and standard headers that most codegen sources read, compiled
// once per build tree (the top-level Makefile's use_pch; codegen/implementation.mk names the
// sources). Every codegen source is compiled as if it began with `#include` of this file, and
// still includes what it uses itself: this list is a build-time cache, not an interface.
// A header belongs here when many sources read it and it costs parse time: Eigen's dense
// modules (about 2 s per source, gcc -O2 and clang -O1), the standard library's common ones.
// Every source using this file recompiles when it changes.
#ifndef HC_CODEGEN_PRECOMPILED_HPP
#define HC_CODEGEN_PRECOMPILED_HPP

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#endif
