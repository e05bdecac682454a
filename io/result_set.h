#pragma once
/// Files that are one result commit together: a run (run.h5, events.jsonl, run.xdmf), an
/// analysis (analysis.h5, summary.json, report.md, analysis.xdmf), a packing with its CSV,
/// render's pictures. After any failure or kill the folder holds the earlier set whole or the
/// new set whole, never a mix, as every reader sees it.
#include <string>
#include <utility>
#include <vector>

namespace granwave::io {

/// The commit journal of a folder: present only while a set is being renamed into place.
inline const char* const commit_journal_name = ".granwave.commit";

/// A result set being written into a folder whose FolderLock this process holds.
///
/// Why this scheme (a redo journal): each file is written whole under a staged name first (its
/// writer's own temporary-then-rename ends at the staged name); `commit()` then writes the
/// journal (a list of staged -> final renames and of superseded files, itself written to a
/// temporary name and renamed, so it exists whole or not at all), performs the renames and
/// removals, and removes the journal. A failure before the journal exists leaves the earlier set
/// untouched (the staged files are removed); a kill after it leaves a journal that the next
/// holder of the folder's lock (FolderLock) or the next reader (settle_folder, called by
/// h5::File::open) replays to the end: renaming is idempotent here, so replaying is always safe.
/// Renaming a whole folder at once would need a new layout that every reader and user sees; the
/// journal keeps run.h5 where it always was.
class ResultSet {
 public:
  explicit ResultSet(std::string dir);
  /// Removes the staged files unless commit() ran.
  ~ResultSet();
  ResultSet(const ResultSet&) = delete;
  ResultSet& operator=(const ResultSet&) = delete;

  /// Where to write the file that is to end at `final_path` (in `dir` or a folder below it): a
  /// hidden staged name in `dir`, `.<name>.<pid>-<hex>.staged`. The writer commits to it as it
  /// would to the final name.
  std::string stage(const std::string& final_path);
  /// A file removed when the set commits (an earlier result the new set supersedes).
  void supersede(const std::string& path);
  /// Journal, renames, removals, journal removed. IoError naming the file if a step fails; from
  /// the journal on, the next lock holder or reader completes it.
  void commit();

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> renames_;  // staged, final (relative to dir_)
  std::vector<std::string> removals_;                          // relative to dir_
  bool committed_ = false;
};

/// Replays the commit journal of `dir` if there is one (the caller holds the folder's lock);
/// true if there was one. Names what it completes on stderr.
bool complete_commit(const std::string& dir);

/// For readers: if `dir` holds a commit journal, completes it under the folder's lock first, so
/// the reader sees one whole set. InputError naming the folder if another process holds the lock.
void settle_folder(const std::string& dir);

}  // namespace granwave::io
