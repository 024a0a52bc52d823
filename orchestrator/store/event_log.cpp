#include "store/store.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

void Store::event(const std::string& kind, const nlohmann::json& detail, const EventRefs& refs) {
  Statement(db_,
            "INSERT INTO events(at, session_id, kind, study_id, job_id, attempt_id, bisection_id,"
            " detail) VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, now_iso())
      .bind(2, session_)
      .bind(3, kind)
      .bind(4, refs.study)
      .bind(5, refs.job)
      .bind(6, refs.attempt)
      .bind(7, refs.bisection)
      .bind(8, detail.dump())
      .run();
}

}  // namespace jamlab::orch
