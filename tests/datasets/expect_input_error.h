#pragma once
// Asserting the InputError a dataset reader throws: file, line, field and problem.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "euroc_fixture.h"
#include "ssf/datasets/euroc.h"
#include "ssf/core/input_error.h"

namespace ssf::test {

/// Runs `read` and returns the InputError it throws (fails the test when none).
inline InputError captureInputError(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected ssf::InputError";
  return InputError("", -1, "", "none thrown");
}

/// Reading the fixture's folder fails at `file`:`line`, `field`, with `problem_part` in the text.
inline void expectReadError(const EurocFixture& fixture, const std::filesystem::path& file, std::int64_t line,
                            const std::string& field, const std::string& problem_part) {
  const InputError e = captureInputError([&] { readEurocAsl(fixture.root); });
  EXPECT_EQ(std::filesystem::path(e.file()), file) << e.what();
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.field(), field) << e.what();
  EXPECT_NE(e.problem().find(problem_part), std::string::npos) << e.what();
}

}  // namespace ssf::test
