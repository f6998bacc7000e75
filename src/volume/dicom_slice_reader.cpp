#include "volume/dicom_slice_reader.h"

#include <gdcmImageReader.h>

#include <algorithm>
#include <cstring>

#include "core/check.h"
#include "core/error.h"
#include "volume/dicom_slice_header.h"

namespace sw::volume {

namespace {

// float32 slope * stored + intercept (in double, rounded once), or stored as float32.
template <class Stored>
void toFloat(const char* stored, size_t count, double slope, double intercept, float* out) {
  for (size_t i = 0; i < count; ++i) {
    Stored value;
    std::memcpy(&value, stored + i * sizeof(Stored), sizeof(Stored));
    out[i] = static_cast<float>(slope * static_cast<double>(value) + intercept);
  }
}

void convertSlice(StoredType type, const char* stored, size_t count, double slope, double intercept,
                  float* out) {
  switch (type) {
    case StoredType::kUint8:
      return toFloat<uint8_t>(stored, count, slope, intercept, out);
    case StoredType::kInt8:
      return toFloat<int8_t>(stored, count, slope, intercept, out);
    case StoredType::kUint16:
      return toFloat<uint16_t>(stored, count, slope, intercept, out);
    case StoredType::kInt16:
      return toFloat<int16_t>(stored, count, slope, intercept, out);
    case StoredType::kUint32:
      return toFloat<uint32_t>(stored, count, slope, intercept, out);
    case StoredType::kInt32:
      return toFloat<int32_t>(stored, count, slope, intercept, out);
    default:
      SW_CHECK(false && "DICOM samples are 8, 16 or 32-bit integers");
  }
}

// The decoded image must be what the header promised (GDCM may read a pixel module that
// disagrees with the tags the series was described from only in a damaged file).
void checkImage(const gdcm::Image& image, const DicomSeries& s, const std::string& path) {
  const gdcm::PixelFormat& pf = image.GetPixelFormat();
  const bool sameSize = image.GetColumns() == static_cast<unsigned>(s.columns) &&
                        image.GetRows() == static_cast<unsigned>(s.rows) &&
                        (image.GetNumberOfDimensions() == 2 || image.GetDimension(2) == 1);
  const bool samePixels = pf.GetSamplesPerPixel() == 1 &&
                          pf.GetBitsAllocated() == 8 * storedBytes(s.stored) &&
                          (pf.GetPixelRepresentation() == 1) ==
                              (s.stored == StoredType::kInt8 || s.stored == StoredType::kInt16 ||
                               s.stored == StoredType::kInt32);
  if (!sameSize || !samePixels)
    fail(path, "GDCM decodes an image of " + std::to_string(image.GetColumns()) + " x " +
                   std::to_string(image.GetRows()) + " pixels, " +
                   std::to_string(pf.GetBitsAllocated()) + " bits, where the series is " +
                   std::to_string(s.columns) + " x " + std::to_string(s.rows) + ", " +
                   storedTypeName(s.stored));
  if (image.GetBufferLength() != s.storedSliceBytes())
    fail(path, "GDCM decodes " + std::to_string(image.GetBufferLength()) +
                   " bytes of pixel data, expected " + std::to_string(s.storedSliceBytes()));
}

}  // namespace

DicomSliceReader::DicomSliceReader(const DicomSeries& series, const LoadOptions& options,
                                   const std::string& progressLabel)
    : mSeries(series),
      mSliceBytes(static_cast<uint64_t>(series.columns * series.rows) * sampleBytes()) {
  SW_CHECK(!series.slices.empty());
  if (options.progress) mProgress.emplace(progressLabel, loadedBytes());
}

void DicomSliceReader::decodeNextSlice() {
  SW_CHECK_LT(mNextSlice, mSeries.slices.size());
  const DicomSlice& slice = mSeries.slices[mNextSlice++];
  silenceGdcm();
  gdcm::ImageReader reader;
  reader.SetFileName(slice.path.c_str());
  if (!reader.Read()) fail(slice.path, "GDCM cannot read the image (a damaged file?)");
  const gdcm::Image& image = reader.GetImage();
  checkImage(image, mSeries, slice.path);
  mDecoded.resize(mSeries.storedSliceBytes());
  if (!image.GetBuffer(mDecoded.data()))
    fail(slice.path,
         "GDCM cannot decode the pixel data (transfer syntax " + mSeries.transferSyntax + ")");
  mSlice.resize(static_cast<size_t>(mSliceBytes));
  const size_t count = static_cast<size_t>(mSeries.columns * mSeries.rows);
  if (!mSeries.rescaled && !convertsToFloat(mSeries.stored))
    std::memcpy(mSlice.data(), mDecoded.data(), mSlice.size());
  else
    convertSlice(mSeries.stored, mDecoded.data(), count, slice.slope, slice.intercept,
                 reinterpret_cast<float*>(mSlice.data()));
  mSliceUsed = 0;
}

void DicomSliceReader::read(void* out, size_t bytes) {
  SW_CHECK_EQ(bytes % sampleBytes(), size_t{0});
  SW_CHECK_LE(mDone + bytes, loadedBytes());
  auto* target = static_cast<unsigned char*>(out);
  while (bytes > 0) {
    if (mSliceUsed == mSlice.size()) decodeNextSlice();
    const size_t piece = std::min(bytes, mSlice.size() - mSliceUsed);
    std::memcpy(target, mSlice.data() + mSliceUsed, piece);
    mSliceUsed += piece;
    target += piece;
    bytes -= piece;
    mDone += piece;
    if (mProgress) mProgress->update(mDone);
  }
}

SampleReport DicomSliceReader::finish() {
  SW_CHECK_EQ(mDone, loadedBytes());
  if (mProgress) mProgress->finish();
  return {};
}

}  // namespace sw::volume
