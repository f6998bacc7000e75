#include "volume/volume_description.h"

#include <cctype>
#include <filesystem>
#include <string_view>

#include "core/error.h"
#include "volume/dicom_series.h"
#include "volume/formats.h"
#include "volume/memory_budget.h"
#include "volume/synthetic.h"

namespace sw::volume {

namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  if (text.size() < suffix.size()) return false;
  std::string tail = text.substr(text.size() - suffix.size());
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

VolumeDescription describeByFormat(const std::string& spec, const LoadOptions& options) {
  if (spec.rfind(kSyntheticPrefix, 0) == 0)
    return describeSynthetic(std::string_view(spec).substr(kSyntheticPrefix.size()), options);
  if (spec.empty()) fail("--volume", "no volume given");
  std::error_code error;
  if (!std::filesystem::exists(spec, error))
    fail(spec,
         "no such file (or give synthetic:NAME, NAME one of engine, marschner-lobb, "
         "sphere, fog, shepp-logan)");
  // A folder is a DICOM series (docs/dicom.md): no other format is one.
  if (std::filesystem::is_directory(spec, error)) return describeDicom(spec, options);
  if (options.raw.dims || options.raw.type || endsWith(spec, ".raw"))
    return describeRaw(spec, options);
  if (endsWith(spec, ".nrrd") || endsWith(spec, ".nhdr")) return describeNrrd(spec, options);
  if (endsWith(spec, ".nii") || endsWith(spec, ".nii.gz")) return describeNifti(spec, options);
  if (endsWith(spec, ".mha") || endsWith(spec, ".mhd")) return describeMetaImage(spec, options);
  if (endsWith(spec, ".den")) return describeDen(spec, options);
  // DICOM files are often named without an extension (IM000001): their magic tells.
  if (endsWith(spec, ".dcm") || hasDicomMagic(spec)) return describeDicom(spec, options);
  fail(spec,
       "unknown volume format (expected .nrrd .nhdr .nii .nii.gz .mha .mhd .den, a DICOM file "
       "or folder, or .raw with --raw-dims and --raw-type)");
}

// --orientation header: the order that puts the header's anatomy on world axes, checked
// against the budget for the copy reordering makes.
void orderByHeader(VolumeDescription& description, const LoadOptions& options) {
  if (!description.info.rasFromVoxel)
    fail(description.spec,
         "--orientation header: this " + description.info.format +
             " volume has no anatomical orientation in its header; use --orientation voxel, "
             "or give the volume an oriented header (NIfTI "
             "sform/qform, NRRD space directions in an anatomical space, MetaImage "
             "TransformMatrix, DICOM)");
  description.order = axisOrderFromHeader(*description.info.rasFromVoxel, description.spec);
  std::string& text = description.info.orientation;
  const std::string reported = " (reported, not applied)";
  if (text.size() >= reported.size() &&
      text.compare(text.size() - reported.size(), reported.size(), reported) == 0)
    text.resize(text.size() - reported.size());
  text += " (applied: --orientation header)";
  appendClause(description.info.note, axisOrderClause(description.order));
  if (description.order.identity()) return;
  checkMemoryTotal({{"the volume as the file stores it", description.byteSize()},
                    {"its copy on the header's axes", description.byteSize()}},
                   options.memoryBudgetBytes, description.spec,
                   "or use --orientation voxel, which needs no copy");
}

}  // namespace

VolumeDescription describeVolume(const std::string& spec, const LoadOptions& options) {
  VolumeDescription description = describeByFormat(spec, options);
  if (options.orientation == Orientation::kHeader) orderByHeader(description, options);
  // Readers of 4-D files check the timepoint against their count; every other volume is one.
  if (description.timepoints == 1 && options.timepoint != 0) {
    SampleSource unused;
    selectTimepoint(unused, 0, 1, options.timepoint, spec);
  }
  return description;
}

VolumeDescription describeSamples(const std::string& path, const std::string& format,
                                  const SampleSource& source, const SampleLayout& layout,
                                  const LoadOptions& options, const std::string& orientation,
                                  const std::string& note) {
  checkSamples(source, layout, options, path);
  VolumeDescription description;
  description.spec = path;
  description.type = loadedType(layout.type);
  description.dims = layout.dims;
  description.spacing = layout.spacing;
  description.info.source = path;
  description.info.format = format;
  description.info.orientation = orientation;
  description.info.note = conversionClause(layout.type);
  if (!note.empty()) appendClause(description.info.note, note);
  description.source = source;
  description.layout = layout;
  return description;
}

}  // namespace sw::volume
