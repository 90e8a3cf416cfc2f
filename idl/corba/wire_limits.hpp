#pragma once
// The limits of what comes over the wire (docs/idl.md, "Limits"), checked
// before anything is allocated or computed from it. The defaults suit the
// Bumblebee's 1024x768 pairs many times over; `serve --max-...` sets them
// once at start, before the ORB serves a call (they are read without a
// lock afterwards).
namespace fv::corba {

struct WireLimits {
  /// Largest side and pixel count of an image or a ROI.
  unsigned maxImageSide = 8192;
  unsigned long long maxImagePixels = 8ull * 1024 * 1024;
  /// A segmentation: objects, blobs per object, and all of its object
  /// masks together (one of the ROI's size each): without the last, 180
  /// masks of 8 Mpx, each two runs long, would make an 18 kB request decode
  /// 1.5 GB.
  unsigned maxObjects = 180;
  unsigned maxBlobsPerObject = 4096;
  unsigned long long maxSegmentationMaskPixels = 64ull * 1024 * 1024;
  /// Names: containers, classes, colours, sources, calibration ids.
  unsigned maxNameBytes = 256;
};

/// The limits in force (the defaults until setWireLimits).
const WireLimits& wireLimits();

/// Whether a w x h image is past the side or pixel limit.
bool exceedsImageLimits(unsigned long long w, unsigned long long h);

/// Replaces the limits; InvalidInput naming the field when one is outside
/// what the code can honour (e.g. an image side past 32767, a limit of 0).
void setWireLimits(const WireLimits& limits);

/// The giopMaxMsgSize that lets an image at the pixel limit through as BGR8
/// (3 bytes a pixel) with 8 MiB for the rest of the message: 32 MiB for the
/// defaults. A caller then gets InvalidArgument naming the limit, never
/// MARSHAL.
unsigned long messageBytesFor(const WireLimits& limits);

}  // namespace fv::corba
