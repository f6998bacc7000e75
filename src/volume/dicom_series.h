#pragma once
// A DICOM series from its headers alone (docs/dicom.md): the files of one Series Instance UID
// in a folder, read through GDCM up to their pixel data, checked to share one geometry and
// one pixel format, and stacked along the slice normal (dicom_slice_stack.h). What the pixel
// data is (its decoding) is dicom_slice_reader.h's.
//
// Bounds: a folder of at most kMaxDicomFiles entries, files of at most
// min(memory budget, kMaxDicomFileBytes) bytes, header values of at most kMaxDicomValueChars
// characters, each checked before GDCM reads the file.

#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

#include "volume/load_options.h"
#include "volume/sample_reader.h"
#include "volume/volume.h"

namespace sw::volume {

inline constexpr int64_t kMaxDicomFiles = 100000;
inline constexpr uint64_t kMaxDicomFileBytes = uint64_t{1} << 30;
inline constexpr size_t kMaxDicomValueChars = 1024;

struct DicomSlice {
  std::string path;
  glm::dvec3 position{0.0};  // Image Position (Patient): the first pixel's centre, mm, LPS
  double slope = 1.0;        // Rescale Slope and Intercept: value = slope * stored + intercept
  double intercept = 0.0;
};

struct DicomSeries {
  std::string where;  // what the user named: the folder or one file of the series
  std::string seriesUid;
  std::vector<DicomSlice> slices;  // first slice first, along the normal
  int64_t columns = 0;             // samples per row: x
  int64_t rows = 0;                // y
  StoredType stored = StoredType::kUint16;
  // Image Orientation (Patient): the directions of increasing column index (x) and row
  // index (y), unit vectors in patient (LPS) space; normal = row x column (z).
  glm::dvec3 rowDirection{1.0, 0.0, 0.0};
  glm::dvec3 columnDirection{0.0, 1.0, 0.0};
  glm::dvec3 normal{0.0, 0.0, 1.0};
  glm::dvec3 spacing{1.0, 1.0, 1.0};   // x, y from Pixel Spacing (its two values swapped), z
  bool rescaled = false;               // some slice's slope or intercept is not the identity
  std::optional<VolumeWindow> window;  // the first slice's first Window Center / Width
  std::string transferSyntax;          // its name, as GDCM spells it
  std::string note;                    // facts for VolumeInfo::note
  // The loaded type: float32 when rescaled (the values are slope * stored + intercept),
  // else the stored type as every reader loads it (sample_reader.h).
  SampleType loadedType() const;
  size_t storedSliceBytes() const {
    return static_cast<size_t>(columns * rows) * storedBytes(stored);
  }
};

// The series `path` names: a folder holding one series (several are an error naming their
// UIDs), or one file of a series (the files of its folder with the same Series Instance UID).
// Files in the folder that are not DICOM images (DICOMDIR, a README) are skipped and counted
// in the note. Throws sw::Error "PATH: problem" (or "FILE: problem") for every bad input.
DicomSeries scanDicomSeries(const std::string& path, const LoadOptions& options);

// Whether the file is a regular file that looks like DICOM Part 10: "DICM" at byte 128.
bool hasDicomMagic(const std::string& path);

}  // namespace sw::volume
