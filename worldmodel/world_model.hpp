#pragma once
// The World Model: the "dynamical database" of the paper that keeps what
// the vision skills extracted, so that a later phase (grasp after monitor)
// or another scenario reuses it instead of looking again. One SQLite file,
// shared by the Sequencer and the WorldModel servant in another process.
//
// Transactions: every store operation is one write transaction, all or
// nothing; storeSegmentation writes the segmentation and all its objects
// together. Queries that read several rows read one snapshot.
// Errors: InvalidInput for misuse (unknown ids, empty names, NaN sizes, a
// hue out of 0..179), StorageFailure when the file fails (full, locked past
// the busy timeout, not a database, from a newer build, not writable).
// One object is one connection: use it from one thread at a time, and give
// each thread or process its own.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "skills/reconstruction/class_model.hpp"
#include "worldmodel/records.hpp"

namespace fv {

/// Seconds since the Unix epoch. Injectable so that tests control ages.
using WorldClock = std::function<double()>;
/// The system clock, as a WorldClock.
double systemSeconds();

/// What a World Model keeps of its looks, for months of service at 20
/// looks a second (worldmodel/README.md, "Retention"). Applied as each look
/// is stored; the latest look of each container, its latest look found by
/// its model image and every look holding an object a run answered with
/// are always kept. All zero: everything is kept.
struct RetentionPolicy {
  double keepDays = 0;         ///< looks stored longer ago than this go (0: no age limit)
  std::int64_t keepLooks = 0;  ///< of each container only the newest this many stay (0: no count limit)
  bool enabled() const { return keepDays > 0 || keepLooks > 0; }
};

struct WorldModelOptions {
  bool readOnly = false;     ///< for viewers (`friend-vision query`); never migrates
  int busyTimeoutMs = 5000;  ///< how long to wait for the other process's lock
  WorldClock clock;          ///< empty: systemSeconds
  /// Cap on the file's size in pages (0: none), e.g. a quota on the robot's
  /// flash. SQLite reports the cap as "disk full", which the tests use.
  std::int64_t maxPages = 0;
  RetentionPolicy retention;  ///< none by default
  /// The class models' folder (skills/classes' format); "": classDir()
  /// (base/data_paths.hpp), the shipped ones.
  std::string classes;
};

/// The latest hue interval stored for a colour or class (the grasp phase
/// starts its interval search from it).
struct StoredInterval {
  int lo = 0, hi = 0;
  RowId object = 0;
  double ageSeconds = 0.0;
};

class WorldModel {
 public:
  /// Opens or creates `path` (":memory:" for a private in-memory store) and
  /// migrates it to the current schema.
  explicit WorldModel(const std::string& path, WorldModelOptions options = {});
  ~WorldModel();
  WorldModel(WorldModel&&) noexcept;
  WorldModel& operator=(WorldModel&&) noexcept;

  // --- runs, phases, events (the Sequencer's log) ---
  RowId beginRun(const std::string& scenario);
  void endRun(RowId run, Outcome outcome);
  RowId beginPhase(RowId run, const std::string& name);
  void endPhase(RowId phase, Outcome outcome);
  /// `phase`, when given, must belong to `run`. The time is the clock's.
  RowId logEvent(RowId run, std::optional<RowId> phase, EventKind kind,
                 const std::string& operation, const std::string& detail = {});

  // --- what the skills produced ---
  RowId storeFrame(const FrameRecord& frame);
  /// The ROI's frame must be stored and hold the rect.
  RowId storeRoi(const RoiRecord& roi);
  /// The segmentation and its objects in one transaction. An object with no
  /// container takes its ROI's container, so that container queries find it.
  StoredSegmentation storeSegmentation(const SegmentationRecord& segmentation,
                                       const std::vector<ObjectRecord>& objects);
  /// A whole look (frame, its ROI, the ROI's segmentation and objects) in
  /// one transaction: all of it or, on any error, none. The ids that link
  /// them (the ROI's and the segmentation's frame, the segmentation's ROI)
  /// are set here; what the records say of them is ignored. Once per
  /// `look.key`: the same look stored again under its key answers the
  /// first store's ids and stores nothing; another look under a key already
  /// stored is InvalidInput, and nothing is stored. `look.phase`, when
  /// given, must exist.
  StoredLook storeLook(const LookRecord& look);
  /// `object` answered `run` (the Sequencer's expect): the look holding it
  /// is kept whatever the retention. Twice is once.
  void recordAnswer(RowId run, RowId object);

  // --- reading back by id (InvalidInput for an unknown id) ---
  RunRecord run(RowId id);
  FrameRecord frame(RowId id);
  RoiRecord roi(RowId id);
  /// The latest ROI of `container` found by its model image: where the
  /// container was last seen (its `corners` are the model image's corners
  /// in that frame). Empty when it never was.
  std::optional<RoiRecord> latestContainerRoi(const std::string& container);
  SegmentationRecord segmentation(RowId id);
  std::vector<ObjectRecord> objectsOf(RowId segmentation);
  std::vector<PhaseRecord> phasesOf(RowId run);
  /// In time order, ties in logging order.
  std::vector<EventRecord> eventsOf(RowId run);
  /// Every run, oldest first.
  std::vector<RunRecord> runs();

  // --- the scenario queries (newest first, empty when nothing matches) ---
  /// The objects of the latest segmentation of the newest segmented ROI of
  /// `container` (of its latest look): what the store believes is in the
  /// fridge now. Empty if that look found none.
  std::vector<ObjectSighting> latestObjectsIn(const std::string& container);
  /// The latest look at `container` (as latestObjectsIn decides it) whole,
  /// read in one transaction; empty when it was never looked at.
  std::optional<ContainerLook> latestLookAt(const std::string& container);
  std::vector<ObjectSighting> objectsOfClass(const std::string& objectClass,
                                             std::size_t limit = 100);
  std::vector<ObjectSighting> objectsOfColour(const std::string& colour,
                                              std::size_t limit = 100);
  std::optional<StoredInterval> latestIntervalOfClass(const std::string& objectClass);
  std::optional<StoredInterval> latestIntervalOfColour(const std::string& colour);

  // --- what a class is (the class models, read at the first ask) ---
  /// Every class model, sorted by file name. InvalidInput when the folder
  /// holds none, or a file is not a valid model (naming the file and key).
  const std::vector<ClassModel>& classModels();
  /// The model of `objectClass`; InvalidInput listing the classes for one
  /// it does not know.
  const ClassModel& classModel(const std::string& objectClass);

  WorldModelStats stats();
  const std::string& path() const;

  struct Impl;

 private:
  /// The newest `limit` sightings by `sql` (one of ours, value bound as ?1,
  /// limit as ?2); `what` names `value` in the message when it is empty.
  std::vector<ObjectSighting> latestWhere(const char* sql, const std::string& value, const char* what,
                                          std::size_t limit);
  // Inside a write transaction the caller holds (world_model.cpp).
  RowId insertFrame(const FrameRecord& frame);
  RowId insertRoi(const RoiRecord& roi);
  StoredSegmentation insertSegmentation(const SegmentationRecord& segmentation,
                                        const std::vector<ObjectRecord>& objects);

  std::unique_ptr<Impl> impl_;
};

}  // namespace fv
