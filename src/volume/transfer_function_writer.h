#pragma once
// Writing a transfer function in the file format TransferFunction::fromFile reads
// (transfer_function.h, docs/rendering-contract.md): a comment line saying what the file is,
// then one control point v:r:g:b:a per line, each number in its shortest round-trip form, so
// that reading the file back gives the very same control points (tests/unit/volume
// transfer_function_writer_test.cpp checks the round trip).

#include <string>

#include "volume/transfer_function.h"

namespace sw::volume {

// The file's whole text.
std::string transferFunctionFileText(const TransferFunction& tf);

// Writes the file whole or not at all (core/atomic_file.h); throws sw::Error naming the path.
void writeTransferFunctionFile(const TransferFunction& tf, const std::string& path);

}  // namespace sw::volume
