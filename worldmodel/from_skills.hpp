#pragma once
// Converters from the skills' results (OpenCV-based types) to the World
// Model's plain records, for the Sequencer, which runs the skills in
// process. The CORBA servant fills the records from IDL types instead.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "skills/segmentation.hpp"
#include "skills/stereo.hpp"
#include "worldmodel/records.hpp"

namespace fv {

PixelRect toPixelRect(const cv::Rect& rect);
cv::Rect toCvRect(const PixelRect& rect);

/// Seconds since the Unix epoch, as the records store times.
double toSeconds(std::chrono::system_clock::time_point time);

/// The segmentation's own fields; `roi` is the stored ROI it segmented.
/// InvalidInput unless the characteristic's increments run 0, 1, 2, ...
SegmentationRecord toRecord(const Segmentation& segmentation, RowId frame,
                            std::optional<RowId> roi);

MetricRecord toRecord(const MetricFeatures& metric);

/// One object: interval, colour and uncertainty of the object, image
/// features of its dominant blob. InvalidInput when it has no blob.
ObjectRecord toRecord(const SegmentedObject& object, const std::string& objectClass = {},
                      const std::optional<MetricFeatures>& metric = std::nullopt);

/// Every object of the segmentation, unclassified and without stereo.
std::vector<ObjectRecord> objectRecords(const Segmentation& segmentation);

}  // namespace fv
