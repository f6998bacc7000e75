#pragma once
// The one entry point programs use: PATH or synthetic:NAME[:NXxNYxNZ], dispatched by the
// file name's extension (.nrrd .nhdr .nii .nii.gz .den .raw; a raw file needs
// options.raw.dims and .type, and any file with those options set is read as raw).

#include <string>

#include "volume/load_options.h"
#include "volume/volume.h"

namespace sw::volume {

Volume loadVolume(const std::string& spec, const LoadOptions& options);

}  // namespace sw::volume
