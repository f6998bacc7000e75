#pragma once
// Streaming a file's samples without holding the volume: the display uploads a volume to the
// compositors chunk by chunk, straight from the file (raw or gzip-decoded; a DICOM series slice
// by slice, decoded by GDCM), converted exactly as loading converts it. The receiver allocates
// Volume(type, dims, spacing) from the description, sets its info, copies the chunks in order, and
// calls finishVolume(volume, report) with the returned report: it then holds what loadVolume(spec)
// returns.
//
// Memory is bounded, independent of the volume's size: one chunk buffer of
// min(chunkBytes, byteSize()) bytes, at most 4 MiB of stored samples (awaiting conversion,
// or skipped), and the gzip decoder's input buffer and state (about 300 KiB); for a DICOM series,
// one decoded slice and its file instead (dicom_slice_reader.h). No Volume is allocated.

#include <cstddef>
#include <functional>

#include "volume/load_options.h"
#include "volume/sample_reader.h"
#include "volume/volume_description.h"

namespace sw::volume {

// Receives consecutive chunks of the loaded samples; `data` is valid during the call only.
using SampleSink = std::function<void(const void* data, size_t bytes)>;

// Calls sink with consecutive chunks of the samples of a file-backed description (from
// describeVolume), exactly what Volume::data() of loadVolume(description.spec) holds: host
// byte order, loaded type. Every chunk holds exactly chunkBytes bytes except the last, which
// holds the rest (chunks need not end on a sample boundary); together they are byteSize()
// bytes. chunkBytes must be positive. A file that is shorter than its header promises, or
// corrupt, throws the sw::Error loading would throw, possibly after some chunks were sent.
// Progress is "uploading <file>", shown as loading shows it. A synthetic description is a
// programming error (the receiver generates those itself).
SampleReport streamSamples(const VolumeDescription& description, const LoadOptions& options,
                           size_t chunkBytes, const SampleSink& sink);

}  // namespace sw::volume
