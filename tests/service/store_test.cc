// store_test.cc: the SQLite job store: migrations, state transitions, sample batches,
// re-queue of jobs a dead daemon left RUNNING.
#include <sqlite3.h>

#include <cmath>
#include <limits>

#include <filesystem>

#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include "server/job_store.h"
#include "server/store_schema.h"
#include "test_util.h"

namespace magfilt {
namespace {

v1::Sample sample(int64_t seq) {
  v1::Sample s;
  s.set_seq(seq);
  s.set_t_s(1e-3 * double(seq));
  s.set_step(10 * seq);
  s.set_cake_height_m(1e-6 * double(seq));
  s.set_cake_particles(seq);
  return s;
}

// a second connection, to look at the file the way sqlite3(1) would.
std::string pragma(const std::string& path, const std::string& name) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA " + name).c_str(), -1, &st, nullptr);
  std::string out;
  if (sqlite3_step(st) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TEST(Store, MigratesFromEmptyAndReopens) {
  TempDir dir;
  std::string path = dir.path() + "/m.db";
  {
    JobStore store(path);
    EXPECT_EQ(store.schema_version(), JobStore::kSchemaVersion);
    EXPECT_EQ(latest_schema_version(), JobStore::kSchemaVersion);
    store.insert_job(new_job("00000000000000aa"), "{}");
  }
  EXPECT_EQ(pragma(path, "user_version"), std::to_string(JobStore::kSchemaVersion));
  EXPECT_EQ(pragma(path, "journal_mode"), "wal");
  // reopening an up-to-date database keeps its rows.
  JobStore again(path);
  EXPECT_EQ(again.schema_version(), JobStore::kSchemaVersion);
  ASSERT_TRUE(again.get_job("00000000000000aa").has_value());
  EXPECT_EQ(again.get_job("00000000000000aa")->state(), v1::QUEUED);
}

TEST(Store, RefusesNewerSchema) {
  TempDir dir;
  std::string path = dir.path() + "/new.db";
  {
    db::Db raw(path);
    raw.exec("PRAGMA user_version = 99");
  }
  EXPECT_THROW(JobStore{path}, db::DbError);
}

// the record tables must hold every Sample and Particle field (columns come from job.proto):
// a schema without one is refused on open, naming the column.
TEST(Store, RefusesATableMissingARecordColumn) {
  TempDir dir;
  std::string path = dir.path() + "/cols.db";
  { JobStore store(path); }
  {
    db::Db raw(path);
    raw.exec("ALTER TABLE samples DROP COLUMN pressure_pa");
  }
  try {
    JobStore again(path);
    FAIL() << "expected DbError";
  } catch (const db::DbError& e) {
    EXPECT_NE(std::string(e.what()).find("pressure_pa"), std::string::npos) << e.what();
  }
}

TEST(Store, SamplesBatchedAndReadBackInOrder) {
  TempDir dir;
  JobStore store(dir.path() + "/s.db");
  store.insert_job(new_job("00000000000000b1"), "{}");
  ASSERT_TRUE(store.mark_running("00000000000000b1", now_us()));
  // three batches, the middle one written in reverse order.
  std::vector<v1::Sample> a, b, c;
  for (int i = 1; i <= 64; ++i) a.push_back(sample(i));
  for (int i = 100; i >= 65; --i) b.push_back(sample(i));
  for (int i = 101; i <= 130; ++i) c.push_back(sample(i));
  store.append_samples("00000000000000b1", a);
  store.append_samples("00000000000000b1", b);
  store.append_samples("00000000000000b1", c);
  auto all = store.samples("00000000000000b1", 1, 1000);
  ASSERT_EQ(all.size(), 130u);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].seq(), int64_t(i + 1));
    EXPECT_DOUBLE_EQ(all[i].t_s(), 1e-3 * double(i + 1));
    EXPECT_EQ(all[i].cake_particles(), int64_t(i + 1));
  }
  auto mid = store.samples("00000000000000b1", 60, 10);
  ASSERT_EQ(mid.size(), 10u);
  EXPECT_EQ(mid.front().seq(), 60);
  EXPECT_EQ(mid.back().seq(), 69);
  EXPECT_EQ(store.max_seq("00000000000000b1"), 130);
  EXPECT_EQ(store.get_job("00000000000000b1")->latest().seq(), 130);
}

TEST(Store, RequeuesRunningJobsOnOpen) {
  TempDir dir;
  std::string path = dir.path() + "/r.db";
  {
    JobStore store(path);
    for (auto id : {"00000000000000c1", "00000000000000c2", "00000000000000c3"}) {
      store.insert_job(new_job(id), "{}");
    }
    ASSERT_TRUE(store.mark_running("00000000000000c1", now_us()));
    ASSERT_TRUE(store.mark_running("00000000000000c2", now_us()));
    store.append_samples("00000000000000c1", {sample(1), sample(2)});
    ASSERT_TRUE(store.request_cancel("00000000000000c2"));
    // the daemon dies here: c1 and c2 stay RUNNING in the file.
  }
  JobStore store(path);
  EXPECT_EQ(store.recovered_on_open(),
            (std::vector<std::string>{"00000000000000c1", "00000000000000c2"}));
  auto c1 = store.get_job("00000000000000c1");
  EXPECT_EQ(c1->state(), v1::QUEUED);
  EXPECT_FALSE(c1->has_start_time());
  // the interrupted attempt's samples are dropped; the rerun writes them again.
  EXPECT_TRUE(store.samples("00000000000000c1", 1, 10).empty());
  // a requested cancel is honoured instead of re-running.
  EXPECT_EQ(store.get_job("00000000000000c2")->state(), v1::CANCELLED);
  EXPECT_EQ(store.get_job("00000000000000c3")->state(), v1::QUEUED);
  EXPECT_EQ(store.queued_ids(), (std::vector<std::string>{"00000000000000c1", "00000000000000c3"}));
}

TEST(Store, TransitionsAreConditional) {
  TempDir dir;
  JobStore store(dir.path() + "/t.db");
  store.insert_job(new_job("00000000000000d1"), "{}");
  EXPECT_FALSE(store.request_cancel("00000000000000d1"));  // not running yet
  ASSERT_TRUE(store.mark_running("00000000000000d1", now_us()));
  EXPECT_FALSE(store.mark_running("00000000000000d1", now_us()));
  EXPECT_FALSE(store.cancel_if_queued("00000000000000d1", now_us()));
  v1::JobState st{};
  EXPECT_EQ(store.delete_job("00000000000000d1", &st), JobStore::DeleteOutcome::kNotFinal);
  EXPECT_EQ(st, v1::RUNNING);
  EXPECT_EQ(store.delete_job("ffffffffffffffff", &st), JobStore::DeleteOutcome::kNotFound);

  store.append_samples("00000000000000d1", {sample(1)});
  v1::Result r;
  r.set_stop_reason("end_time");
  r.set_structure_parameter(std::numeric_limits<double>::infinity());
  r.add_porosity_profile(0.4);
  std::vector<v1::Particle> ps(2);
  for (int i = 0; i < 2; ++i) {
    ps[i].set_id(i);
    ps[i].set_diameter_m((i + 1) * 1e-5);
    ps[i].set_x_m(6 * i + 1);
    ps[i].set_vz_m_per_s(6 * i + 6);
  }
  store.finish_job("00000000000000d1", v1::SUCCEEDED, "", &r, ps, now_us());
  auto job = store.get_job("00000000000000d1");
  EXPECT_EQ(job->state(), v1::SUCCEEDED);
  EXPECT_EQ(job->result().stop_reason(), "end_time");
  EXPECT_TRUE(std::isinf(job->result().structure_parameter()));
  auto back = store.particles("00000000000000d1");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].SerializeAsString(), ps[1].SerializeAsString());
  EXPECT_DOUBLE_EQ(back[1].diameter_m(), 2e-5);
  EXPECT_DOUBLE_EQ(back[1].vz_m_per_s(), 12);

  // delete cascades to samples, result and particles.
  EXPECT_EQ(store.delete_job("00000000000000d1", &st), JobStore::DeleteOutcome::kDeleted);
  EXPECT_FALSE(store.get_job("00000000000000d1").has_value());
  EXPECT_TRUE(store.samples("00000000000000d1", 1, 10).empty());
  EXPECT_TRUE(store.particles("00000000000000d1").empty());
}

TEST(Store, ListsNewestFirstInPages) {
  TempDir dir;
  JobStore store(dir.path() + "/p.db");
  for (int i = 0; i < 7; ++i)
    store.insert_job(new_job("00000000000000e" + std::to_string(i)), "{}");
  ASSERT_TRUE(store.mark_running("00000000000000e3", now_us()));
  std::vector<std::string> seen;
  int64_t key = 0;
  int pages = 0;
  do {
    auto page = store.list_jobs(3, key, v1::JOB_STATE_UNSPECIFIED);
    for (auto& j : page.jobs) seen.push_back(j.id());
    key = page.next_key;
    ++pages;
  } while (key != 0);
  EXPECT_EQ(pages, 3);
  ASSERT_EQ(seen.size(), 7u);
  EXPECT_EQ(seen.front(), "00000000000000e6");
  EXPECT_EQ(seen.back(), "00000000000000e0");
  auto running = store.list_jobs(50, 0, v1::RUNNING);
  ASSERT_EQ(running.jobs.size(), 1u);
  EXPECT_EQ(running.jobs[0].id(), "00000000000000e3");
  EXPECT_FALSE(running.jobs[0].has_scene());
}

}  // namespace
}  // namespace magfilt
