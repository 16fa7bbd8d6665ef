// Session files (*.orchardlab) through orchard::loadSession.
#include "fuzz_common.h"
#include "annotation/session.h"

ORCHARD_FUZZ_MAX_LEN(32768);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = orchard::fuzz::writeInput(data, size, "work.orchardlab");
  return orchard::fuzz::expectOnlyOrchardErrors([&] { orchard::loadSession(path); });
}
