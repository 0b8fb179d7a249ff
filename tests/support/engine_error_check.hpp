#pragma once
// One check for a call that must throw EngineError: its code, and a message holding `needle`.
#include <gtest/gtest.h>

#include <string>

#include "engine/core/engine_error.hpp"

namespace drift::test {

template <class F>
void expect_engine_error(F&& call, ErrorCode code, const std::string& needle) {
  try {
    call();
    ADD_FAILURE() << "no error, where one holding '" << needle << "' was expected";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), code);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace drift::test
