// job_store_executors.cc: the store's part of running jobs elsewhere than on the daemon's
// worker pool (the Slurm executor): Slurm ids, nodes, starts that keep imported samples.
#include "server/job_store.h"
#include "version/version.h"

namespace magfilt {

int JobStore::adopt_queued(const std::string& executor) {
  std::lock_guard lk(mu_);
  db::Tx tx(db_);
  auto& st = db_.prepare(
      "UPDATE jobs SET executor = ?1 WHERE state = ?2 AND slurm_job_id = '' AND "
      "executor <> ?1 AND executor <> 'import'");
  st.bind(1, executor).bind(2, int64_t(v1::QUEUED)).run();
  int n = db_.changes();
  tx.commit();
  return n;
}

std::vector<v1::Job> JobStore::active_jobs(const std::string& executor) {
  auto r = reader();
  auto& st = r->prepare(std::string("SELECT ") + kJobCols +
                        " FROM jobs WHERE (state = ?1 OR state = ?2) AND executor = ?3 "
                        "ORDER BY n");
  st.bind(1, int64_t(v1::QUEUED)).bind(2, int64_t(v1::RUNNING)).bind(3, executor);
  std::vector<v1::Job> out;
  GetOptions opts{.scene = false, .result = false, .latest = false};
  while (st.step()) out.push_back(job_from_row(st, opts));
  st.reset();
  return out;
}

bool JobStore::set_slurm_id(const std::string& id, const std::string& slurm_job_id) {
  std::lock_guard lk(mu_);
  db::Tx tx(db_);
  auto& st = db_.prepare("UPDATE jobs SET slurm_job_id = ?1 WHERE id = ?2 AND state = ?3");
  st.bind(1, slurm_job_id).bind(2, id).bind(3, int64_t(v1::QUEUED)).run();
  bool ok = db_.changes() == 1;
  tx.commit();
  return ok;
}

bool JobStore::mark_started(const std::string& id, int64_t start_us, const std::string& node) {
  std::lock_guard lk(mu_);
  db::Tx tx(db_);
  auto& st = db_.prepare(
      "UPDATE jobs SET state = ?1, start_us = ?2, end_us = NULL, error = '', node = ?3, "
      "attempts = attempts + 1, code_version = ?4 WHERE id = ?5 AND state = ?6");
  st.bind(1, int64_t(v1::RUNNING)).bind(2, start_us).bind(3, node);
  // magfilt-sim of this build runs the job (the daemon passes its own directory's)
  st.bind(4, std::string(build_version())).bind(5, id).bind(6, int64_t(v1::QUEUED));
  st.run();
  bool ok = db_.changes() == 1;
  tx.commit();
  return ok;
}

void JobStore::set_node(const std::string& id, const std::string& node) {
  std::lock_guard lk(mu_);
  db::Tx tx(db_);
  auto& st = db_.prepare("UPDATE jobs SET node = ?1 WHERE id = ?2 AND (state = ?3 OR state = ?4)");
  st.bind(1, node).bind(2, id).bind(3, int64_t(v1::QUEUED)).bind(4, int64_t(v1::RUNNING)).run();
  tx.commit();
}

bool JobStore::request_cancel_active(const std::string& id) {
  std::lock_guard lk(mu_);
  db::Tx tx(db_);
  auto& st = db_.prepare(
      "UPDATE jobs SET cancel_requested = 1 WHERE id = ?1 AND (state = ?2 OR state = ?3)");
  st.bind(1, id).bind(2, int64_t(v1::QUEUED)).bind(3, int64_t(v1::RUNNING)).run();
  bool ok = db_.changes() == 1;
  tx.commit();
  return ok;
}

bool JobStore::cancel_requested(const std::string& id) {
  auto r = reader();
  auto& st = r->prepare("SELECT cancel_requested FROM jobs WHERE id = ?1");
  st.bind(1, id);
  bool v = st.step() && st.col_int(0) != 0;
  st.reset();
  return v;
}

}  // namespace magfilt
