#include "io/result_set.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/folder_lock.h"
#include "io/text_file.h"
#include "core/errors.h"

namespace granwave::io {

namespace fs = std::filesystem;

namespace {
/// `path` relative to `dir` when it lies below it, else absolute.
std::string relative_to(const std::string& dir, const std::string& path) {
  const fs::path base = fs::absolute(dir).lexically_normal();
  const fs::path p = fs::absolute(path).lexically_normal();
  const fs::path rel = p.lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..") return p.string();
  return rel.string();
}

std::string in_dir(const std::string& dir, const std::string& rel) { return (fs::path(dir) / rel).string(); }

/// Renames and removals of a journal's text; the journal is removed last.
void replay(const std::string& dir, const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.size() < 3 || line[1] != '\t') throw IoError(in_dir(dir, commit_journal_name) + ": damaged line '" + line + "'");
    std::error_code ec;
    if (line[0] == 'R') {
      const auto tab = line.find('\t', 2);
      if (tab == std::string::npos) throw IoError(in_dir(dir, commit_journal_name) + ": damaged line '" + line + "'");
      const std::string staged = in_dir(dir, line.substr(2, tab - 2)), final_path = in_dir(dir, line.substr(tab + 1));
      if (!fs::exists(staged, ec)) continue;  // renamed before a kill
      fs::create_directories(fs::path(final_path).parent_path(), ec);
      fs::rename(staged, final_path, ec);
      if (ec) throw IoError(staged + ": cannot rename to " + final_path + ": " + ec.message());
    } else if (line[0] == 'D') {
      fs::remove(in_dir(dir, line.substr(2)), ec);
    }
  }
  std::error_code ec;
  fs::remove(in_dir(dir, commit_journal_name), ec);
  if (ec) throw IoError(in_dir(dir, commit_journal_name) + ": cannot remove: " + ec.message());
}
}  // namespace

ResultSet::ResultSet(std::string dir) : dir_(std::move(dir)) {}

ResultSet::~ResultSet() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& [staged, final_path] : renames_) fs::remove(in_dir(dir_, staged), ec);
}

std::string ResultSet::stage(const std::string& final_path) {
  std::string flat = relative_to(dir_, final_path);
  for (char& c : flat)
    if (c == '/') c = '%';
  std::string name = temporary_name("." + flat);  // .<name>.<pid>-<hex>.tmp
  name = name.substr(0, name.size() - 4) + ".staged";
  renames_.emplace_back(name, relative_to(dir_, final_path));
  return in_dir(dir_, name);
}

void ResultSet::supersede(const std::string& path) { removals_.push_back(relative_to(dir_, path)); }

void ResultSet::commit() {
  std::string text;
  for (const auto& [staged, final_path] : renames_) text += "R\t" + staged + "\t" + final_path + "\n";
  for (const auto& r : removals_) text += "D\t" + r + "\n";
  {
    TextFile journal(in_dir(dir_, commit_journal_name));
    journal.write(text);
    journal.commit();  // from here on the new set is the folder's: a kill is completed by the next holder
  }
  committed_ = true;
  replay(dir_, text);
}

bool complete_commit(const std::string& dir) {
  const std::string path = in_dir(dir, commit_journal_name);
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::fprintf(stderr, "granwave: note: %s: completing the commit of a result set cut short (killed?)\n", path.c_str());
  replay(dir, text.str());
  return true;
}

void settle_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(in_dir(dir, commit_journal_name), ec)) return;
  try {
    FolderLock lock(dir, "read");
    complete_commit(dir);
  } catch (const InputError& e) {
    throw InputError(dir + ": another granwave is committing a result set in this folder (" + e.what() +
                     "); read it once that one ends");
  }
}

}  // namespace granwave::io
