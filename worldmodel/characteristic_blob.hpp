#pragma once
// The characteristic of a segmentation as the World Model stores it from
// schema version 6: a BLOB, a format byte then, per sample, the steps of n
// and of n - n8 from the sample before (zigzag LEB128 varints: the counts
// change little from one increment to the next, and n8 stays close to n).
// 180 samples take a few hundred bytes where their JSON text
// `[[n,n8],...]` takes ~2 kB, a third of a look. Files of version 5 and older keep their JSON text,
// which the reader still reads (worldmodel/README.md, "Schema").
#include <string>
#include <vector>

#include "worldmodel/records.hpp"

namespace fv {

std::vector<unsigned char> encodeCharacteristic(const std::vector<CharacteristicCount>& samples);

/// The samples of a blob encodeCharacteristic wrote. StorageFailure naming
/// `what` for a blob that is not one (an unknown version byte, a number cut
/// short, n8 > n).
std::vector<CharacteristicCount> decodeCharacteristic(const std::vector<unsigned char>& blob, const std::string& what);

}  // namespace fv
