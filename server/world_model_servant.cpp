#include "server/world_model_servant.hpp"

#include <iostream>

#include "skills/errors.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

namespace {

/// Runs a query, every failure mapped to InvalidArgument with its reason
/// (the only exception these operations may raise) or INTERNAL.
template <class Query>
V::StoredObjects* answer(Query&& query) {
  try {
    std::vector<ObjectSighting> found = query();
    auto* out = new V::StoredObjects;
    out->length(static_cast<CORBA::ULong>(found.size()));
    for (std::size_t k = 0; k < found.size(); ++k) (*out)[k] = toIdl(found[k]);
    return out;
  } catch (const InvalidInput& e) {
    throw V::InvalidArgument(e.what());
  } catch (const std::exception& e) {
    std::cerr << "WorldModel: " << e.what() << "\n";
    throw CORBA::INTERNAL(0, CORBA::COMPLETED_NO);
  }
}

void requireLimit(CORBA::Long limit) {
  if (limit < 1 || limit > 1000) throw InvalidInput("limit must be in [1,1000], got " + std::to_string(limit));
}

}  // namespace

V::StoredObject toIdl(const ObjectSighting& s) {
  const ObjectRecord& o = s.object;
  V::StoredObject out;
  out.id = o.id;
  out.container = o.container.c_str();
  out.objectClass = o.objectClass.c_str();
  out.ageSeconds = s.ageSeconds;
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
  f.metric = V::MetricFeatures{};
  if (o.metric)
    f.metric = {true, o.metric->x, o.metric->y, o.metric->z, o.metric->height, o.metric->width,
                o.metric->depthUncertainty.value_or(0), o.metric->sizeUncertainty.value_or(0), 0};
  return out;
}

WorldModelServant::WorldModelServant(const std::string& path) : world_(path) {}

V::StoredObjects* WorldModelServant::latestInContainer(const char* container, const char* colour, CORBA::Long limit) {
  return answer([&] {
    requireLimit(limit);
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<ObjectSighting> found;
    for (ObjectSighting& s : world_.latestObjectsIn(container))
      if ((!*colour || s.object.colour == colour) && static_cast<CORBA::Long>(found.size()) < limit)
        found.push_back(std::move(s));
    return found;
  });
}

V::StoredObjects* WorldModelServant::latestOfClass(const char* objectClass, CORBA::Long limit) {
  return answer([&] {
    requireLimit(limit);
    std::lock_guard<std::mutex> lock(mutex_);
    return world_.objectsOfClass(objectClass, limit);
  });
}

}  // namespace fv::corba
