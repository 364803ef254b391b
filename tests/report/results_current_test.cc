// docs/results.md is of the tree it is in (issue 32): generated with this model version and
// from the cases the plan lists as they are now. A change that moves a result, or that edits a
// seed case, fails here until `tcopt report --out docs` is run again.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "common/case/case_file.h"
#include "evaluation/job_evaluator.h"
#include "proto/case_hash.h"
#include "report/report_plan.h"
#include "tests/support/run_command.h"

namespace tcopt::coordinator::report {
namespace {

using test_support::source_path;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The value of the provenance line "- KEY: VALUE".
std::string provenance(const std::string& text, const std::string& key) {
  const std::string prefix = "\n- " + key + ": ";
  const auto at = text.find(prefix);
  if (at == std::string::npos) return "";
  const auto begin = at + prefix.size();
  return text.substr(begin, text.find('\n', begin) - begin);
}

TEST(ResultsCurrent, TheReportIsOfThisModelVersion) {
  const std::string text = read_text(source_path("docs/results.md"));
  EXPECT_EQ(provenance(text, "model version (the service's job evaluator)"),
            evaluation::make_job_evaluator()->model_version())
      << "docs/results.md was generated with another model: run tcopt report --out docs";
}

TEST(ResultsCurrent, TheReportIsOfThePlansCasesAsTheyAreNow) {
  const std::string text = read_text(source_path("docs/results.md"));
  const std::string hashes = provenance(text, "case hashes");
  ASSERT_FALSE(hashes.empty()) << "docs/results.md names no case hashes";
  const ReportPlan plan = load_report_plan(source_path("cases/seed/report.json"));
  const auto expect = [&](const std::string& name, const nlohmann::json& content) {
    const std::string entry = "`" + name + "` " + proto::case_hash(content);
    EXPECT_NE(hashes.find(entry), std::string::npos)
        << name << " changed since docs/results.md was generated: run tcopt report --out docs";
  };
  for (const PlannedCase& pc : plan.cases) expect(pc.name, pc.content);
  for (const ConditionStudyPlan& study : plan.condition_studies) expect(study.name, study.content);
}

}  // namespace
}  // namespace tcopt::coordinator::report
