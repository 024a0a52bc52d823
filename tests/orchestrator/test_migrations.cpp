#include <gtest/gtest.h>

#include "db/migrations.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

using test::TempDir;

TEST(Migrations, FromEmptyReachLatestVersion) {
  TempDir dir;
  Db db(dir / "x.db");
  EXPECT_EQ(schema_version(db), 0);
  migrate(db);
  EXPECT_EQ(schema_version(db), latest_schema_version());
  EXPECT_GE(latest_schema_version(), 2);
  for (const char* t :
       {"studies", "stages", "histories", "jobs", "job_uses", "attempts", "events", "results",
        "distributions", "measurements", "bisections", "bisection_probes", "fits", "builds",
        "sessions", "v_status", "v_results", "v_phi_c", "v_table"}) {
    Statement q(db, "SELECT 1 FROM sqlite_master WHERE name=?");
    q.bind(1, t);
    EXPECT_TRUE(q.step()) << t;
  }
  Statement rows(db, "SELECT COUNT(*) FROM schema_migrations");
  rows.step();
  EXPECT_EQ(rows.int64(0), static_cast<std::int64_t>(embedded_migrations().size()));
}

TEST(Migrations, SecondRunIsANoOp) {
  TempDir dir;
  {
    Db db(dir / "x.db");
    migrate(db);
  }
  Db db(dir / "x.db");
  migrate(db);
  Statement rows(db, "SELECT COUNT(*) FROM schema_migrations");
  rows.step();
  EXPECT_EQ(rows.int64(0), static_cast<std::int64_t>(embedded_migrations().size()));
}

TEST(Migrations, StepwiseUpgradeFromAnOlderSchema) {
  TempDir dir;
  Db db(dir / "x.db");
  std::vector<Migration> first = {embedded_migrations().front()};
  migrate(db, first);
  EXPECT_EQ(schema_version(db), first.front().version);
  migrate(db);
  EXPECT_EQ(schema_version(db), latest_schema_version());
}

TEST(Migrations, NewerDatabaseIsRefused) {
  TempDir dir;
  Db db(dir / "x.db");
  migrate(db);
  db.exec(
      "INSERT INTO schema_migrations(version, name, checksum) VALUES (999, '999_future.sql', 'x')");
  try {
    migrate(db);
    FAIL() << "expected a refusal";
  } catch (const DbError& e) {
    EXPECT_NE(std::string(e.what()).find("999"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST(Migrations, FailedMigrationLeavesNothingBehind) {
  TempDir dir;
  Db db(dir / "x.db");
  std::vector<Migration> bad = {{1, "001_bad.sql", "CREATE TABLE a(x); THIS IS NOT SQL;"}};
  EXPECT_THROW(migrate(db, bad), DbError);
  EXPECT_EQ(schema_version(db), 0);
  Statement q(db, "SELECT 1 FROM sqlite_master WHERE name='a'");
  EXPECT_FALSE(q.step());
}

TEST(Database, WalForeignKeysAndAppendOnlyEvents) {
  TempDir dir;
  Db db(dir / "x.db");
  migrate(db);
  Statement wal(db, "PRAGMA journal_mode");
  wal.step();
  EXPECT_EQ(wal.text(0), "wal");
  Statement fk(db, "PRAGMA foreign_keys");
  fk.step();
  EXPECT_EQ(fk.int64(0), 1);
  EXPECT_THROW(db.exec("INSERT INTO job_uses(job_id, stage_id, role) VALUES (42, 42, 'grid')"),
               DbError);
  db.exec("INSERT INTO events(at, kind) VALUES ('now', 'test')");
  EXPECT_THROW(db.exec("UPDATE events SET kind='x'"), DbError);
  EXPECT_THROW(db.exec("DELETE FROM events"), DbError);
}

TEST(Database, TransactionRollsBackUnlessCommitted) {
  TempDir dir;
  Db db(dir / "x.db");
  db.exec("CREATE TABLE t(x)");
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (1)");
  }
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (2)");
    tx.commit();
  }
  Statement q(db, "SELECT group_concat(x) FROM t");
  q.step();
  EXPECT_EQ(q.text(0), "2");
}

TEST(Database, ReaderDuringWriteDoesNotBreakIt) {
  TempDir dir;
  Db writer(dir / "x.db");
  migrate(writer);
  Db reader(dir / "x.db");
  Transaction tx(writer);
  writer.exec("INSERT INTO events(at, kind) VALUES ('now', 'a')");
  Statement r(reader, "SELECT COUNT(*) FROM events");  // WAL: sees the last commit
  ASSERT_TRUE(r.step());
  EXPECT_EQ(r.int64(0), 0);
  tx.commit();
}

}  // namespace
}  // namespace jamlab::orch
