// test_support.h: small helpers the physics tests share for inline scenes.
#pragma once

#include <cstdio>
#include <string>

#include "core/api.h"

namespace magfilt::testing {

// exact decimal of a double for inline JSON (std::to_string keeps only 6 decimals).
inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// a sink that drops the samples.
struct Quiet : RunSink {
  void on_sample(const v1::Sample&) override {}
};

}  // namespace magfilt::testing
