#include "idl/corba/world_model_conversions.hpp"

#include "idl/corba/reconstruction_conversions.hpp"

#include "idl/corba/wire_checks.hpp"
#include "worldmodel/from_skills.hpp"

namespace fv::corba {

V::StoredObject toIdl(const ObjectSighting& s) {
  const ObjectRecord& o = s.object;
  V::StoredObject out;
  out.id = o.id;
  out.container = o.container.c_str();
  out.objectClass = o.objectClass.c_str();
  out.ageSeconds = s.ageSeconds;
  out.hasShape = o.shape.has_value();
  ShapeRecord none;
  none.kind = "standing_cylinder", none.dimensions = none.dimensionSigmas = {0, 0};
  out.fittedShape = toIdl(toShape(o.shape.value_or(none), o.objectClass));
  V::ObjectFeatures& f = out.features;
  f.colour = o.colour.c_str();
  f.interval = {static_cast<CORBA::Short>(o.intervalLo), static_cast<CORBA::Short>(o.intervalHi)};
  f.uncertainty = o.uncertainty;
  f.area = o.area;
  f.blobCount = 1;
  f.dominant = V::Blob{};
  f.dominant.area = o.area;
  f.dominant.bbox = {o.bbox.x, o.bbox.y, o.bbox.width, o.bbox.height};
  f.dominant.centroid = {o.centroid.x, o.centroid.y};
  for (int k = 0; k < 7; ++k) {
    f.dominant.hu[k] = o.hu[k];
    f.dominant.central[k] = 0;
  }
  f.dominant.dominant = true;
  f.extent = f.dominant;
  f.groupedBlobs = 1;
  const PixelRect box = o.extent.value_or(o.bbox);
  out.extent = {box.x, box.y, box.width, box.height};
  f.metric = V::MetricFeatures{};
  if (o.metric)
    f.metric = {true, o.metric->x, o.metric->y, o.metric->z, o.metric->height, o.metric->width,
                o.metric->depthUncertainty.value_or(0), o.metric->sizeUncertainty.value_or(0), 0, 0};
  return out;
}

namespace {

V::Point3 toPoint3(const cv::Point3d& p) { return {p.x, p.y, p.z}; }

}  // namespace

V::ClassModel toIdl(const ClassModel& model) {
  V::ClassModel out;
  out.name = model.name.c_str();
  out.shape = toIdl(model.shape);
  const std::vector<std::string>& dimensions = dimensionsOf(model.shape);
  out.sizes.length(static_cast<CORBA::ULong>(dimensions.size()));
  for (std::size_t k = 0; k < dimensions.size(); ++k) {
    const SizeRange& range = model.sizes.at(dimensions[k]);
    out.sizes[k] = {dimensions[k].c_str(), range.min, range.max};
  }
  out.featurePoints.length(static_cast<CORBA::ULong>(model.featurePoints.size()));
  for (std::size_t k = 0; k < model.featurePoints.size(); ++k)
    out.featurePoints[k] = {model.featurePoints[k].name.c_str(), toPoint3(model.featurePoints[k].at)};
  out.graspPosition = toPoint3(model.grasp.position);
  const cv::Vec3d& rpy = model.grasp.rpyDegrees;
  out.graspRpyDegrees = {rpy[0], rpy[1], rpy[2]};
  return out;
}

}  // namespace fv::corba
