// SPDX-License-Identifier: MIT
#include "formats/pen_session/session.h"

#include <algorithm>

namespace sketchmo::pen_session {
namespace {

// The byte counts evemu writes per type (the kernel's *_MAX rounded up to whole 8-byte lines).
std::size_t StandardBitBytes(int type) {
  if (type == evcode::kEvKey) return 96;
  if (type == 0x15) return 16;  // EV_FF: FF_MAX 0x7f
  return 8;
}

bool TestBit(const std::vector<std::uint8_t>& bytes, int bit) {
  const std::size_t byte = static_cast<std::size_t>(bit) / 8;
  return bit >= 0 && byte < bytes.size() && ((bytes[byte] >> (bit % 8)) & 1);
}

void SetBit(std::vector<std::uint8_t>& bytes, int bit, std::size_t min_bytes) {
  const std::size_t byte = static_cast<std::size_t>(bit) / 8;
  std::size_t size = std::max(bytes.size(), min_bytes);
  if (byte >= size) size = (byte / 8 + 1) * 8;
  bytes.resize(size, 0);
  bytes[byte] |= static_cast<std::uint8_t>(1u << (bit % 8));
}

}  // namespace

bool EvdevDevice::HasCode(int type, int code) const {
  const auto it = bits.find(type);
  return it != bits.end() && TestBit(it->second, code);
}

void EvdevDevice::SetCode(int type, int code) {
  SetBit(bits[0], type, StandardBitBytes(0));
  SetBit(bits[type], code, StandardBitBytes(type));
}

bool EvdevDevice::HasProperty(int prop) const { return TestBit(properties, prop); }

void EvdevDevice::SetProperty(int prop) { SetBit(properties, prop, 8); }

DeviceDescription EvdevDevice::Description() const {
  DeviceDescription d;
  for (int code = 0; code < evcode::kKeyCount; ++code) d.keys[code] = HasCode(evcode::kEvKey, code);
  for (int code = 0; code < evcode::kAbsCount; ++code) {
    d.abs[code] = HasCode(evcode::kEvAbs, code);
    const auto it = absinfo.find(code);
    if (it != absinfo.end()) d.absinfo[code] = it->second;
  }
  d.direct = HasProperty(evcode::kInputPropDirect);
  return d;
}

EvdevDevice EvdevDevice::FromDescription(const DeviceDescription& d) {
  EvdevDevice dev;
  dev.SetCode(0, evcode::kEvSyn);  // bits[0] is the set of event types
  for (int code = 0; code < evcode::kKeyCount; ++code) {
    if (d.keys[code]) dev.SetCode(evcode::kEvKey, code);
  }
  for (int code = 0; code < evcode::kAbsCount; ++code) {
    if (!d.abs[code]) continue;
    dev.SetCode(evcode::kEvAbs, code);
    dev.absinfo[code] = d.absinfo[code];
    dev.absinfo[code].value = 0;  // evemu does not store values
  }
  dev.properties.assign(8, 0);
  if (d.direct) dev.SetProperty(evcode::kInputPropDirect);
  return dev;
}

std::string CheckLine(std::string_view line, const ReadLimits& limits) {
  if (line.size() > limits.max_line_bytes) {
    return "line of " + std::to_string(line.size()) + " bytes, over the limit of " +
           std::to_string(limits.max_line_bytes);
  }
  if (line.find('\0') != std::string_view::npos) return "NUL byte in the line (not a text file?)";
  return {};
}

}  // namespace sketchmo::pen_session
