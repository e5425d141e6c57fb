#pragma once

// report.json: the report with every number and the data behind every chart, and the
// comparison with an earlier report; read back for --compare.
#include <filesystem>
#include <string>

#include "validate/report/compare.hpp"
#include "validate/report/report.hpp"

namespace sphlab::report {

// Non-finite numbers are written as null (JSON has no NaN) and read back as NaN.
std::string report_json(const Report& report, const ReportComparison& comparison = {});

// Throws std::runtime_error naming the problem when the text is not a report of this format and
// version: not JSON, another format or version, or a field the comparison needs missing or of the
// wrong type (the message names where, e.g. "cases[2].checks[0].value"). read_report reads only
// a regular file.
Report report_from_json(const std::string& text);
Report read_report(const std::filesystem::path& path);

}  // namespace sphlab::report
