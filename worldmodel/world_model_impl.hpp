#pragma once
// Internal: what world_model.cpp (writes) and world_model_read.cpp (reads)
// share. Not part of the public API.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "worldmodel/sqlite.hpp"
#include "worldmodel/storage_failure.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {

/// Drops what `policy` does not keep after a look of `container` was
/// stored at `now`, inside the caller's write transaction; at most a batch
/// per call (retention.cpp), so that a store never stalls on a backlog. The
/// number of looks dropped.
std::int64_t applyRetention(sql::Connection& db, const RetentionPolicy& policy, const std::string& container,
                            double now);

struct WorldModel::Impl {
  Impl(const std::string& path, const WorldModelOptions& options);

  sql::Connection db;
  WorldClock clock;
  bool readOnly;
  RetentionPolicy retention;
  std::string classFolder;
  std::optional<std::vector<ClassModel>> classes;  ///< read at the first ask

  double now() const { return clock(); }

  /// Runs `work` in one write transaction. A StorageFailure is re-thrown
  /// saying which operation it was and that none of it was stored.
  template <class Work>
  auto write(const char* doing, Work&& work) {
    if (readOnly)
      throw StorageFailure("world model '" + db.path() + "' was opened read-only: " + doing +
                           " is not possible");
    try {
      sql::Transaction transaction(db, sql::Transaction::Kind::Write);
      auto result = work();
      transaction.commit();
      return result;
    } catch (const StorageFailure& failure) {
      throw StorageFailure(std::string(doing) + " failed, nothing of it was stored: " +
                           failure.what());
    }
  }

  /// Runs `work` in one read transaction: one consistent snapshot.
  template <class Work>
  auto read(Work&& work) {
    sql::Transaction transaction(db, sql::Transaction::Kind::Read);
    auto result = work();
    transaction.commit();
    return result;
  }
};

}  // namespace fv
