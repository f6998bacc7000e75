#pragma once
// Where a header's detached sample file is, shared by the NRRD ("data file") and MetaImage
// ("ElementDataFile") readers. The data must lie in the header's folder or below it: a
// header from elsewhere must not make the renderer read (and show) any file it can name
// (docs/rendering-contract.md). So the name must be relative, without "..", and where it
// really is (symbolic links followed) must be inside the header's real folder.

#include <string>

namespace sw::volume {

// The path of the data file `name` that the header `headerPath` names at `where` (its
// "file:line: field"). sw::Error, naming `where` and the name, when it is absolute, leads
// out of the folder, or does not exist ("... (named on line N) does not exist" names
// `headerPath` and `namedOn`).
std::string confinedDataFile(const std::string& headerPath, const std::string& name,
                             const std::string& where, const std::string& namedOn);

}  // namespace sw::volume
