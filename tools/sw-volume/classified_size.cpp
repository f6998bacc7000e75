#include "sw-volume/classified_size.h"

#include "compositor/classified_volume.h"

namespace sw::tools {

ClassifiedSize classifiedSize(const volume::Volume& volume, const volume::TransferFunction& tf) {
  const compositor::TfTable table(tf, compositor::tableSizeFor(volume.type()));
  ClassifiedSize size;
  size.tableBytes = table.memoryBytes();
  for (int axis = 0; axis < 3; ++axis)
    size.perAxis[static_cast<size_t>(axis)] =
        compositor::ClassifiedVolume(volume, table, axis).memoryBytes();
  return size;
}

}  // namespace sw::tools
