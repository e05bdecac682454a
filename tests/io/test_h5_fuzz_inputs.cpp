// Damaged packing.h5 / run.h5 files kept in the fuzz corpus (tests/fuzz/corpus/fuzz_*_h5/crash-*,
// made from the 150-grain seeds with tests/fuzz/craft_h5.c). Each crashed a reader — a buffer
// overflow, an out-of-range float-to-integer cast (undefined), or a multi-terabyte allocation —
// and must now be refused with an InputError that names the file and the damaged object.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "analysis/run_data.h"
#include "io/packing_io.h"
#include "render/run_reader.h"
#include "core/errors.h"

namespace {

std::string corpus(const std::string& harness, const std::string& file) {
  return std::string(GRANWAVE_SOURCE_DIR) + "/tests/fuzz/corpus/" + harness + "/" + file;
}

struct Case {
  const char* harness;
  const char* file;
  const char* reader;    // which reader (for the failure message)
  std::function<void(const std::string&)> read;
  const char* message;   // part of the InputError's message
};

void read_run(const std::string& p) { granwave::analysis::read_run(p); }
void run_reader(const std::string& p) {
  const granwave::render::RunReader r(p);
  r.scene_text();
}
void read_packing(const std::string& p) { granwave::read_packing_h5(p); }
void packing_picture(const std::string& p) { granwave::render::read_packing_picture(p); }

}  // namespace

TEST(H5FuzzInputs, DamagedFilesAreInputErrors) {
  const Case cases[] = {
      // Attributes with 3 values (/grid@nx) or 64 strings (/@scene) overflowed the one-value buffer.
      {"fuzz_run_h5", "crash-attr-array-grid-nx.h5", "read_run", read_run, "/grid@nx is not a number"},
      {"fuzz_run_h5", "crash-attr-array-grid-nx.h5", "RunReader", run_reader, "/grid@nx is not a number"},
      {"fuzz_run_h5", "crash-attr-string-array-scene.h5", "read_run", read_run, "/@scene is not a string"},
      {"fuzz_run_h5", "crash-attr-string-array-scene.h5", "RunReader", run_reader, "/@scene is not a string"},
      // 1e300 where an integer belongs was cast to int / long.
      {"fuzz_run_h5", "crash-attr-huge-grid-nx.h5", "read_run", read_run, "/grid@nx must be an integer in"},
      {"fuzz_run_h5", "crash-attr-huge-grid-nx.h5", "RunReader", run_reader, "/grid@nx must be an integer in"},
      {"fuzz_run_h5", "crash-attr-huge-seed.h5", "read_run", read_run, "/@seed must be an integer in"},
      // Steps stored as 1e300 were cast to long; layout 2 stores integers and refuses anything else.
      {"fuzz_run_h5", "crash-events-float-step.h5", "read_run", read_run, "/events/step must hold integers"},
      // /box of 1e300 m: the period is checked against the grid before any cell is placed.
      {"fuzz_run_h5", "crash-box-huge-lx.h5", "read_run", read_run, "is wider than the"},
      {"fuzz_packing_h5", "crash-stats-huge-rattlers.h5", "read_packing_h5", read_packing, "/stats/rattlers is not a count"},
      // /grains/y claims 2^40 values that were never stored: 8 TB were allocated before reading.
      {"fuzz_packing_h5", "crash-unstored-grains-y.h5", "read_packing_h5", read_packing,
       "/grains/y claims 1099511627776 values but the file does not hold them"},
      {"fuzz_packing_h5", "crash-unstored-grains-y.h5", "read_packing_picture", packing_picture,
       "/grains/y claims 1099511627776 values"},
  };
  for (const Case& c : cases) {
    const std::string path = corpus(c.harness, c.file);
    try {
      c.read(path);
      ADD_FAILURE() << c.reader << " accepted " << c.file;
    } catch (const granwave::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << c.reader << " " << c.file << ": " << m;
      EXPECT_NE(m.find(c.message), std::string::npos) << c.reader << " " << c.file << ": " << m;
    }
  }
}

// force_grain is optional: a value that is no grain index (1e300, once cast to size_t) is absent.
TEST(H5FuzzInputs, ForceGrainOutOfRangeIsAbsent) {
  const granwave::render::RunReader r(corpus("fuzz_run_h5", "crash-attr-huge-force-grain.h5"));
  EXPECT_FALSE(r.force_grain().has_value());
  const granwave::render::RunReader good(corpus("fuzz_run_h5", "run_150.h5"));
  EXPECT_TRUE(good.force_grain().has_value());
}
