#pragma once
// A control block's bad parameter must be refused with its own exception naming the parameter
// ("K_B = -1 ..."): the parameters `base` spoiled by `spoil` (tests).

#include <gtest/gtest.h>
#include <string>

namespace flexdyn::test {

template <class Block, class Error, class Parameters>
void expectRejected(const Parameters& base, void (*spoil)(Parameters&), const char* name) {
  Parameters p = base;
  spoil(p);
  try {
    Block block(p);
    ADD_FAILURE() << name << " accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(std::string(name) + " ="), std::string::npos) << e.what();
  }
}

} // namespace flexdyn::test
