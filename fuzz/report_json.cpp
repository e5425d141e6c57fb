// Fuzz target: the report.json reader of `validate --compare` (sphlab::report::report_from_json)
// and the comparison it feeds. A text is a report, or is refused with a std::runtime_error whose
// message fits on one line; a report that was accepted is compared with itself and written and
// read back, which must succeed.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "validate/report/compare.hpp"
#include "validate/report/json_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sphlab;
  const std::string text(reinterpret_cast<const char*>(data), size);
  report::Report old;
  try {
    old = report::report_from_json(text);
  } catch (const std::runtime_error& error) {
    fuzz::expect_clear_message(error.what());
    return 0;
  }
  report::compare_reports(old, old);
  try {
    report::report_from_json(report::report_json(old));
  } catch (const std::runtime_error& error) {
    fuzz::finding(std::string("an accepted report does not read back once written: ") +
                  error.what());
  }
  return 0;
}
