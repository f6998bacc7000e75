#pragma once
// Reading the small text files the tools take (display configurations, transfer functions,
// tracker recordings) with every length bounded: only a regular file is read, so a FIFO, a
// device such as /dev/zero or a folder is refused at once (opened without blocking, then
// checked with fstat, so nothing waits for a writer), and a file larger than the caller's
// limit is refused before it is read (and never more than limit + 1 bytes are read, should
// it grow meanwhile). Errors are sw::Error naming the path.

#include <cstdint>
#include <string>
#include <string_view>

namespace sw {

// Opens `path` read-only and checks that it is a regular file; returns the descriptor (the
// caller closes it), blocking again for reads. `what` names the file in messages ("the
// display configuration"): "PATH: cannot open WHAT: <reason>", "PATH: not a regular file".
int openRegularFile(const std::string& path, const std::string& what);

// The whole file, at most maxBytes; larger is "PATH: WHAT is larger than <maxBytes>".
std::string readTextFile(const std::string& path, uint64_t maxBytes, const std::string& what);

// "4 MiB", "100 bytes": a byte limit for messages.
std::string byteLimitText(uint64_t bytes);

// A short printable rendering of text from a file for messages: at most maxChars characters,
// anything unprintable written as \xHH, "..." when cut. Messages never echo more of a file.
std::string printableExcerpt(std::string_view bytes, size_t maxChars = 40);

}  // namespace sw
