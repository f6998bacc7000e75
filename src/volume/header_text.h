#pragma once
// Small text helpers the text-header readers (NRRD, MetaImage) share.

#include <string>
#include <string_view>
#include <vector>

namespace sw::volume {

// ASCII lowercase, for field names and keywords that headers spell in any case.
std::string lowercase(std::string_view text);

// The whitespace-separated words of `text`, views into it.
std::vector<std::string_view> words(std::string_view text);

}  // namespace sw::volume
