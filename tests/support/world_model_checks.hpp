#pragma once
// What a World Model file must be after any fault, read with SQL of its
// own so that the checks do not trust the code under test: SQLite's
// integrity check, every look whole (frame, ROI, segmentation, objects,
// nothing of a look without the rest), every run that ended complete.
#include <cstdint>
#include <string>

#include "worldmodel/sqlite.hpp"

namespace fv::test {

/// The file opened for reading, as a fresh process would.
inline sql::Connection readConnection(const std::string& db) {
  return sql::Connection(db, sql::Connection::Access::ReadOnly);
}

inline std::int64_t countOf(const std::string& db, const char* query) {
  sql::Connection c = readConnection(db);
  sql::Statement s(c, query);
  return s.step() ? s.int64(0) : -1;
}

/// `PRAGMA integrity_check`'s answer, all rows: "ok" for a sound file.
inline std::string integrityOf(const std::string& db) {
  sql::Connection c = readConnection(db);
  sql::Statement s(c, "PRAGMA integrity_check");
  std::string out;
  while (s.step()) out += (out.empty() ? "" : "\n") + s.text(0);
  return out;
}

/// Rows that are part of no whole look: a frame, ROI or segmentation
/// without its look, or a look whose rows do not belong together.
inline std::int64_t halfLookRows(const std::string& db) {
  return countOf(db,
                 "SELECT (SELECT count(*) FROM frames WHERE id NOT IN (SELECT frame FROM looks))"
                 " + (SELECT count(*) FROM rois WHERE id NOT IN (SELECT roi FROM looks))"
                 " + (SELECT count(*) FROM segmentations WHERE id NOT IN (SELECT segmentation FROM looks))"
                 " + (SELECT count(*) FROM looks l JOIN rois r ON r.id = l.roi JOIN segmentations s"
                 "    ON s.id = l.segmentation WHERE r.frame <> l.frame OR s.frame <> l.frame OR s.roi <> l.roi)");
}

/// Looks whose number of objects is not that of the look of the phase of
/// the same name in `reference`, a run that ran without a fault.
inline std::int64_t looksUnlikeThoseOf(const std::string& db, std::int64_t reference) {
  sql::Connection c = readConnection(db);
  sql::Statement s(c,
                   "SELECT count(*) FROM looks l JOIN phases p ON p.id = l.phase WHERE"
                   " (SELECT count(*) FROM objects o WHERE o.segmentation = l.segmentation) <>"
                   " (SELECT count(*) FROM looks l1 JOIN phases p1 ON p1.id = l1.phase JOIN objects o1"
                   "  ON o1.segmentation = l1.segmentation WHERE p1.run = ?1 AND p1.name = p.name)");
  s.bindAll(reference);
  return s.step() ? s.int64(0) : -1;
}

/// Runs that ended succeeded but miss something: not `phases` phases, a
/// phase not ended succeeded, or a phase without exactly one look.
inline std::int64_t incompleteSucceededRuns(const std::string& db, int phases) {
  sql::Connection c = readConnection(db);
  sql::Statement s(c,
                   "SELECT count(*) FROM runs r WHERE r.outcome = 'succeeded' AND ("
                   " (SELECT count(*) FROM phases p WHERE p.run = r.id) <> ?1"
                   " OR EXISTS (SELECT 1 FROM phases p WHERE p.run = r.id AND"
                   "   (p.outcome IS NOT 'succeeded' OR (SELECT count(*) FROM looks l WHERE l.phase = p.id) <> 1)))");
  s.bindAll(phases);
  return s.step() ? s.int64(0) : -1;
}

/// Phases holding more than one look (a look stored twice).
inline std::int64_t phasesWithSeveralLooks(const std::string& db) {
  return countOf(db, "SELECT count(*) FROM (SELECT phase FROM looks GROUP BY phase HAVING count(*) > 1)");
}

}  // namespace fv::test
