#include "volume/volume_loader.h"

#include <string_view>

#include "core/check.h"
#include "volume/dicom_slice_reader.h"
#include "volume/sample_reader.h"
#include "volume/synthetic.h"

namespace sw::volume {

Volume loadVolume(const std::string& spec, const LoadOptions& options) {
  return readVolume(describeVolume(spec, options), options);
}

namespace {

// --orientation header (world_axes.h): the file's volume on the header's axes.
Volume ordered(Volume volume, const VolumeDescription& description) {
  if (description.order.identity()) return volume;
  return reorderAxes(volume, description.order);
}

// `reader` (a SampleReader or a DicomSliceReader) has checked the budget: the volume is
// allocated, filled and finished as the description says.
template <class Reader>
Volume readAll(Reader& reader, const VolumeDescription& description) {
  // Not zero-filled: the reader writes every sample or fails, and the pages it never reaches
  // (a file that ends early) are never touched.
  Volume volume(description.type, description.dims, description.spacing, Volume::ForOverwrite{});
  reader.read(volume.data(), volume.byteSize());
  const SampleReport report = reader.finish();
  volume.info = description.info;
  finishVolume(volume, report);
  return volume;
}

}  // namespace

Volume readVolume(const VolumeDescription& description, const LoadOptions& options) {
  if (description.synthetic) {
    SW_CHECK(description.spec.rfind(kSyntheticPrefix, 0) == 0);
    return makeSynthetic(std::string_view(description.spec).substr(kSyntheticPrefix.size()),
                         options);
  }
  const std::string label = "loading " + baseName(description.spec);
  if (description.dicom) {
    DicomSliceReader reader(*description.dicom, options, label);
    return ordered(readAll(reader, description), description);
  }
  SW_CHECK(loadedType(description.layout.type) == description.type);
  SW_CHECK(description.layout.dims == description.dims);
  // The reader checks the budget before the volume is allocated.
  SampleReader reader(description.source, description.layout, options, description.spec, label);
  return ordered(readAll(reader, description), description);
}

}  // namespace sw::volume
