// libFuzzer harness: job YAML → ParseJob (engine/dataset/job.h), which checks
// syntax, types and ranges and opens no file.

#include <cstddef>
#include <cstdint>

#include "engine/dataset/job.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)automoma::ParseJob(automoma::fuzz::AsText(data, size),
                           (automoma::fuzz::SourceDir() / "configs/jobs").string(), "<fuzz>");
  return 0;
}
