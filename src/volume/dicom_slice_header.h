#pragma once
// One DICOM file's header as a series needs it (docs/dicom.md), read by GDCM up to the pixel
// data. Every value is bounded (kMaxDicomValueChars) before it is converted, and checked;
// the GDCM reader is dropped once the facts are out, so that scanning a folder holds one
// file's header at a time.

#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string>

#include "volume/dicom_series.h"

namespace sw::volume {

// What every slice of one series must share.
struct DicomSliceFormat {
  int64_t columns = 0, rows = 0, bitsAllocated = 0, pixelRepresentation = 0;
  std::string photometric;
  glm::dvec3 rowDirection{0.0}, columnDirection{0.0};  // unit vectors (checked)
  double rowSpacing = 1.0, columnSpacing = 1.0;        // Pixel Spacing's two values, in its order
  bool pixelSpacing = false;                           // given (else 1 x 1)
  int transferSyntax = -1;                             // GDCM's TSType
  std::string transferSyntaxName;                      // "RLE Lossless (1.2.840.10008.1.2.5)"
};

struct DicomSliceHeader {
  DicomSliceFormat format;
  DicomSlice slice;  // path, Image Position (Patient), Rescale Slope and Intercept
  std::optional<VolumeWindow> window;  // the first Window Center / Width
  std::string windowNote;              // why a window was ignored
  double sliceSpacing = 0.0;  // Spacing Between Slices, else Slice Thickness; 0 when neither
};

struct DicomFile {
  std::string path;
  bool image = false;     // GDCM reads it and it has Rows; otherwise nothing else is set
  std::string seriesUid;  // of an image
  std::optional<DicomSliceHeader> header;  // of an image whose header is good, else `error`
  std::string error;                       // the sw::Error message its header gives
};

// Reads `path`'s header. A file larger than kMaxDicomFileBytes (or the memory budget) is an
// error thrown at once; a bad header of an image is kept in `error`, so that a file of
// another series in the folder does not stop this one.
DicomFile readDicomFile(const std::string& path, const LoadOptions& options);

// Turns GDCM's own warnings and errors on stderr off (once per process): every problem the
// DICOM files have is one sw::Error line, and GDCM's lines ("Requesting too much data.
// Truncating result") would come beside it. Called before any GDCM reading.
void silenceGdcm();

// The dtype of the stored samples: Bits Allocated 8, 16 or 32, signed or not.
StoredType storedTypeOf(const DicomSliceFormat& format);

}  // namespace sw::volume
