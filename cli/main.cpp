// granwave: record and analyse how a point force travels through a dense 2D granular packing.
#include <malloc.h>
#include <sys/mman.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "granwave_version.h"
#include "core/errors.h"
#include "core/process.h"
#include "core/interrupt.h"

namespace {

// CLI11 2.1 prints a description on one line however long it is: wrap it at `width` characters
// (UTF-8 code points), keeping its own line breaks.
std::string wrap(const std::string& text, std::size_t width) {
  std::string out, line, word;
  std::size_t line_len = 0, word_len = 0;
  auto put_word = [&] {
    if (word.empty()) return;
    if (line_len > 0 && line_len + 1 + word_len > width) out += line + "\n", line.clear(), line_len = 0;
    if (line_len > 0) line += ' ', ++line_len;
    line += word, line_len += word_len;
    word.clear(), word_len = 0;
  };
  for (const char c : text) {
    if (c == ' ' || c == '\n') {
      put_word();
      if (c == '\n') out += line + "\n", line.clear(), line_len = 0;
    } else {
      word += c;
      word_len += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    }
  }
  put_word();
  return out + line;
}

class WrappingFormatter : public CLI::Formatter {
 public:
  static constexpr std::size_t kWidth = 100;  // [characters] of a help line
  std::string make_option_desc(const CLI::Option* o) const override {
    return wrap(CLI::Formatter::make_option_desc(o), kWidth - get_column_width());
  }
  std::string make_subcommand(const CLI::App* sub) const override {
    std::stringstream out;
    CLI::detail::format_help(out, sub->get_display_name(true), wrap(sub->get_description(), kWidth - get_column_width()),
                             get_column_width());
    return out.str();
  }
  std::string make_description(const CLI::App* app) const override {
    return wrap(CLI::Formatter::make_description(app), kWidth);
  }
  std::string make_footer(const CLI::App* app) const override { return wrap(CLI::Formatter::make_footer(app), kWidth); }
};

/// Grows the heap by `bytes` of address space (untouched: no memory is used until written) and
/// asks the kernel for transparent huge pages there (MADV_HUGEPAGE; this machine's THP mode is
/// `madvise`), then frees it to the heap, which keeps it (M_TRIM_THRESHOLD): the blocks carved
/// from it later fault 2 MB at a time instead of 4 kB (glibc's own glibc.malloc.hugetlb=1, which
/// only the environment can set). The static solve at N = 10⁴, μ = 0.3 took 0.17 s of CPU in its
/// parts without, 0.11 s with (bench/results/2026-12-22.md). Nothing changes if the kernel declines.
void advise_huge_heap(std::size_t bytes) {
  void* block = std::malloc(bytes);
  if (!block) return;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;  // [B]
  const auto lo = (reinterpret_cast<std::uintptr_t>(block) + huge - 1) & ~(huge - 1);
  const auto hi = (reinterpret_cast<std::uintptr_t>(block) + bytes) & ~(huge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
  std::free(block);
}

}  // namespace

int main(int argc, char** argv) {
  // Large blocks from the heap, and freed memory kept for the next use: by default glibc maps
  // every block over 128 kB afresh and returns it on free, so each use pays a page fault per
  // 4 kB, and on this kind of virtual machine a fault costs microseconds. The static solve of
  // N = 10⁴ spent 30–45 ms of its 105 ms there (bench/results/2026-12-16.md). The results do not change.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);  // [B] blocks up to 1 GiB from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // [B] keep up to 1 GiB of freed memory
  advise_huge_heap(std::size_t{512} << 20);
  CLI::App app{"granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH "): stress response of 2D granular packings"};
  app.formatter(std::make_shared<WrappingFormatter>());  // before the subcommands, which copy it
  app.require_subcommand(1);
  app.set_version_flag("--version", "granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ")");
  granwave::cli::register_prepare(app);
  granwave::cli::register_run(app);
  granwave::cli::register_analyze(app);
  granwave::cli::register_render(app);
  granwave::cli::register_figures(app);
  granwave::cli::register_elastic(app);
  granwave::cli::register_green(app);
  granwave::cli::register_info(app);
  granwave::cli::register_export(app);
  granwave::cli::register_trade(app);
  granwave::cli::register_paper(app);
  granwave::cli::register_modes(app);
  granwave::remember_command_line(argc, argv);
  granwave::install_interrupt_handler();
  try {
    // CLI11 would say only "A subcommand is required": name the word and the commands.
    if (argc > 1 && argv[1][0] != '-') {
      std::string names;
      bool known = false;
      for (const auto* c : app.get_subcommands([](const CLI::App*) { return true; })) {
        known |= c->get_name() == argv[1];
        names += (names.empty() ? "" : ", ") + c->get_name();
      }
      if (!known) throw granwave::InputError("unknown command '" + std::string(argv[1]) + "'; the commands are " + names);
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "granwave: error: %s (see granwave%s --help)\n", e.what(),
                 argc > 1 && argv[1][0] != '-' ? (" " + std::string(argv[1])).c_str() : "");
    return granwave::exit_code::bad_input;
  } catch (const granwave::InputError& e) {
    std::fprintf(stderr, "granwave: error: %s\n", e.what());
    return granwave::exit_code::bad_input;
  } catch (const granwave::NumericalError& e) {
    std::fprintf(stderr, "granwave: numerical failure: %s\n", e.what());
    return granwave::exit_code::numerical_failure;
  } catch (const granwave::IoError& e) {
    std::fprintf(stderr, "granwave: I/O error: %s\n", e.what());
    return granwave::exit_code::io_error;
  } catch (const std::filesystem::filesystem_error& e) {  // names the path(s) and the cause
    std::fprintf(stderr, "granwave: I/O error: %s\n", e.what());
    return granwave::exit_code::io_error;
  } catch (const granwave::Interrupted&) {
    std::fprintf(stderr, "granwave: interrupted; files closed\n");
    return granwave::exit_code::interrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granwave: internal error: %s\n", e.what());
    return 1;
  }
  return granwave::exit_code::ok;
}
