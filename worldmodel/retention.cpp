// The World Model's retention (worldmodel/README.md, "Retention"): after
// each look is stored, the looks its policy does not keep go, with their
// frame, ROI, segmentation and objects, and events older than keep-days.
// Each question is one indexed step (schema version 6), so a store costs
// the same at a thousand looks and at a million.
#include <algorithm>
#include <string>
#include <vector>

#include "worldmodel/world_model_impl.hpp"

namespace fv {
namespace {

using sql::Statement;

/// At most this many looks (and ten times as many events) go per store: a
/// backlog (a policy made stricter, a file from before retention) drains
/// over the next stores instead of stalling one.
constexpr std::int64_t kBatch = 32;

constexpr double kSecondsPerDay = 86400.0;

std::vector<RowId> ids(Statement& rows) {
  std::vector<RowId> out;
  while (rows.step()) out.push_back(rows.int64(0));
  return out;
}

/// The newest look of the container is kept whatever its age or count.
constexpr const char* kNotNewestOfItsContainer =
    " AND l.id < (SELECT MAX(n.id) FROM looks n WHERE n.container = l.container)";

/// The oldest droppable looks of `container` past its newest `keep`.
std::vector<RowId> overCount(sql::Connection& db, const std::string& container, std::int64_t keep) {
  Statement count(db, "SELECT looks FROM container_looks WHERE container = ?1");
  if (!count.bindAll(container).step()) return {};
  const std::int64_t excess = count.int64(0) - keep;
  if (excess <= 0) return {};
  Statement rows(db, (std::string("SELECT l.id FROM looks l INDEXED BY looks_droppable_by_container "
                                  "WHERE l.container = ?1 AND l.kept = 0") +
                      kNotNewestOfItsContainer + " ORDER BY l.id LIMIT ?2")
                         .c_str());
  rows.bindAll(container, std::min(excess, kBatch));
  return ids(rows);
}

/// The oldest droppable looks of any container stored before `cutoff`.
std::vector<RowId> overAge(sql::Connection& db, double cutoff) {
  Statement rows(db, (std::string("SELECT l.id FROM looks l INDEXED BY looks_droppable_by_time "
                                  "WHERE l.stored_at < ?1 AND l.kept = 0") +
                      kNotNewestOfItsContainer + " ORDER BY l.stored_at LIMIT ?2")
                         .c_str());
  rows.bindAll(cutoff, kBatch);
  return ids(rows);
}

/// A look and what only it refers to. A frame or ROI that another row still
/// refers to (a segmentation stored on its own) stays.
void dropLook(sql::Connection& db, RowId look) {
  Statement row(db, "SELECT frame, roi, segmentation FROM looks WHERE id = ?1");
  if (!row.bindAll(look).step()) return;
  const RowId frame = row.int64(0), roi = row.int64(1), segmentation = row.int64(2);
  Statement(db, "DELETE FROM looks WHERE id = ?1").bindAll(look).run();
  Statement(db, "DELETE FROM shapes WHERE object IN (SELECT id FROM objects WHERE segmentation = ?1)")
      .bindAll(segmentation)
      .run();
  Statement(db, "DELETE FROM objects WHERE segmentation = ?1").bindAll(segmentation).run();
  Statement(db, "DELETE FROM segmentations WHERE id = ?1").bindAll(segmentation).run();
  Statement(db, "DELETE FROM rois WHERE id = ?1 AND NOT EXISTS (SELECT 1 FROM segmentations WHERE roi = ?1)")
      .bindAll(roi)
      .run();
  Statement(db,
            "DELETE FROM frames WHERE id = ?1 AND NOT EXISTS (SELECT 1 FROM rois WHERE frame = ?1) "
            "AND NOT EXISTS (SELECT 1 FROM segmentations WHERE frame = ?1)")
      .bindAll(frame)
      .run();
}

void dropOldEvents(sql::Connection& db, double cutoff) {
  Statement(db, "DELETE FROM events WHERE id IN (SELECT id FROM events WHERE time < ?1 ORDER BY time LIMIT ?2)")
      .bindAll(cutoff, 10 * kBatch)
      .run();
}

}  // namespace

std::int64_t applyRetention(sql::Connection& db, const RetentionPolicy& policy, const std::string& container,
                            double now) {
  std::int64_t dropped = 0;
  if (policy.keepLooks > 0)
    for (RowId look : overCount(db, container, policy.keepLooks)) dropLook(db, look), ++dropped;
  if (policy.keepDays > 0) {
    const double cutoff = now - policy.keepDays * kSecondsPerDay;
    for (RowId look : overAge(db, cutoff)) dropLook(db, look), ++dropped;
    dropOldEvents(db, cutoff);
  }
  return dropped;
}

}  // namespace fv
