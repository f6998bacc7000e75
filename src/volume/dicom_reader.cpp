// DICOM series through GDCM (docs/dicom.md): describeDicom scans the headers
// (dicom_series.h); the samples are read slice by slice by DicomSliceReader
// (dicom_slice_reader.h), from readVolume and streamSamples alike.

#include <cstdio>
#include <memory>

#include "core/parse.h"
#include "volume/dicom_series.h"
#include "volume/formats.h"
#include "volume/volume_loader.h"

namespace sw::volume {

namespace {

// Six digits: a direction cosine or a position in mm needs no more to be recognised.
std::string vecText(const glm::dvec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
  return text;
}

// Reported, not applied (docs/rendering-contract.md, "Volume placement").
std::string orientationText(const DicomSeries& s) {
  return "DICOM patient space (LPS, mm): x along " + vecText(s.rowDirection) + ", y along " +
         vecText(s.columnDirection) + ", z along " + vecText(s.normal) +
         "; first voxel centre at " + vecText(s.slices.front().position);
}

std::string seriesNote(const DicomSeries& s) {
  std::string note = s.rescaled ? std::string() : conversionClause(s.stored);
  appendClause(note, "series " + s.seriesUid + ", " + std::to_string(s.slices.size()) +
                         " slices, " + s.transferSyntax);
  if (!s.note.empty()) appendClause(note, s.note);
  return note;
}

}  // namespace

VolumeDescription describeDicom(const std::string& path, const LoadOptions& options) {
  auto series = std::make_shared<const DicomSeries>(scanDicomSeries(path, options));
  const DicomSeries& s = *series;
  VolumeDescription d;
  d.spec = path;
  d.type = s.loadedType();
  d.dims = Dims{s.columns, s.rows, static_cast<int64_t>(s.slices.size())};
  d.spacing = s.spacing;
  checkVolumeBudget(d.dims, d.type, options.memoryBudgetBytes, path);
  d.info.source = path;
  d.info.format = "dicom";
  d.info.orientation = orientationText(s);
  // Image Orientation / Position (Patient) are LPS: columns x, y (the row and column
  // directions) and the stacking normal, each times its spacing.
  d.info.rasFromVoxel =
      rasFromLps(glm::dmat3(s.rowDirection * s.spacing.x, s.columnDirection * s.spacing.y,
                            s.normal * s.spacing.z),
                 s.slices.front().position);
  d.info.note = seriesNote(s);
  d.info.window = s.window;
  d.source.path = s.slices.front().path;
  d.layout.type = s.rescaled ? StoredType::kFloat32 : s.stored;
  d.layout.dims = d.dims;
  d.layout.spacing = d.spacing;
  d.dicom = std::move(series);
  return d;
}

Volume readDicom(const std::string& path, const LoadOptions& options) {
  return readVolume(describeDicom(path, options), options);
}

}  // namespace sw::volume
