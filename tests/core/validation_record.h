// validation_record.h: a physics test states its analytic reference, its measured value
// and its tolerance here; when MAGFILT_VALIDATION_OUT names a file, each record is
// appended to it as one tab-separated line, and docs/make_validation.sh turns the
// lines into docs/validation.md. the record never decides the test: the EXPECT does.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace magfilt::testing {

// case_name: what is checked; reference / measured in the unit named by `unit`;
// tolerance: allowed |measured - reference| in the same unit (or relative when
// `relative`); source: where the reference comes from ("docs/physics.md §4.6: Hertz contact time").
inline void record_validation(const std::string& case_name, const std::string& source,
                              double reference, double measured, double tolerance, bool relative,
                              const std::string& unit) {
  const char* path = std::getenv("MAGFILT_VALIDATION_OUT");
  if (!path || !*path) return;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "?";
  const double err = relative ? std::abs(measured - reference) / std::abs(reference)
                              : std::abs(measured - reference);
  if (FILE* f = std::fopen(path, "a")) {
    std::fprintf(f, "%s\t%s\t%s\t%.9g\t%.9g\t%.3g\t%s\t%s\t%s\n", test.c_str(), case_name.c_str(),
                 source.c_str(), reference, measured, tolerance, relative ? "rel" : "abs",
                 unit.c_str(), err <= tolerance ? "pass" : "FAIL");
    std::fclose(f);
  }
}

}  // namespace magfilt::testing
