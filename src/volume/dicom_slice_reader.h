#pragma once
// The samples of a DICOM series (dicom_series.h), slice after slice, decoded by GDCM
// (whatever transfer syntax its codecs read) and converted as docs/dicom.md says: the stored
// type as every reader loads it, or, for a rescaled series, float32 slope * stored + intercept
// with each slice's own slope and intercept. It reads like SampleReader (sample_reader.h), so
// that loading and streaming (volume_stream.h) use it alike.
//
// Memory of its own: one slice as GDCM decodes it plus its file's data elements (the file is
// bounded by dicom_series.h), never the volume.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "volume/dicom_series.h"

namespace sw::volume {

class DicomSliceReader {
 public:
  // The caller has checked the loaded volume against the memory budget (describeDicom does).
  DicomSliceReader(const DicomSeries& series, const LoadOptions& options,
                   const std::string& progressLabel);

  SampleType type() const { return mSeries.loadedType(); }
  size_t sampleBytes() const { return bytesPerSample(type()); }
  uint64_t loadedBytes() const { return mSliceBytes * mSeries.slices.size(); }

  // Writes the next `bytes` bytes of loaded samples to `out`: a whole number of samples, at
  // most what is left. A slice GDCM cannot decode, or whose image differs from the series'
  // header, is the sw::Error "FILE: problem".
  void read(void* out, size_t bytes);
  // After the last read.
  SampleReport finish();

 private:
  void decodeNextSlice();

  const DicomSeries& mSeries;
  uint64_t mSliceBytes = 0;  // of one loaded slice
  size_t mNextSlice = 0;
  std::vector<unsigned char> mSlice;  // the current slice, loaded type
  size_t mSliceUsed = 0;              // its bytes already handed out
  std::vector<char> mDecoded;         // the current slice as GDCM decodes it
  uint64_t mDone = 0;
  std::optional<Progress> mProgress;
};

}  // namespace sw::volume
