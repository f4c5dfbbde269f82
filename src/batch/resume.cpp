#include "batch/resume.hpp"

#include <set>

#include "io/input_error.hpp"
#include "io/provenance.hpp"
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

std::string RevisionsText(const std::map<std::string, std::int64_t>& counts) {
  std::string s;
  for (const auto& [revision, n] : counts) {
    s += (s.empty() ? "" : ", ") + (revision.empty() ? std::string("not recorded") : revision) +
         " (" + std::to_string(n) + (n == 1 ? " case)" : " cases)");
  }
  return s;
}

ResumePlan ResumeStudy(ResultsDb& db,
                       const Study& st,
                       const std::string& db_name,
                       const std::string& study_file,
                       const ResumeOptions& options) {
  ResumePlan plan;
  plan.record = MakeStudyRecord(st, study_file);
  if (const auto stored = db.ReadStudy()) {
    if (stored->hash != st.hash) {
      throw io::InputError(db_name + " holds the results of study '" + stored->name + "' (" +
                           std::to_string(stored->case_count) + " cases, hash " + stored->hash +
                           ", from " + stored->study_file + "), not of this study '" + st.name +
                           "' (" + std::to_string(st.cases.size()) + " cases, hash " + st.hash +
                           "): its cases or settings differ; " + options.remedy);
    }
    if (stored->pmbc_version != PMBC_VERSION) {
      throw io::InputError(db_name + " was made by pmbc " + stored->pmbc_version +
                           ", this is pmbc " PMBC_VERSION
                           "; results of two versions are not mixed: " +
                           options.remedy);
    }
    plan.revisions = db.RevisionCounts();
    const std::string mine(io::Revision());
    const bool mixed =
        !plan.revisions.empty() && (plan.revisions.size() > 1 || !plan.revisions.count(mine));
    if (mixed && !options.allow_mixed_revisions) {
      throw io::InputError(db_name + " holds results computed by code revision " +
                           RevisionsText(plan.revisions) + ", this pmbc is revision " + mine +
                           "; results of two revisions are not mixed unless you give " +
                           options.allow_mixed + " (the rows keep their revisions); or " +
                           options.remedy);
    }
  } else {
    db.WriteStudy(plan.record);
  }
  db.AddRevisionColumn();  // a version 1 db: checked above, so it may change now
  if (options.retry_failed) plan.retried = db.DeleteFailed();
  const std::set<std::string> have = db.CaseIds();
  for (const StudyCase& c : st.cases) {
    if (!have.count(c.id)) plan.todo.push_back(&c);
  }
  return plan;
}

}  // namespace pmbc::batch
