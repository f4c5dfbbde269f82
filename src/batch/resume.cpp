#include "batch/resume.hpp"

#include <cstdint>
#include <set>

#include "io/input_error.hpp"
#include "io/version.hpp"

namespace pmbc::batch {

StudyRecord MakeStudyRecord(const Study& st, const std::string& study_file) {
  return StudyRecord{.name = st.name,
                     .hash = st.hash,
                     .pmbc_version = PMBC_VERSION,
                     .case_count = static_cast<std::int64_t>(st.cases.size()),
                     .design = st.Design().dump(),
                     .study_file = study_file,
                     .study_text = st.text};
}

ResumePlan ResumeStudy(ResultsDb& db,
                       const Study& st,
                       const std::string& db_name,
                       const std::string& study_file,
                       bool retry_failed,
                       std::string_view remedy) {
  ResumePlan plan;
  plan.record = MakeStudyRecord(st, study_file);
  if (const auto stored = db.ReadStudy()) {
    if (stored->hash != st.hash) {
      throw io::InputError(db_name + " holds the results of study '" + stored->name + "' (" +
                           std::to_string(stored->case_count) + " cases, hash " + stored->hash +
                           ", from " + stored->study_file + "), not of this study '" + st.name +
                           "' (" + std::to_string(st.cases.size()) + " cases, hash " + st.hash +
                           "): its cases or settings differ; " + std::string(remedy));
    }
    if (stored->pmbc_version != PMBC_VERSION) {
      throw io::InputError(db_name + " was made by pmbc " + stored->pmbc_version +
                           ", this is pmbc " PMBC_VERSION
                           "; results of two versions are not mixed: " +
                           std::string(remedy));
    }
  } else {
    db.WriteStudy(plan.record);
  }
  if (retry_failed) plan.retried = db.DeleteFailed();
  const std::set<std::string> have = db.CaseIds();
  for (const StudyCase& c : st.cases) {
    if (!have.count(c.id)) plan.todo.push_back(&c);
  }
  return plan;
}

}  // namespace pmbc::batch
