// Any bytes as a stroke file, drawn into a small sketch of two crossing curves: woven, made
// symmetric (when the first byte is odd), or refused with InputError; never a crash, a NaN in
// the result, or a connection that does not meet.
#include "core/sketch/sketch_weave.h"
#include "core/util/input_error.h"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

const cw::core::Sketch& base() {
  static const cw::core::Sketch sketch = [] {
    cw::core::StrokeOptions o;
    o.weaveDistance = 0.05;
    cw::core::Sketch s;
    s = cw::core::addStroke(s, {{-1, 0, 0}, {0, 0.01, 0}, {1, 0, 0}}, o).sketch;
    s = cw::core::addStroke(s, {{0, -1, 0}, {0.01, 0, 0.01}, {0, 1, 0}}, o).sketch;
    return s;
  }();
  return sketch;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cw::core::StrokeResult r;
  try {
    const auto points = cw::core::parseStroke(std::string(reinterpret_cast<const char*>(data), size));
    cw::core::StrokeOptions o;
    o.weaveDistance = 0.05;
    if (size > 0 && (data[0] & 1)) o.symmetry = cw::core::parsePlane("x=0");
    r = cw::core::addStroke(base(), points, o);
  } catch (const cw::core::InputError&) {
    return 0;
  }
  // Accepted: every connection meets and every control point is finite (else a finding).
  for (const auto& c : r.sketch.connections)
    if (!(r.sketch.connectionGap(c) <= cw::core::kConnectionTolerance * r.sketch.size())) std::abort();
  for (const auto& c : r.sketch.curves)
    for (const auto& p : c.control)
      if (!p.allFinite()) std::abort();
  return 0;
}
