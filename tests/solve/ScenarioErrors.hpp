#pragma once
// The scenario tests' check of a ScenarioError: the file, the key, the line and column of a
// text's first occurrence, a fragment of the message, and what() = "file:line:column: ...".

#include "solve/Scenario.hpp"

#include <functional>
#include <gtest/gtest.h>
#include <string>

namespace flexdyn::test {

/// `text` with the first `from` replaced by `to` (a test failure if there is none).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? text : text.replace(p, from.size(), to);
}

/// Runs `read` (which reads `text` as `file`); expects a ScenarioError at the first character of
/// the first occurrence of `at` in `text`, for `key`, with `message` in it.
inline void expectScenarioError(const std::function<void()>& read, const std::string& text,
                                const std::string& file, const std::string& key,
                                const std::string& at, const std::string& message) {
  int line = 1, column = 1;
  const auto p = text.find(at);
  ASSERT_NE(p, std::string::npos) << at;
  for (std::size_t i = 0; i < p; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  try {
    read();
    ADD_FAILURE() << "no error for " << key;
  } catch (const solve::ScenarioError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(e.message().find(message), std::string::npos) << e.what();
    const std::string prefix =
        file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

} // namespace flexdyn::test
