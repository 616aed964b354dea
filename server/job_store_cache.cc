// job_store_cache.cc: the result cache. A job whose canonical scene (seed included) and
// code version equal those of a job computed before is stored as a copy of it: result,
// samples and particles, SUCCEEDED at once, with cached_from naming the original.
#include <google/protobuf/util/time_util.h>

#include "io/proto_json.h"
#include "io/scene_json.h"
#include "server/job_store.h"
#include "server/record_columns.h"

namespace magfilt {

namespace {
// the original of a cache hit: computed here (not copied, not imported from a run whose
// build the daemon cannot vouch for), oldest first.
constexpr const char* kFindSource =
    "SELECT id FROM jobs WHERE scene_hash = ?1 AND code_version = ?2 AND state = ?3 AND "
    "cached_from = '' AND executor <> 'import' AND id IN (SELECT job_id FROM results) "
    "ORDER BY n LIMIT 1";
}  // namespace

std::string JobStore::find_cached(const std::string& scene_hash, const std::string& code_version) {
  auto r = reader();
  auto& st = r->prepare(kFindSource);
  st.bind(1, scene_hash).bind(2, code_version).bind(3, int64_t(v1::SUCCEEDED));
  std::string id = st.step() ? st.col_text(0) : "";
  st.reset();
  return id;
}

std::string JobStore::insert_cached(const v1::Job& job, const std::string& scene_json,
                                    const std::string& request_id, const std::string& request_hash,
                                    std::optional<std::pair<std::string, std::string>>* existing) {
  std::lock_guard lk(mu_);
  db::Tx tx(db_);
  if (!request_id.empty()) {
    // a retry that raced the first request past find_request: that request's job
    auto& seen =
        db_.prepare("SELECT id, request_hash FROM jobs WHERE owner = ?1 AND request_id = ?2");
    seen.bind(1, job.owner()).bind(2, request_id);
    if (seen.step()) {
      if (existing) *existing = std::make_pair(seen.col_text(0), seen.col_text(1));
      seen.reset();
      return "";
    }
    seen.reset();
  }
  auto& st = db_.prepare(kFindSource);
  st.bind(1, job.scene_hash()).bind(2, job.code_version()).bind(3, int64_t(v1::SUCCEEDED));
  std::string from = st.step() ? st.col_text(0) : "";
  st.reset();
  if (from.empty() || !insert_cached_locked(job, scene_json, from)) return "";
  if (!request_id.empty())
    db_.prepare("UPDATE jobs SET request_id = ?1, request_hash = ?2 WHERE id = ?3")
        .bind(1, request_id)
        .bind(2, request_hash)
        .bind(3, job.id())
        .run();
  tx.commit();
  return from;
}

bool JobStore::insert_cached_locked(const v1::Job& job, const std::string& scene_json,
                                    const std::string& from) {
  auto& exists = db_.prepare("SELECT state FROM jobs WHERE id = ?1");
  exists.bind(1, from);
  const bool found = exists.step() && exists.col_int(0) == int64_t(v1::SUCCEEDED);
  exists.reset();
  if (!found) return false;
  insert_locked(job, scene_json);
  const int64_t now = now_us();
  db_.prepare(
         "UPDATE jobs SET state = ?1, start_us = ?2, end_us = ?2, cached_from = ?3, node = "
         "(SELECT node FROM jobs WHERE id = ?3) WHERE id = ?4")
      .bind(1, int64_t(v1::SUCCEEDED))
      .bind(2, now)
      .bind(3, from)
      .bind(4, job.id())
      .run();
  static const std::string samples = db::column_list(*v1::Sample::descriptor());
  static const std::string particles = db::column_list(*v1::Particle::descriptor());
  db_.prepare("INSERT INTO samples (job_id, " + samples + ") SELECT ?1, " + samples +
              " FROM samples WHERE job_id = ?2")
      .bind(1, job.id())
      .bind(2, from)
      .run();
  db_.prepare(
         "INSERT INTO results (job_id, result_json) SELECT ?1, result_json FROM results "
         "WHERE job_id = ?2")
      .bind(1, job.id())
      .bind(2, from)
      .run();
  db_.prepare("INSERT INTO particles (job_id, " + particles + ") SELECT ?1, " + particles +
              " FROM particles WHERE job_id = ?2")
      .bind(1, job.id())
      .bind(2, from)
      .run();
  return true;
}

std::vector<v1::Result> JobStore::recent_results(int limit) {
  auto r = reader();
  auto& st = r->prepare(
      "SELECT r.result_json FROM jobs j JOIN results r ON r.job_id = j.id WHERE j.state = ?1 "
      "AND j.cached_from = '' AND j.executor <> 'import' ORDER BY j.n DESC LIMIT ?2");
  st.bind(1, int64_t(v1::SUCCEEDED)).bind(2, int64_t(limit));
  std::vector<std::string> rows;
  while (st.step()) rows.push_back(st.col_text(0));
  st.reset();
  std::vector<v1::Result> out;
  for (const auto& json : rows) {
    v1::Result res;
    try {
      io::from_json(json, &res, "result");
    } catch (const std::invalid_argument&) {
      continue;  // an unreadable stored result calibrates nothing
    }
    out.push_back(std::move(res));
  }
  return out;
}

std::optional<v1::Scene> JobStore::scene_of(const std::string& id) {
  auto r = reader();
  auto& st = r->prepare("SELECT scene_json FROM jobs WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  std::string json = st.col_text(0);
  st.reset();
  return io::scene_from_json(json);
}

}  // namespace magfilt
