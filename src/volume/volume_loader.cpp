#include "volume/volume_loader.h"

#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "volume/formats.h"
#include "volume/synthetic.h"

namespace sw::volume {

namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  if (text.size() < suffix.size()) return false;
  std::string tail = text.substr(text.size() - suffix.size());
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

}  // namespace

Volume loadVolume(const std::string& spec, const LoadOptions& options) {
  const std::string kSynthetic = "synthetic:";
  if (spec.rfind(kSynthetic, 0) == 0) return makeSynthetic(spec.substr(kSynthetic.size()), options);
  if (spec.empty()) fail("--volume", "no volume given");
  std::error_code error;
  if (!std::filesystem::exists(spec, error))
    fail(spec,
         "no such file (or give synthetic:NAME, NAME one of engine, marschner-lobb, "
         "sphere, fog, shepp-logan)");
  if (std::filesystem::is_directory(spec, error)) fail(spec, "is a folder, not a volume file");
  if (options.raw.dims || options.raw.type || endsWith(spec, ".raw")) return readRaw(spec, options);
  if (endsWith(spec, ".nrrd") || endsWith(spec, ".nhdr")) return readNrrd(spec, options);
  if (endsWith(spec, ".nii") || endsWith(spec, ".nii.gz")) return readNifti(spec, options);
  if (endsWith(spec, ".den")) return readDen(spec, options);
  fail(spec,
       "unknown volume format (expected .nrrd .nhdr .nii .nii.gz .den, or .raw with "
       "--raw-dims and --raw-type)");
}

}  // namespace sw::volume
