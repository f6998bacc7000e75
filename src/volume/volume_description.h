#pragma once
// What a volume is, known from its header alone: loadVolume = describeVolume, then read the
// samples it points to (readVolume, volume_loader.h). A process that only forwards a volume
// (the display uploading it to the compositors) describes it and streams its samples
// (volume_stream.h) without ever holding it; the receiver rebuilds it from the description's
// type, dims, spacing and info and the samples, then calls finishVolume (sample_reader.h).

#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>
#include <string>

#include "volume/load_options.h"
#include "volume/sample_reader.h"
#include "volume/volume.h"
#include "volume/world_axes.h"

namespace sw::volume {

struct DicomSeries;

struct VolumeDescription {
  std::string spec;        // what the user gave: a path or synthetic:NAME[:DIMS]
  bool synthetic = false;  // generated, not read: a receiver regenerates it from `spec`
  SampleType type = SampleType::kUint8;  // as loaded (after any conversion to float32)
  Dims dims;
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  // As the loaded Volume carries it, except for the clauses only the samples decide (the
  // float64 overflow count and the NaN/infinite counts), which finishVolume adds.
  VolumeInfo info;
  SampleSource source;  // files only: where the samples are and how they are stored
  SampleLayout layout;
  // Volumes in the file (its 4-D axis); the description is of options.timepoint's alone.
  int64_t timepoints = 1;
  // A DICOM series (dicom_series.h): its samples are those of its slices' files, decoded by
  // GDCM, not `source`; null for every other format.
  std::shared_ptr<const DicomSeries> dicom;
  // How the loaded volume's axes are reordered from the file's (--orientation header); dims,
  // spacing and info above are the file's, orderedDims(dims, order) those of the volume.
  AxisOrder order;

  // Bytes of the loaded samples: what Volume::byteSize() of the loaded volume is.
  uint64_t byteSize() const { return static_cast<uint64_t>(dims.count()) * bytesPerSample(type); }
};

// Reads the header (bounded, as loading does) of a file, or parses a synthetic spec, and
// makes every check loadVolume makes before it reads a sample, with the same sw::Error
// messages: dispatch, header syntax and values, the memory budget of the loaded volume
// against options.memoryBudgetBytes, and a plain file's size. (The budget is that of the
// process that will hold the volume: an uploader passes the receivers' budget.) A gzip
// stream is not decoded beyond its header, so that one that ends early is found when its
// samples are read, as when loading. With options.orientation kHeader it also sets `order`
// (world_axes.h): a header without an anatomical orientation is an error, and the budget
// then holds the file's volume and its reordered copy.
VolumeDescription describeVolume(const std::string& spec, const LoadOptions& options);

// For the readers: the description of a file's samples at `source`, laid out as `layout`,
// whose header is `path` in `format`. info.note is the conversion clause (if the type
// converts), then `note`. Runs checkSamples(), naming `path` where the budget is exceeded.
VolumeDescription describeSamples(const std::string& path, const std::string& format,
                                  const SampleSource& source, const SampleLayout& layout,
                                  const LoadOptions& options, const std::string& orientation,
                                  const std::string& note);

}  // namespace sw::volume
