#pragma once
// IDL <-> regions of interest: a container's ROI and its corners, where a
// ROI came from.
#include <optional>

#include "idl/friend_vision.hh"
#include "skills/roi/container_locator.hpp"
#include "worldmodel/records.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// Where a ROI came from, as the World Model names it.
RoiSource toRoiSource(V::RoiSource source);

/// How a container was found, as the IDL says it; a container's ROI is
/// never found by CLICK (InvalidInput).
V::RoiMethod toIdl(FindPath path);
FindPath toFindPath(V::RoiMethod method);

/// A container's ROI from the wire: box, corners (4), inliers, confidence
/// (no pose: the servant keeps it).
ContainerRoi toContainerRoi(const V::ROI& roi);
/// What fromContainer answers for a found container.
V::ROI toIdl(const ContainerRoi& roi);
/// A container's last-seen corners from the wire: none (empty) or 4 finite
/// points; InvalidInput otherwise.
std::optional<ContainerLocator::Corners> toCorners(const V::Points& points);
V::Points toIdl(const std::optional<ContainerLocator::Corners>& corners);

}  // namespace fv::corba
