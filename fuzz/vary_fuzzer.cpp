// libFuzzer harness: any bytes as the `--vary KEY=LO:HI:N` of `coldgas sweep`
// (coldgas::ParseSweepAxis, studies/sweep.hpp), and the grid values of an accepted axis.
// Accepted or ScenarioError only. Seeds: fuzz/corpus/vary/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "studies/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string spec(reinterpret_cast<const char*>(data), size);
  try {
    const coldgas::SweepAxis axis = coldgas::ParseSweepAxis(spec);
    // Every grid value is finite, in [LO, HI], and the ends are LO and HI exactly; the first,
    // the middle and the last are checked (N may be large).
    for (const int i : {0, axis.count / 2, axis.count - 1}) {
      const double value = axis.Value(i);
      if (!std::isfinite(value) || value < axis.low || value > axis.high) std::abort();
    }
    if (axis.Value(0) != axis.low || axis.Value(axis.count - 1) != axis.high) std::abort();
  } catch (const coldgas::ScenarioError&) {
  }
  return 0;
}
