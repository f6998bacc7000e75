#pragma once
// The one entry point programs use: PATH or synthetic:NAME[:NXxNYxNZ], dispatched by the
// file name's extension (.nrrd .nhdr .nii .nii.gz .mha .mhd .den .raw; a folder, a .dcm file or
// one with DICOM's magic is a DICOM series; a raw file needs options.raw.dims and .type, and
// any file with those options set is read as raw).

#include <string>

#include "volume/load_options.h"
#include "volume/volume.h"
#include "volume/volume_description.h"

namespace sw::volume {

// readVolume(describeVolume(spec, options), options).
Volume loadVolume(const std::string& spec, const LoadOptions& options);

// The finished volume a description describes: its file's samples read in one pass (with
// progress "loading <file>"), or the synthetic volume generated.
Volume readVolume(const VolumeDescription& description, const LoadOptions& options);

}  // namespace sw::volume
