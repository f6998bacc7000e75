#pragma once
// Volume file readers and the NRRD writer. Each reader is describeX, which reads only the
// header and checks it against the file size and the memory budget, then readVolume
// (volume_loader.h), which reads the samples (raw or gzip, either byte order) into a
// finalized Volume. Both throw sw::Error "PATH: problem" for bad input:
// truncated data, header/size mismatch, unsupported encoding or type, over-budget sizes.
// Orientation (NIfTI qform/sform, NRRD space directions) is reported in Volume::info, never
// applied (docs/rendering-contract.md). Signed and wider integer and float64 samples convert to
// float32, which the contract then normalises by min/max; Volume::info.note says so.

#include <string>

#include "volume/load_options.h"
#include "volume/volume.h"
#include "volume/volume_description.h"

namespace sw::volume {

// .nrrd (attached header) and .nhdr (detached, "data file:" relative to the header).
// Encodings raw, gzip and ascii; "endian:" little or big; spacing from "spacings:" or the
// lengths of "space directions:"; a 4-D file with a 4th axis longer than 1 is a series of
// volumes along it, of which options.timepoint's is read.
Volume readNrrd(const std::string& path, const LoadOptions& options);
// .nii and .nii.gz (single-file NIfTI-1 or NIfTI-2, either byte order), spacing from
// pixdim[1..3]; a 4-D series (dim[4] > 1) gives options.timepoint's volume.
Volume readNifti(const std::string& path, const LoadOptions& options);
// .mha (header and samples in one file, "ElementDataFile = LOCAL") and .mhd (the samples in
// the named file beside it): ITK's MetaImage, raw or zlib (CompressedData), either byte
// order, NDims 2 to 4 (4: a time series), one channel. Spacing from ElementSpacing.
Volume readMetaImage(const std::string& path, const LoadOptions& options);
// A DICOM series (docs/dicom.md): a folder holding one series, or one file of a series (the
// files of its folder with its Series Instance UID), decoded by GDCM. Slices stacked along
// the normal of Image Orientation (Patient) by Image Position (Patient), evenly spaced;
// Rescale Slope / Intercept applied (float32 then); Window Center / Width in info.window.
Volume readDicom(const std::string& path, const LoadOptions& options);
// VolPack .den (uint8, either byte order of the header); spacing 1,1,1.
Volume readDen(const std::string& path, const LoadOptions& options);
// Headerless samples described by options.raw (dims and type required).
Volume readRaw(const std::string& path, const LoadOptions& options);

// The headers alone: readX(path, options) is readVolume(describeX(path, options), options).
VolumeDescription describeNrrd(const std::string& path, const LoadOptions& options);
VolumeDescription describeNifti(const std::string& path, const LoadOptions& options);
VolumeDescription describeMetaImage(const std::string& path, const LoadOptions& options);
VolumeDescription describeDicom(const std::string& path, const LoadOptions& options);
VolumeDescription describeDen(const std::string& path, const LoadOptions& options);
VolumeDescription describeRaw(const std::string& path, const LoadOptions& options);

enum class NrrdEncoding { kRaw, kGzip };

struct NrrdWriteOptions {
  NrrdEncoding encoding = NrrdEncoding::kRaw;
  ByteOrder byteOrder = ByteOrder::kLittle;
  // Write the header to `path` (.nhdr) and the samples beside it ("<stem>.raw" or
  // "<stem>.raw.gz"), referenced by a relative "data file:" line.
  bool detached = false;
};

// Writes the volume with its spacing; all files appear complete or not at all.
void writeNrrd(const Volume& volume, const std::string& path, const NrrdWriteOptions& options);

}  // namespace sw::volume
