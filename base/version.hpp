#pragma once
// The version of this build (CMake's project version): `friend-vision
// --version`, the Debian package, and every skill's `version` attribute.
namespace fv {

const char* version();

}  // namespace fv
