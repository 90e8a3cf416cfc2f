#include "worldmodel/world_model.hpp"

#include <chrono>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "base/errors.hpp"
#include "worldmodel/characteristic_blob.hpp"
#include "worldmodel/schema.hpp"
#include "worldmodel/world_model_impl.hpp"

namespace fv {
namespace {

using sql::Statement;

std::string idText(const char* what, RowId id) { return std::string(what) + " " + std::to_string(id); }

int autoVacuumMode(sql::Connection& db) {
  Statement mode(db, "PRAGMA auto_vacuum");
  return mode.step() ? mode.integer(0) : 0;
}

std::int64_t countTables(sql::Connection& db) {
  Statement count(db, "SELECT COUNT(*) FROM sqlite_master");
  return count.step() ? count.int64(0) : 0;
}

void setJournalModeWal(sql::Connection& db) {
  // WAL lets the servant read while the Sequencer writes, and the other way
  // round. An in-memory database stays "memory", which is fine: it is never
  // shared.
  Statement mode(db, "PRAGMA journal_mode = WAL");
  const std::string got = mode.step() ? mode.text(0) : "";
  if (got != "wal" && got != "memory")
    throw StorageFailure("world model '" + db.path() + "' refused WAL journal mode (got '" + got + "')");
  // In WAL mode NORMAL syncs at checkpoints, not at every commit: a killed
  // process loses nothing it committed and the file is never corrupted; only
  // a power cut can undo the last commits. FULL would fsync each of the ~16
  // events the Sequencer logs per cycle, 0.4 ms each (docs/results.md).
  db.exec("PRAGMA synchronous = NORMAL", "setting the WAL sync level");
}

/// Freed pages go back to the file system, a few at a time as looks are
/// dropped (PRAGMA incremental_vacuum), instead of staying in the file.
/// Only a file without tables can switch by a PRAGMA; an older file
/// switches by a VACUUM, once, when retention is first asked of it.
void useIncrementalVacuum(sql::Connection& db, bool retention) {
  if (autoVacuumMode(db) == 2) return;  // INCREMENTAL already
  const bool empty = countTables(db) == 0;
  if (!empty && !retention) return;
  db.exec("PRAGMA auto_vacuum = INCREMENTAL", "asking for incremental vacuum");
  if (!empty) db.exec("VACUUM", "rewriting the file for incremental vacuum");
}

void setMaxPages(sql::Connection& db, std::int64_t pages) {
  // PRAGMA takes no bound parameters; the text is made from a typed integer.
  db.exec("PRAGMA max_page_count = " + std::to_string(pages), "limiting the file size");
}

/// An existing run or phase that has not ended; InvalidInput otherwise.
void requireOpen(sql::Connection& db, const char* sql, const char* what, RowId id) {
  Statement row(db, sql);
  row.bindAll(id);
  if (!row.step()) throw InvalidInput("unknown " + idText(what, id));
  if (!row.isNull(0)) throw InvalidInput(idText(what, id) + " has already ended");
}

void end(sql::Connection& db, const char* sql, RowId id, double time, Outcome outcome) {
  Statement(db, sql).bindAll(time, std::string(toString(outcome)), id).run();
}

std::string cornersJson(const std::vector<PixelPoint>& corners) {
  nlohmann::json array = nlohmann::json::array();
  for (const PixelPoint& p : corners) array.push_back({p.x, p.y});
  return array.dump();
}

struct FrameSize {
  int width, height;
};

FrameSize frameSize(sql::Connection& db, RowId frame) {
  Statement row(db, "SELECT width, height FROM frames WHERE id = ?1");
  row.bindAll(frame);
  if (!row.step()) throw InvalidInput("unknown " + idText("frame", frame));
  return {row.integer(0), row.integer(1)};
}

void requireRectInside(const PixelRect& rect, FrameSize size, RowId frame) {
  if (rect.x + rect.width > size.width || rect.y + rect.height > size.height)
    throw InvalidInput("ROI rect (" + std::to_string(rect.x) + "," + std::to_string(rect.y) + " " +
                       std::to_string(rect.width) + "x" + std::to_string(rect.height) +
                       ") is not inside " + idText("frame", frame) + " of " +
                       std::to_string(size.width) + "x" + std::to_string(size.height));
}

/// The container of the segmentation's ROI (empty if none), after checking
/// that the ROI exists and belongs to the segmentation's frame.
std::string roiContainer(sql::Connection& db, const SegmentationRecord& s) {
  if (!s.roi) return {};
  Statement row(db, "SELECT frame, container FROM rois WHERE id = ?1");
  row.bindAll(*s.roi);
  if (!row.step()) throw InvalidInput("unknown " + idText("ROI", *s.roi));
  if (row.int64(0) != s.frame)
    throw InvalidInput(idText("ROI", *s.roi) + " belongs to " + idText("frame", row.int64(0)) +
                       ", not to the segmentation's " + idText("frame", s.frame));
  return row.text(1);
}

/// Validates every object, naming it by position, and gives each the
/// container of its ROI when it has none of its own.
std::vector<ObjectRecord> checkedObjects(std::vector<ObjectRecord> objects,
                                         const std::string& container) {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    ObjectRecord& o = objects[i];
    try {
      validate(o);
    } catch (const InvalidInput& e) {
      throw InvalidInput("object " + std::to_string(i) + ": " + e.what());
    }
    if (o.container.empty()) o.container = container;
    if (!container.empty() && o.container != container)
      throw InvalidInput("object " + std::to_string(i) + " says container '" + o.container +
                         "' but its ROI is of '" + container + "'");
  }
  return objects;
}

std::optional<std::string> nullIfEmpty(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return text;
}

/// A field of an optional record, or NULL when the record is absent.
template <class Record, class Field>
std::optional<Field> fieldOrNull(const std::optional<Record>& record, Field Record::*field) {
  if (!record) return std::nullopt;
  return (*record).*field;
}

std::string jsonOf(const std::vector<double>& values) { return nlohmann::json(values).dump(); }

void insertShape(sql::Connection& db, RowId object, const ShapeRecord& s) {
  Statement(db,
            "INSERT INTO shapes (object, kind, x, y, z, rotation, dimensions, sigma_x, sigma_y, sigma_z, "
            "axis_sigma_degrees, dimension_sigmas, feature_points) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)")
      .bindAll(object, s.kind, s.position[0], s.position[1], s.position[2],
               jsonOf(std::vector<double>(s.rotation.begin(), s.rotation.end())), jsonOf(s.dimensions),
               s.positionSigma[0], s.positionSigma[1], s.positionSigma[2], s.axisSigmaDegrees,
               jsonOf(s.dimensionSigmas), nlohmann::json(s.featurePoints).dump())
      .run();
}

RowId insertObject(sql::Connection& db, RowId segmentation, const ObjectRecord& o) {
  Statement insert(db,
                   "INSERT INTO objects (segmentation, container, class, colour, interval_lo, "
                   "interval_hi, increment, uncertainty, area, bbox_x, bbox_y, bbox_width, "
                   "bbox_height, centroid_x, centroid_y, hu1, hu2, hu3, hu4, hu5, hu6, hu7, "
                   "x, y, z, metric_height, metric_width, depth_uncertainty, size_uncertainty, "
                   "extent_x, extent_y, extent_width, extent_height) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, "
                   "?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, "
                   "?30, ?31, ?32, ?33)");
  insert.bindAll(segmentation, nullIfEmpty(o.container), nullIfEmpty(o.objectClass), o.colour,
                 o.intervalLo, o.intervalHi, o.increment, o.uncertainty, o.area, o.bbox.x,
                 o.bbox.y, o.bbox.width, o.bbox.height, o.centroid.x, o.centroid.y, o.hu[0],
                 o.hu[1], o.hu[2], o.hu[3], o.hu[4], o.hu[5], o.hu[6]);
  // Stereo features are all there or all NULL (not matched); so is the extent.
  const auto& m = o.metric;
  insert.bind(23, fieldOrNull(m, &MetricRecord::x))
      .bind(24, fieldOrNull(m, &MetricRecord::y))
      .bind(25, fieldOrNull(m, &MetricRecord::z))
      .bind(26, fieldOrNull(m, &MetricRecord::height))
      .bind(27, fieldOrNull(m, &MetricRecord::width))
      .bind(28, m ? m->depthUncertainty : std::nullopt)
      .bind(29, m ? m->sizeUncertainty : std::nullopt);
  insert.bind(30, fieldOrNull(o.extent, &PixelRect::x))
      .bind(31, fieldOrNull(o.extent, &PixelRect::y))
      .bind(32, fieldOrNull(o.extent, &PixelRect::width))
      .bind(33, fieldOrNull(o.extent, &PixelRect::height));
  insert.run();
  const RowId id = db.lastInsertId();
  if (o.shape) insertShape(db, id, *o.shape);
  return id;
}

/// The ids of the look stored under `key`, none when no look was (or the
/// key is empty).
std::optional<StoredLook> lookStoredAs(sql::Connection& db, const std::string& key) {
  if (key.empty()) return std::nullopt;
  Statement row(db, "SELECT frame, roi, segmentation FROM looks WHERE key = ?1");
  if (!row.bindAll(key).step()) return std::nullopt;
  StoredLook stored;
  stored.frame = row.int64(0);
  stored.roi = row.int64(1);
  stored.segmentation.segmentation = row.int64(2);
  Statement objects(db, "SELECT id FROM objects WHERE segmentation = ?1 ORDER BY id");
  objects.bindAll(stored.segmentation.segmentation);
  while (objects.step()) stored.segmentation.objects.push_back(objects.int64(0));
  return stored;
}

/// Whether the look stored as `stored` is `look` again (a writer that lost
/// the reply storing once more): the same frame (stamp, source, size), the
/// same ROI and the same objects' intervals. A key that names another look
/// is another writer's, or a key reused by mistake.
bool sameLook(sql::Connection& db, const StoredLook& stored, const LookRecord& look) {
  Statement frame(db, "SELECT stamp, source, width, height FROM frames WHERE id = ?1");
  if (!frame.bindAll(stored.frame).step()) return false;
  if (frame.real(0) != look.frame.stamp || frame.text(1) != look.frame.source || frame.int64(2) != look.frame.width ||
      frame.int64(3) != look.frame.height)
    return false;
  Statement roi(db, "SELECT COALESCE(container, ''), x, y, width, height FROM rois WHERE id = ?1");
  if (!roi.bindAll(stored.roi).step()) return false;
  const PixelRect& r = look.roi.rect;
  if (roi.text(0) != look.roi.container || roi.int64(1) != r.x || roi.int64(2) != r.y || roi.int64(3) != r.width ||
      roi.int64(4) != r.height)
    return false;
  Statement objects(db, "SELECT interval_lo, interval_hi FROM objects WHERE segmentation = ?1 ORDER BY id");
  objects.bindAll(stored.segmentation.segmentation);
  std::size_t k = 0;
  for (; objects.step(); ++k)
    if (k >= look.objects.size() || objects.int64(0) != look.objects[k].intervalLo ||
        objects.int64(1) != look.objects[k].intervalHi)
      return false;
  return k == look.objects.size();
}

void requirePhase(sql::Connection& db, RowId phase) {
  Statement row(db, "SELECT 1 FROM phases WHERE id = ?1");
  if (!row.bindAll(phase).step()) throw InvalidInput("unknown " + idText("phase", phase));
}

}  // namespace

double systemSeconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

WorldModel::Impl::Impl(const std::string& path, const WorldModelOptions& options)
    : db(path, options.readOnly ? sql::Connection::Access::ReadOnly
                                : sql::Connection::Access::ReadWrite),
      clock(options.clock ? options.clock : WorldClock(systemSeconds)),
      readOnly(options.readOnly),
      retention(options.retention),
      classFolder(options.classes) {
  if (options.busyTimeoutMs < 0)
    throw InvalidInput("busy timeout must not be negative, got " +
                       std::to_string(options.busyTimeoutMs) + " ms");
  if (options.maxPages < 0)
    throw InvalidInput("max pages must not be negative, got " + std::to_string(options.maxPages));
  // Set first: even switching to WAL and migrating may meet the other
  // process's lock.
  sqlite3_busy_timeout(db.handle(), options.busyTimeoutMs);
  if (options.retention.keepDays < 0 || options.retention.keepLooks < 0)
    throw InvalidInput("retention must not be negative, got " + std::to_string(options.retention.keepDays) +
                       " days and " + std::to_string(options.retention.keepLooks) + " looks");
  if (!readOnly) {
    useIncrementalVacuum(db, options.retention.enabled());
    setJournalModeWal(db);
  }
  db.exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
  migrate(db, readOnly);
  if (options.maxPages > 0) setMaxPages(db, options.maxPages);
}

WorldModel::WorldModel(const std::string& path, WorldModelOptions options)
    : impl_(std::make_unique<Impl>(path, options)) {}
WorldModel::~WorldModel() = default;
WorldModel::WorldModel(WorldModel&&) noexcept = default;
WorldModel& WorldModel::operator=(WorldModel&&) noexcept = default;

const std::string& WorldModel::path() const { return impl_->db.path(); }

RowId WorldModel::beginRun(const std::string& scenario) {
  requireName(scenario, "scenario");
  return impl_->write("beginning a run", [&] {
    Statement(impl_->db, "INSERT INTO runs (scenario, started_at) VALUES (?1, ?2)")
        .bindAll(scenario, impl_->now())
        .run();
    return impl_->db.lastInsertId();
  });
}

void WorldModel::endRun(RowId run, Outcome outcome) {
  impl_->write("ending a run", [&] {
    requireOpen(impl_->db, "SELECT ended_at FROM runs WHERE id = ?1", "run", run);
    end(impl_->db, "UPDATE runs SET ended_at = ?1, outcome = ?2 WHERE id = ?3", run, impl_->now(),
        outcome);
    return true;
  });
}

RowId WorldModel::beginPhase(RowId run, const std::string& name) {
  requireName(name, "phase name");
  return impl_->write("beginning a phase", [&] {
    requireOpen(impl_->db, "SELECT ended_at FROM runs WHERE id = ?1", "run", run);
    Statement(impl_->db, "INSERT INTO phases (run, name, started_at) VALUES (?1, ?2, ?3)")
        .bindAll(run, name, impl_->now())
        .run();
    return impl_->db.lastInsertId();
  });
}

void WorldModel::endPhase(RowId phase, Outcome outcome) {
  impl_->write("ending a phase", [&] {
    requireOpen(impl_->db, "SELECT ended_at FROM phases WHERE id = ?1", "phase", phase);
    end(impl_->db, "UPDATE phases SET ended_at = ?1, outcome = ?2 WHERE id = ?3", phase,
        impl_->now(), outcome);
    return true;
  });
}

RowId WorldModel::logEvent(RowId run, std::optional<RowId> phase, EventKind kind,
                           const std::string& operation, const std::string& detail) {
  requireName(operation, "event operation");
  return impl_->write("logging an event", [&] {
    Statement runRow(impl_->db, "SELECT 1 FROM runs WHERE id = ?1");
    if (!runRow.bindAll(run).step()) throw InvalidInput("unknown " + idText("run", run));
    if (phase) {
      Statement phaseRow(impl_->db, "SELECT run FROM phases WHERE id = ?1");
      if (!phaseRow.bindAll(*phase).step()) throw InvalidInput("unknown " + idText("phase", *phase));
      if (phaseRow.int64(0) != run)
        throw InvalidInput(idText("phase", *phase) + " belongs to " +
                           idText("run", phaseRow.int64(0)) + ", not to " + idText("run", run));
    }
    Statement(impl_->db,
              "INSERT INTO events (run, phase, time, kind, operation, detail) "
              "VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .bindAll(run, phase, impl_->now(), std::string(toString(kind)), operation, detail)
        .run();
    return impl_->db.lastInsertId();
  });
}

// The inserts of what the skills produced, inside a transaction the caller
// holds: one each for the stores below, one for a whole look.
RowId WorldModel::insertFrame(const FrameRecord& frame) {
  Statement(impl_->db,
            "INSERT INTO frames (stamp, source, calibration, width, height, stored_at, mount) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
      .bindAll(frame.stamp, frame.source, frame.calibrationId, frame.width, frame.height, impl_->now(),
               frame.mount ? std::optional<std::string>(nlohmann::json(*frame.mount).dump()) : std::nullopt)
      .run();
  return impl_->db.lastInsertId();
}

RowId WorldModel::insertRoi(const RoiRecord& roi) {
  requireRectInside(roi.rect, frameSize(impl_->db, roi.frame), roi.frame);
  Statement(impl_->db,
            "INSERT INTO rois (frame, source, container, x, y, width, height, corners, "
            "inliers, confidence, model_pose) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)")
      .bindAll(roi.frame, std::string(toString(roi.source)), nullIfEmpty(roi.container), roi.rect.x, roi.rect.y,
               roi.rect.width, roi.rect.height, cornersJson(roi.corners), roi.inliers, roi.confidence,
               roi.modelPose ? std::optional<std::string>(nlohmann::json(*roi.modelPose).dump()) : std::nullopt)
      .run();
  return impl_->db.lastInsertId();
}

StoredSegmentation WorldModel::insertSegmentation(const SegmentationRecord& segmentation,
                                                  const std::vector<ObjectRecord>& objects) {
  frameSize(impl_->db, segmentation.frame);  // the frame must exist
  const auto checked = checkedObjects(objects, roiContainer(impl_->db, segmentation));
  Statement(impl_->db,
            "INSERT INTO segmentations (frame, roi, mode, width, characteristic, stored_at) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
      .bindAll(segmentation.frame, segmentation.roi, segmentation.mode, segmentation.width,
               encodeCharacteristic(segmentation.characteristic), impl_->now())
      .run();
  StoredSegmentation stored;
  stored.segmentation = impl_->db.lastInsertId();
  for (const ObjectRecord& o : checked) stored.objects.push_back(insertObject(impl_->db, stored.segmentation, o));
  return stored;
}

RowId WorldModel::storeFrame(const FrameRecord& frame) {
  validate(frame);
  return impl_->write("storing a frame", [&] { return insertFrame(frame); });
}

RowId WorldModel::storeRoi(const RoiRecord& roi) {
  validate(roi);
  return impl_->write("storing a ROI", [&] { return insertRoi(roi); });
}

StoredSegmentation WorldModel::storeSegmentation(const SegmentationRecord& segmentation,
                                                 const std::vector<ObjectRecord>& objects) {
  validate(segmentation);
  return impl_->write("storing a segmentation", [&] { return insertSegmentation(segmentation, objects); });
}

StoredLook WorldModel::storeLook(const LookRecord& look) {
  validate(look.frame);
  bool dropped = false;
  // Validated once linked: an error rolls back what came before it.
  const StoredLook result = impl_->write("storing a look", [&] {
    // Under the write lock: two writers retrying the same key store it once.
    if (std::optional<StoredLook> earlier = lookStoredAs(impl_->db, look.key)) {
      if (!sameLook(impl_->db, *earlier, look))
        throw InvalidInput("look key of " + std::to_string(look.key.size()) +
                           " bytes is already stored with another look (frame " + std::to_string(earlier->frame) +
                           "): a key names one look, stored once");
      return *earlier;
    }
    if (look.phase) requirePhase(impl_->db, *look.phase);
    StoredLook stored;
    stored.frame = insertFrame(look.frame);
    RoiRecord roi = look.roi;
    roi.frame = stored.frame;
    validate(roi);
    stored.roi = insertRoi(roi);
    SegmentationRecord segmentation = look.segmentation;
    segmentation.frame = stored.frame;
    segmentation.roi = stored.roi;
    validate(segmentation);
    stored.segmentation = insertSegmentation(segmentation, look.objects);
    Statement(impl_->db,
              "INSERT INTO looks (key, phase, frame, roi, segmentation, stored_at, container) "
              "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
        .bindAll(nullIfEmpty(look.key), look.phase, stored.frame, stored.roi, stored.segmentation.segmentation,
                 impl_->now(), roi.container)
        .run();
    // In the same transaction: a look is never stored without the policy
    // applied, and a failed drop stores nothing.
    dropped = applyRetention(impl_->db, impl_->retention, roi.container, impl_->now()) > 0;
    return stored;
  });
  if (dropped) impl_->db.exec("PRAGMA incremental_vacuum", "giving the dropped looks' space back");
  return result;
}

void WorldModel::recordAnswer(RowId run, RowId object) {
  impl_->write("recording an answer", [&] {
    Statement runRow(impl_->db, "SELECT 1 FROM runs WHERE id = ?1");
    if (!runRow.bindAll(run).step()) throw InvalidInput("unknown " + idText("run", run));
    Statement objectRow(impl_->db, "SELECT segmentation FROM objects WHERE id = ?1");
    if (!objectRow.bindAll(object).step()) throw InvalidInput("unknown " + idText("object", object));
    const RowId segmentation = objectRow.int64(0);
    Statement(impl_->db, "INSERT OR IGNORE INTO answers (run, object) VALUES (?1, ?2)").bindAll(run, object).run();
    Statement(impl_->db, "UPDATE looks SET kept = 1 WHERE segmentation = ?1").bindAll(segmentation).run();
    return true;
  });
}

}  // namespace fv
