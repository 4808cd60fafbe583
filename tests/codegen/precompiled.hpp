// precompiled.hpp: what the codegen test suites (tests/codegen/test_*.cpp) read from outside the
// tree, compiled once per build tree (the top-level Makefile's use_pch;
// codegen/implementation.mk names the sources): the codegen sources' list and GoogleTest (about
// 2.5 s of parsing per suite). A build-time cache, not an interface: each suite still includes
// what it uses.
#ifndef HC_TESTS_CODEGEN_PRECOMPILED_HPP
#define HC_TESTS_CODEGEN_PRECOMPILED_HPP

#include "codegen/lib/precompiled.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#endif
