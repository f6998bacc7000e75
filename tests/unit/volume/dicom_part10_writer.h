#pragma once
// A minimal DICOM Part 10 writer for the tests (explicit VR little endian, written byte by
// byte from PS3.5 and PS3.10, sharing nothing with GDCM or the reader under test): a 128-byte
// preamble, "DICM", the file meta group, then the data set's elements in ascending tag order.

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sw::volume::test {

class DicomPart10Writer {
 public:
  // Data set elements; the writer sorts them by tag.
  void text(uint16_t group, uint16_t element, const char* vr, std::string value) {
    // Even lengths: UI pads with NUL, the other text VRs with a space.
    if (value.size() % 2) value += std::strcmp(vr, "UI") == 0 ? '\0' : ' ';
    mElements[{group, element}] = {vr, std::vector<uint8_t>(value.begin(), value.end())};
  }
  void us(uint16_t group, uint16_t element, uint16_t value) {
    mElements[{group, element}] = {
        "US", {static_cast<uint8_t>(value & 0xff), static_cast<uint8_t>(value >> 8)}};
  }
  void pixels(const std::vector<uint16_t>& samples) {
    std::vector<uint8_t> bytes;
    for (const uint16_t s : samples) {
      bytes.push_back(static_cast<uint8_t>(s & 0xff));
      bytes.push_back(static_cast<uint8_t>(s >> 8));
    }
    mElements[{0x7fe0, 0x0010}] = {"OW", std::move(bytes)};
  }

  std::vector<uint8_t> bytes(const std::string& transferSyntax = "1.2.840.10008.1.2.1") const {
    std::vector<uint8_t> meta;
    element(meta, 0x0002, 0x0001, "OB", {0x00, 0x01});
    element(meta, 0x0002, 0x0002, "UI", padded("1.2.840.10008.5.1.4.1.1.2"));
    element(meta, 0x0002, 0x0003, "UI", padded("1.2.3.4.5.6.7"));
    element(meta, 0x0002, 0x0010, "UI", padded(transferSyntax));
    std::vector<uint8_t> out(128, 0);
    for (const char c : std::string("DICM")) out.push_back(static_cast<uint8_t>(c));
    const auto length = static_cast<uint32_t>(meta.size());
    element(out, 0x0002, 0x0000, "UL",
            {static_cast<uint8_t>(length), static_cast<uint8_t>(length >> 8),
             static_cast<uint8_t>(length >> 16), static_cast<uint8_t>(length >> 24)});
    out.insert(out.end(), meta.begin(), meta.end());
    for (const auto& [tag, value] : mElements)
      element(out, tag.first, tag.second, value.first, value.second);
    return out;
  }

 private:
  static std::vector<uint8_t> padded(std::string uid) {
    if (uid.size() % 2) uid += '\0';
    return {uid.begin(), uid.end()};
  }
  static void put16(std::vector<uint8_t>& out, uint32_t v) {
    out.push_back(static_cast<uint8_t>(v & 0xff));
    out.push_back(static_cast<uint8_t>((v >> 8) & 0xff));
  }
  // PS3.5 7.1.2: OB, OW, SQ, UN, UT have two reserved bytes and a 32-bit length.
  static void element(std::vector<uint8_t>& out, uint16_t group, uint16_t element,
                      const std::string& vr, const std::vector<uint8_t>& value) {
    put16(out, group);
    put16(out, element);
    out.push_back(static_cast<uint8_t>(vr[0]));
    out.push_back(static_cast<uint8_t>(vr[1]));
    const auto size = static_cast<uint32_t>(value.size());
    if (vr == "OB" || vr == "OW" || vr == "SQ" || vr == "UN" || vr == "UT") {
      put16(out, 0);
      put16(out, size & 0xffff);
      put16(out, size >> 16);
    } else {
      put16(out, size);
    }
    out.insert(out.end(), value.begin(), value.end());
  }

  std::map<std::pair<uint16_t, uint16_t>, std::pair<std::string, std::vector<uint8_t>>> mElements;
};

}  // namespace sw::volume::test
