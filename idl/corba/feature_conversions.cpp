#include "idl/corba/feature_conversions.hpp"

#include <algorithm>
#include <string>

#include "base/errors.hpp"
#include "idl/corba/segmentation_conversions.hpp"
#include "idl/corba/wire_checks.hpp"
#include "idl/corba/wire_error.hpp"

namespace fv::corba {

V::ObjectFeatures toIdl(const ObjectFeatures& f) {
  V::ObjectFeatures out;
  out.colour = f.colour.c_str();
  out.interval = toIdl(f.interval);
  out.uncertainty = f.uncertainty;
  out.area = f.area;
  out.blobCount = f.blobCount;
  out.dominant = toIdl(f.dominant);
  out.extent = toIdl(f.extent);
  out.groupedBlobs = f.groupedBlobs;
  out.metric = V::MetricFeatures{};
  out.metric.known = f.metric.has_value();
  if (f.metric) {
    const MetricFeatures& m = *f.metric;
    out.metric = {true, m.position.x(), m.position.y(), m.position.z(), m.height, m.width,
                  m.depthUncertainty, m.sizeUncertainty, m.disparity, m.outlineDisparity};
  }
  return out;
}

ObjectFeatures toFeatures(const V::ObjectFeatures& f) {
  ObjectFeatures out;
  out.interval = toInterval(f.interval);
  out.uncertainty = f.uncertainty;
  out.area = f.area;
  out.blobCount = f.blobCount;
  out.dominant = toBlob(f.dominant);
  out.extent = toBlob(f.extent);
  if (f.groupedBlobs < 1 || f.groupedBlobs > std::max<CORBA::Long>(f.blobCount, 1))
    throw WireRefusal(V::INCONSISTENT, "an object's grouped blobs", "", "an object of " + std::to_string(f.blobCount) + " blobs cannot group " +
                       std::to_string(f.groupedBlobs));
  out.groupedBlobs = f.groupedBlobs;
  const WireLimits& limits = wireLimits();
  if (f.area < 0 || 1ull * f.area > limits.maxImagePixels || f.blobCount < 0 ||
      1ul * f.blobCount > limits.maxBlobsPerObject)
    throw WireRefusal(V::TOO_LARGE, "an object's area", std::to_string(limits.maxImagePixels) + " pixels, " + std::to_string(limits.maxBlobsPerObject) + " blobs", "an object of " + std::to_string(f.area) + " pixels in " + std::to_string(f.blobCount) +
                       " blobs: expected 0 to " + std::to_string(limits.maxImagePixels) + " pixels and 0 to " +
                       std::to_string(limits.maxBlobsPerObject) + " blobs");
  out.colour = toName(f.colour.in(), "an object's colour name");
  requireFinite(f.uncertainty, "an object's uncertainty");
  if (f.metric.known) {
    for (double v : {f.metric.x, f.metric.y, f.metric.z, f.metric.height, f.metric.width, f.metric.depthUncertainty,
                     f.metric.sizeUncertainty, f.metric.disparity, f.metric.outlineDisparity})
      requireFinite(v, "a metric feature");
    MetricFeatures m;
    m.position = {f.metric.x, f.metric.y, f.metric.z};
    m.height = f.metric.height;
    m.width = f.metric.width;
    m.depthUncertainty = f.metric.depthUncertainty;
    m.sizeUncertainty = f.metric.sizeUncertainty;
    m.disparity = f.metric.disparity;
    m.outlineDisparity = f.metric.outlineDisparity;
    out.metric = m;
  }
  return out;
}

}  // namespace fv::corba
