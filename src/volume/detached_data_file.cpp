#include "volume/detached_data_file.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "volume/sample_reader.h"

namespace sw::volume {

std::string confinedDataFile(const std::string& headerPath, const std::string& name,
                             const std::string& where, const std::string& namedOn) {
  const std::filesystem::path named(name);
  const std::string quoted = "'" + printableExcerpt(name.data(), name.size()) + "'";
  const std::string remedy =
      "; detached data must lie in the header's folder or below it (move the data there)";
  if (named.is_absolute()) fail(where, quoted + " is an absolute path" + remedy);
  for (const auto& part : named)
    if (part == "..") fail(where, quoted + " leads outside the header's folder" + remedy);
  const std::filesystem::path folder = std::filesystem::path(headerPath).parent_path();
  const std::string dataPath = (folder / named).string();
  std::error_code error;
  if (!std::filesystem::exists(dataPath, error))
    fail(headerPath,
         "detached data file '" + dataPath + "' (named " + namedOn + ") does not exist");
  // Symbolic links are followed: where the file really is must be inside the folder too.
  const auto realFolder = std::filesystem::canonical(folder.empty() ? "." : folder, error);
  const auto realData =
      error ? std::filesystem::path() : std::filesystem::canonical(dataPath, error);
  if (error)
    fail(headerPath, "cannot resolve detached data file '" + dataPath + "': " + error.message());
  const auto folderEnd =
      std::mismatch(realFolder.begin(), realFolder.end(), realData.begin(), realData.end()).first;
  if (folderEnd != realFolder.end())
    fail(where, quoted + " leads outside the header's folder (through a symbolic link, to " +
                    printableExcerpt(realData.string().data(), realData.string().size(), 200) +
                    ")" + remedy);
  return dataPath;
}

}  // namespace sw::volume
