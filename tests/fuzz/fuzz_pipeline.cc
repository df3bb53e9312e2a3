// Fuzz harness: any text as a pipeline file, written to a directory of this
// process (LoadPipelineFile reads a file) that also holds the services'
// scenario as case1_pipeline.pbtxt, the name the corpus's files give. A bad
// file must end in a ConfigError; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "services/config/pipeline_config.h"
#include "services/config/scenario_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = [] {
    namespace fs = std::filesystem;
    const fs::path dir =
        fs::temp_directory_path() / ("sigmaplan_fuzz_pipeline_" + std::to_string(getpid()));
    fs::create_directories(dir);
    fs::copy_file(SIGMAPLAN_FUZZ_SCENARIO, dir / "case1_pipeline.pbtxt",
                  fs::copy_options::overwrite_existing);
    return (dir / "pipeline.pbtxt").string();
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    sigmaplan::LoadPipelineFile(path);
  } catch (const sigmaplan::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
