// Every bad input a clear error (issue 8 §5, DESIGN §6): the real executable on a table of bad
// inputs across the commands. For each: the documented exit code (2 bad input, 3 numerical
// failure), a message naming the key / flag / file / line, and no file written in the case's
// folder (an earlier good file there left byte for byte as it was). One good tiny packing and
// run are made once and shared; every case fails before any real work, so the table is fast.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5.h"
#include "io/packing_io.h"
#include "tests/scratch_dir.h"

namespace {

namespace fs = std::filesystem;

[[maybe_unused]] ::testing::Environment* const remove_scratch = granwave::test::remove_scratch_at_exit("bad_input");

using granwave::test::slurp;

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

struct Result {
  int code = -1;
  std::string err;
};

/// Runs `granwave <args>` in folder `cwd`; stdout and stderr go to files of `logs`.
Result run(const fs::path& cwd, const fs::path& logs, const std::string& args) {
  const fs::path out = logs / "stdout.txt", err = logs / "stderr.txt";
  const std::string cmd = "cd \"" + cwd.string() + "\" && OMP_NUM_THREADS=1 \"" GRANWAVE_BINARY "\" " + args + " > \"" +
                          out.string() + "\" 2> \"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err)};
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

/// Every regular file under `dir`, relative to it.
/// The files under `dir` but the output folders' lock files (io/folder_lock.h: taken, empty of
/// results, before a command reads its input; they hold only the last holder's pid).
std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (!e.is_directory() && e.path().filename() != ".granwave.lock") out.push_back(fs::relative(e.path(), dir).string());
  return out;
}

/// Overwrites the stored bytes of the first chunk of `dataset` in a copy `to` of `from`: all with
/// zeros (the data and its Fletcher32 checksum, which HDF5 then accepts), or one byte flipped (the
/// checksum then fails when the chunk is read).
void damage_first_chunk(const fs::path& from, const fs::path& to, const std::string& dataset, bool zero) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  haddr_t addr = HADDR_UNDEF;
  hsize_t size = 0;
  {
    const hid_t f = H5Fopen(to.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    hsize_t offset[H5S_MAX_RANK] = {};
    unsigned mask = 0;
    if (d < 0 || H5Dget_chunk_info(d, space, 0, offset, &mask, &addr, &size) < 0) ADD_FAILURE() << to << ": no chunk of " << dataset;
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
  }
  std::fstream io(to, std::ios::in | std::ios::out | std::ios::binary);
  io.seekp(static_cast<std::streamoff>(addr));
  if (zero) {
    const std::string zeros(size, '\0');
    io.write(zeros.data(), static_cast<std::streamsize>(size));
  } else {
    io.seekg(static_cast<std::streamoff>(addr));
    char c = 0;
    io.get(c);
    io.seekp(static_cast<std::streamoff>(addr));
    io.put(static_cast<char>(c ^ 0x40));
  }
}

struct Case {
  std::string name;
  std::string args;                  // {d}: this case's (empty) folder, {g}: the shared good one, {s}: tiny.toml
  int code;                          // expected exit code
  std::vector<std::string> says;     // each must appear in stderr
  std::vector<std::string> allowed = {};  // files the case may leave in {d} (diagnostics of exit 3)
  bool keep_earlier = false;         // {d}/out/run.h5 holds a good run before, and must after
  std::vector<std::string> never = {};  // must not appear in stderr (advice that does not apply)
};

// The tiny scene: 200 grains (0.2 s to prepare); probes that fit its 2.7 mm box.
const char* kScene =
    "name = \"tiny\"\nseed = 1\n[packing]\nn_grains = 200\npressure = 2e3\n[probes]\npositions = \"0,-1;0,-2\"\n";

/// The shared inputs: a good packing (h5 and CSV) and run, one of another material, broken
/// copies of the CSV (line 6 is the fourth grain), garbage and truncated HDF5, small scenes.
struct Inputs {
  fs::path g;
  int rattler = -1, wall = -1;
};

Inputs make_inputs() {
  Inputs in;
  in.g = granwave::test::fresh_dir("bad_input", "good");
  const fs::path& g = in.g;
  write(g / "tiny.toml", kScene);
  auto must = [&](const std::string& args) {
    const Result r = run(g, g, args);
    if (r.code != 0) ADD_FAILURE() << "setup failed: granwave " << args << "\n" << r.err;
  };
  must("prepare tiny.toml --csv --out . --quiet");
  must("run tiny.toml --out . --quiet --set 'run.method=\"static\"'");
  must("prepare tiny.toml --out soft --quiet --set material.shear_modulus=2.9e9");
  std::vector<std::string> lines;
  {
    std::istringstream csv(slurp(g / "packing.csv"));
    for (std::string l; std::getline(csv, l);) lines.push_back(l);
  }
  if (lines.size() < 10) {
    ADD_FAILURE() << "packing.csv too short";
    return in;
  }
  auto variant = [&](const std::string& name, std::vector<std::string> ls) {
    std::string text;
    for (const auto& l : ls) text += l + "\n";
    write(g / name, text);
  };
  auto field = [&](int col, const std::string& value) {  // line 6 with one column replaced
    std::vector<std::string> ls = lines;
    std::vector<std::string> cols;
    std::stringstream ss(ls[5]);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    cols[col] = value;
    ls[5] = cols[0] + "," + cols[1] + "," + cols[2] + "," + cols[3];
    return ls;
  };
  {
    auto ls = lines;
    ls[5] = ls[4];
    variant("coinc.csv", ls);
  }
  variant("r9.csv", field(2, "9"));
  variant("rinf.csv", field(2, "inf"));
  variant("rtiny.csv", field(2, "1e-9"));
  variant("nanx.csv", field(0, "nan"));
  variant("outside.csv", field(0, "0.5"));
  {
    auto ls = lines;
    ls[0] = "# box Lx=inf Ly=0.0027";
    variant("lxinf.csv", ls);
    ls = lines;
    ls[5] = ls[5].substr(0, 20);
    variant("cut.csv", ls);
    variant("nohead.csv", {lines[0]});
    variant("nogr.csv", {lines[0], lines[1]});
    ls = {lines[0], lines[1], lines[2]};
    ls[2].back() = '2';
    variant("wall2.csv", ls);
  }
  variant("one.csv", {lines[0], lines[1], lines[2]});
  const std::string lmp_head = "title\n\n2 atoms\n4 atom types\n0 0.003 xlo xhi\n0 0.003 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
                               "Atoms # sphere\n\n";
  write(g / "type7.data", lmp_head + "1 7 2e-4 2500 1e-3 1e-3 0\n2 1 2e-4 2500 2e-3 2e-3 0\n");
  write(g / "dup_id.data", lmp_head + "1 1 2e-4 2500 1e-3 1e-3 0\n1 1 2e-4 2500 2e-3 2e-3 0\n");
  write(g / "no_atoms.data", lmp_head);
  write(g / "notes.txt", "not a packing\n");
  {  // an HDF5 file of someone else's
    granwave::h5::File f = granwave::h5::File::create((g / "other.h5").string());
    f.write("/data", std::vector<double>{1.0, 2.0}, "1", "not granwave's");
    f.commit();
  }
  fs::create_symlink(g / "nowhere", g / "dangling");
  fs::create_symlink(g / "loop2", g / "loop1");
  fs::create_symlink(g / "loop1", g / "loop2");
  write(g / "garbage.h5", "hello, not HDF5\n");
  write(g / "trunc.h5", slurp(g / "packing.h5").substr(0, 3000));
  damage_first_chunk(g / "packing.h5", g / "zero_x.h5", "/grains/x", true);
  damage_first_chunk(g / "run.h5", g / "zero_ref_x.h5", "/reference/x", true);
  damage_first_chunk(g / "run.h5", g / "zero_ref_fn.h5", "/reference/fn", true);
  damage_first_chunk(g / "run.h5", g / "flip_dft.h5", "/static/dft", false);
  damage_first_chunk(g / "run.h5", g / "flip_sigma_yy.h5", "/static/sigma_yy", false);
  write(g / "empty.toml", "");
  write(g / "dots.toml", "name = \"..\"\n[packing]\nn_grains = 200\n");
  write(g / "syntax.toml", "name = \"a\"\n[packing\nn_grains = 200\n");
  write(g / "section.toml", "[pack]\nn_grains = 200\n");
  // A Python without its site packages: no numpy, h5py nor matplotlib.
  write(g / "bare_python", "#!/bin/sh\nexec /usr/bin/python3 -S -I \"$@\"\n");
  fs::permissions(g / "bare_python", fs::perms::owner_all);
  const granwave::Packing pk = granwave::read_packing_h5((g / "packing.h5").string());
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    if (pk.grains.is_wall[a] && in.wall < 0) in.wall = static_cast<int>(a);
    if (!pk.grains.is_wall[a] && pk.rattler[a] && in.rattler < 0) in.rattler = static_cast<int>(a);
  }
  fs::create_directories(g / "logs");
  return in;
}

std::vector<Case> table(const Inputs& in) {
  const std::string P = "prepare {s} --out {d}/out --quiet ";
  const std::string R = "run {s} --packing {g}/packing.h5 --out {d}/out --quiet ";
  const std::vector<std::string> unstable = {"out/run.unstable.h5", "out/events.unstable.jsonl"};
  return {
      // prepare: sizes, memory, pressure, types
      {"n_grains_2", P + "--set packing.n_grains=2", 2, {"packing.n_grains", ">= 8"}},
      {"n_grains_3", P + "--set packing.n_grains=3", 2, {"packing.n_grains", ">= 8"}},
      {"cell_under_4R", P + "--set packing.n_grains=8 --set packing.aspect=4", 2, {"packing.n_grains", "n_grains >="}},
      {"memory", P + "--set packing.n_grains=100000000 --set packing.tile_x=10 --set packing.tile_y=10", 2,
       {"packing.n_grains", "GiB"}},
      {"pressure_past_hertz", P + "--set packing.pressure=2e6", 2, {"packing.pressure", "w/R"}},
      {"pressure_nan", P + "--set packing.pressure=nan", 2, {"packing.pressure", "finite"}},
      {"pressure_inf", P + "--set packing.pressure=inf", 2, {"packing.pressure", "finite"}},
      {"pressure_negative", P + "--set packing.pressure=-5", 2, {"packing.pressure", "out of range"}},
      {"pressure_string", P + "--set 'packing.pressure=\"high\"'", 2, {"packing.pressure", "number"}},
      {"pressure_round_off", P + "--set packing.pressure=1e-300", 2, {"packing.pressure", "uncertain"}},
      {"shear_modulus_huge", P + "--set material.shear_modulus=1e300", 2, {"material.shear_modulus", "out of range"}},
      {"density_tiny", P + "--set material.density=1e-300", 2, {"material.density", "out of range"}},
      {"radius_tiny", P + "--set packing.radius_small=1e-300", 2, {"packing.radius_small", "out of range"}},
      {"n_grains_real", P + "--set packing.n_grains=2.5e3", 2, {"packing.n_grains", "integer"}},
      {"radii_swapped", P + "--set packing.radius_small=2e-4", 2, {"packing.radius_small", "packing.radius_large"}},
      {"tile_zero", P + "--set packing.tile_x=0", 2, {"packing.tile_x"}},
      // names and --set syntax
      {"name_dotdot", "prepare {g}/dots.toml --quiet", 2, {"dots.toml", "key 'name'", "\"..\""}},
      {"name_slash", P + "--set name=a/b", 2, {"key 'name'", "a/b"}},
      {"name_empty", P + "--set 'name=\"\"'", 2, {"key 'name'"}},
      {"set_no_equals", P + "--set packing.pressure", 2, {"--set 'packing.pressure'", "key=value"}},
      {"set_unreadable", P + "--set packing.pressure=2e3x", 2, {"--set 'packing.pressure=2e3x'"}},
      {"set_unknown_key", P + "--set packing.presure=5", 2, {"packing.presure"}},
      // threads
      {"threads_negative", P + "--threads -1", 2, {"--threads", "-1 is not a thread count"}},
      {"threads_1000", P + "--threads 1000", 2, {"--threads", "1000 is not a thread count"}},
      {"threads_text", P + "--threads many", 2, {"--threads", "many"}},
      {"scene_threads_1000", P + "--set threads=1000", 2, {"key 'threads'", "1000"}},
      // scene files
      {"scene_missing", "prepare {d}/none.toml --out {d}/out", 2, {"none.toml"}},
      {"scene_is_folder", "prepare {g} --out {d}/out", 2, {"directory"}},
      {"scene_syntax", "prepare {g}/syntax.toml --out {d}/out", 2, {"syntax.toml:2:", "TOML syntax"}},
      {"scene_unknown_section", "prepare {g}/section.toml --out {d}/out", 2, {"section.toml:1:", "'pack'"}},
      {"out_is_a_file", "prepare {s} --out {g}/notes.txt --quiet", 2, {"--out", "notes.txt", "not a folder"}},
      // imported packings: every line checked, and named
      {"csv_coincident", P + "--from {g}/coinc.csv", 2, {"coinc.csv:6:", "coinc.csv:5 ", "overlaps"}},
      {"csv_radius_9m", P + "--from {g}/r9.csv", 2, {"r9.csv:6:", "median"}},
      {"csv_radius_inf", P + "--from {g}/rinf.csv", 2, {"rinf.csv:6:", "radius"}},
      {"csv_radius_tiny", P + "--from {g}/rtiny.csv", 2, {"rtiny.csv:6:", "median"}},
      {"csv_x_nan", P + "--from {g}/nanx.csv", 2, {"nanx.csv:6:", "finite"}},
      {"csv_outside_box", P + "--from {g}/outside.csv", 2, {"outside.csv:6:", "outside the box"}},
      {"csv_box_inf", P + "--from {g}/lxinf.csv", 2, {"lxinf.csv:1:", "Lx"}},
      {"csv_cut_line", P + "--from {g}/cut.csv", 2, {"cut.csv:6:"}},
      {"csv_no_header", P + "--from {g}/nohead.csv", 2, {"nohead.csv:2:", "header"}},
      {"csv_no_grains", P + "--from {g}/nogr.csv", 2, {"nogr.csv", "no grains"}},
      {"csv_is_wall_2", P + "--from {g}/wall2.csv", 2, {"wall2.csv:3:", "is_wall"}},
      {"packing_unknown_format", P + "--from {g}/notes.txt", 2, {"notes.txt", "unknown packing format"}},
      {"packing_garbage_h5", P + "--from {g}/garbage.h5", 2, {"garbage.h5", "not an HDF5"}},
      {"packing_truncated_h5", P + "--from {g}/trunc.h5", 2, {"trunc.h5"}},
      {"packing_is_a_run", P + "--from {g}/run.h5", 2, {"run.h5", "not a packing"}},
      {"packing_other_material", P + "--from {g}/soft/packing.h5", 2, {"soft/packing.h5", "--allow-material-change"}},
      // run
      {"max_time_1e300", R + "--set run.max_time=1e300", 2, {"run.max_time", "steps"}},
      {"force_grain_rattler", R + "--set run.force_grain=" + std::to_string(in.rattler), 2, {"run.force_grain", "rattler"}},
      {"force_grain_wall", R + "--set run.force_grain=" + std::to_string(in.wall), 2, {"run.force_grain", "not a mobile"}},
      {"force_grain_beyond", R + "--set run.force_grain=100000", 2, {"run.force_grain", "100000"}},
      {"probe_beyond_wall", R + "--set 'probes.positions=\"0,-3\"'", 2, {"probes.positions", "beyond the bottom wall"}},
      {"probe_garbage", R + "--set 'probes.positions=\"a,b\"'", 2, {"probes.positions", "a,b"}},
      {"probe_cell_tiny", R + "--set probes.cell=1e-9", 2, {"probes.cell"}},
      {"method_unknown", R + "--set 'run.method=\"fast\"'", 2, {"run.method", "fast"}},
      {"protocol_unknown", P + "--set 'packing.protocol=\"tap\"'", 2, {"packing.protocol", "tap"}},
      {"protocol_shake_frictional", P + "--set 'packing.protocol=\"shake\"' --set packing.friction=0.3", 2,
       {"packing.protocol", "frictionless"}},
      {"run_other_material", "run {s} --packing {g}/soft/packing.h5 --out {d}/out --quiet", 2,
       {"soft/packing.h5", "--allow-material-change"}},
      {"run_csv_coincident", "run {s} --packing {g}/coinc.csv --out {d}/out --quiet", 2, {"coinc.csv:6:"}},
      {"run_packing_is_a_run", "run {s} --packing {g}/run.h5 --out {d}/out --quiet", 2, {"not a packing"}},
      {"run_packing_folder", "run {s} --packing {g} --out {d}/out --quiet", 2, {"--packing", "directory"}},
      {"run_packing_missing", "run {s} --packing {d}/none.h5 --out {d}/out --quiet", 2, {"none.h5"}},
      {"run_without_packing", "run {s} --out {d}/out --quiet", 2, {"no packing", "granwave prepare"}},
      {"run_keeps_earlier_result", R + "--set run.max_time=1e300", 2, {"run.max_time"}, {"out/run.h5"}, true},
      {"force_1e3_mean", R + "--set run.force_amplitude=1e3", 3, {"lower run.force_amplitude"}, unstable, false,
       {"dt_safety"}},
      // a user timestep past 2/omega_max: refused before any step, with the bound (1e-4 and 2.5
      // ran to "complete" with half the right W/|y|; 1e300 failed in the coarse-graining)
      {"timestep_too_large", R + "--set run.timestep=1e-5", 2, {"key 'run.timestep'", "stability bound"}, {}, false,
       {"force_amplitude"}},
      {"timestep_1e-4", R + "--set run.timestep=1e-4", 2, {"key 'run.timestep'", "stability bound 2/omega_max ="}},
      {"timestep_2.5", R + "--set run.timestep=2.5", 2, {"key 'run.timestep'", "stability bound"}},
      {"timestep_1e300", R + "--set run.timestep=1e300", 2, {"key 'run.timestep'", "stability bound"}, {}, false,
       {"coarse-graining"}},
      // a force past 1e3 <f> ran on for ever (1e5: slower and slower; 1e7: deaf to SIGTERM)
      {"force_1e5_mean", R + "--set run.force_amplitude=1e5", 2, {"run.force_amplitude", "<= 1000"}},
      {"force_1e7_mean", R + "--set run.force_amplitude=1e7", 2, {"run.force_amplitude", "<= 1000"}},
      // The source keys: one only another choice reads, set anyway; a pulse with a static method; a row
      // that holds no grain (a kilometre above the force grain); green of a source with no Green function.
      {"source_row_with_point", R + "--set run.source_row=2", 2, {"key 'run.source_row'", "row source"}},
      {"source_mode_with_point", R + "--set run.source_mode=1", 2, {"key 'run.source_mode'", "row source"}},
      {"source_frequency_with_step", R + "--set run.source_frequency=1e5", 2, {"key 'run.source_frequency'", "step"}},
      {"source_ricker_no_frequency", R + "--set 'run.source_pulse=\"ricker\"'", 2, {"key 'run.source_frequency'"}},
      {"source_unknown", R + "--set 'run.source=\"plane\"'", 2, {"key 'run.source'", "\"plane\""}},
      {"source_ricker_static", R + "--set 'run.source_pulse=\"ricker\"' --set run.source_frequency=1e5 --set 'run.method=\"static\"'",
       2, {"key 'run.method'", "run.source_pulse"}},
      {"source_ricker_linear", R + "--set 'run.source_pulse=\"ricker\"' --set run.source_frequency=1e5 --set 'run.method=\"linear\"'",
       2, {"key 'run.method'", "run.source_pulse"}},
      {"source_empty_row", R + "--set 'run.source=\"row\"' --set run.source_row=1e6", 2,
       {"key 'run.source_row'", "no mobile grain"}},
      // The wave field keys: one only a recording run reads, set anyway; bins narrower than a grain's
      // radius; a method with no transient.
      {"wave_until_without_every", R + "--set probes.wave_until=1e-5", 2, {"key 'probes.wave_until'", "wave_every"}},
      {"wave_bins_without_every", R + "--set probes.wave_bins=8", 2, {"key 'probes.wave_bins'", "wave_every"}},
      {"wave_bins_too_many", R + "--set probes.wave_every=4 --set probes.wave_bins=100000", 2,
       {"key 'probes.wave_bins'", "smallest grain radius"}},
      {"wave_every_static", R + "--set probes.wave_every=4 --set 'run.method=\"static\"'", 2,
       {"key 'probes.wave_every'", "no transient"}},
      {"wave_every_negative", R + "--set probes.wave_every=-1", 2, {"key 'probes.wave_every'", ">= 0"}},
      {"green_row_source", "green {s} --set 'run.source=\"row\"' --out {d}/out --quiet", 2, {"run.source", "Green function"}},
      {"force_1e300_mean", R + "--set run.force_amplitude=1e300", 2, {"run.force_amplitude", "<= 1000"}},
      {"target_error_nan", R + "--target-error nan", 2, {"--target-error", "finite"}},
      // preparations that would freeze every grain, blame the wrong key, or run long to fail
      {"wall_thickness_huge", P + "--set packing.wall_thickness=1e300", 2, {"packing.wall_thickness", "every grain"}},
      {"aspect_huge", P + "--set packing.aspect=1e300", 2, {"key 'packing.aspect'"}, {}, false,
       {"key 'packing.n_grains'"}},
      {"radii_ratio", P + "--set packing.radius_large=1 --set packing.radius_small=9e-5", 2,
       {"key 'packing.radius_large'", "10 x"}},
      {"lammps_unknown_type", P + "--from {g}/type7.data", 2, {"type7.data:11:", "atom type 7"}},
      {"lammps_duplicate_id", P + "--from {g}/dup_id.data", 2, {"dup_id.data:1", "atom id 1 also on line"}},
      {"lammps_empty_atoms", P + "--from {g}/no_atoms.data", 2, {"no_atoms.data", "holds 0"}},
      {"csv_one_grain", P + "--from {g}/one.csv", 2, {"one.csv", "no force-bearing contact"}},
      {"set_newline", P + "--set 'packing.pressure=2e3\npacking.n_grains=9'", 2, {"--set", "line break"}},
      // --out: links that lead nowhere, and a folder that cannot be made (4, as a failed write)
      {"out_dangling_link", "prepare {s} --out {g}/dangling --quiet", 2, {"--out", "does not exist"}},
      {"out_link_loop", "prepare {s} --out {g}/loop1 --quiet", 2, {"--out", "loop of symbolic links"}},
      {"out_not_permitted", "prepare {s} --out /sys/granwave_out --quiet", 4, {"--out", "cannot create the folder"}},
      {"paper_estimate_out_file", "paper --estimate --out {g}/notes.txt", 2, {"--out", "not a folder"}},
      {"export_over_its_input", "export {d}/out/run.h5 --format csv --out {d}/out/run.h5 --force", 2,
       {"--out", "input file"}, {"out/run.h5"}, true},
      // analyze, render, figures, elastic, green, info
      // a chunk zeroed with its checksum (HDF5 accepts it) where the values cannot be all zero
      {"packing_zeroed_x_chunk", P + "--from {g}/zero_x.h5", 2, {"zero_x.h5", "/grains/x", "zero"}},
      {"run_zeroed_x_chunk", "run {s} --packing {g}/zero_x.h5 --out {d}/out --quiet", 2,
       {"zero_x.h5", "/grains/x", "zero"}},
      {"analyze_zeroed_reference_x", "analyze {g}/zero_ref_x.h5 --out {d}/out --quiet", 2,
       {"zero_ref_x.h5", "/reference/x", "zero"}},
      {"analyze_zeroed_reference_fn", "analyze {g}/zero_ref_fn.h5 --out {d}/out --quiet", 2,
       {"zero_ref_fn.h5", "/reference/fn", "zero"}},
      {"render_zeroed_reference_x", "render {g}/zero_ref_x.h5 --out {d}/out --quiet", 2, {"zero_ref_x.h5", "/reference/x"}},
      {"render_zeroed_x_chunk", "render {g}/zero_x.h5 --out {d}/out --quiet", 2, {"zero_x.h5", "/grains/x"}},
      {"export_zeroed_reference_x", "export {g}/zero_ref_x.h5 --format csv --out {d}/out/r.csv", 2, {"zero_ref_x.h5", "/reference/x"}},
      // a dataset the command does not otherwise read: its checksum is still verified
      {"analyze_damaged_unread_dft", "analyze {g}/flip_dft.h5 --out {d}/out --quiet", 2, {"flip_dft.h5", "/static/dft"}},
      {"render_damaged_unread_dft", "render {g}/flip_dft.h5 --out {d}/out --quiet", 2, {"flip_dft.h5", "/static/dft"}},
      // figures: a one-line refusal naming the file, never a Python traceback
      {"figures_damaged_run", "figures {g}/flip_sigma_yy.h5 --out {d}/out", 2, {"granwave: error:", "flip_sigma_yy.h5",
       "/static/sigma_yy"}, {}, false, {"Traceback"}},
      {"figures_zeroed_reference", "figures {g}/zero_ref_x.h5 --out {d}/out", 2, {"zero_ref_x.h5", "/reference/x"},
       {}, false, {"Traceback"}},
      {"analyze_packing", "analyze {g}/packing.h5 --out {d}/out --quiet", 2, {"packing.h5"}},
      {"analyze_garbage", "analyze {g}/garbage.h5 --out {d}/out --quiet", 2, {"garbage.h5"}},
      {"analyze_truncated", "analyze {g}/trunc.h5 --out {d}/out --quiet", 2, {"trunc.h5"}},
      {"analyze_missing", "analyze {d}/none.h5 --out {d}/out --quiet", 2, {"none.h5"}},
      {"analyze_nu_half", "analyze {g}/run.h5 --out {d}/out --quiet --set analysis.elastic_nu=0.5", 2,
       {"analysis.elastic_nu", "< 0.5"}},
      {"analyze_unknown_set", "analyze {g}/run.h5 --out {d}/out --quiet --set bogus.key=1", 2, {"bogus.key"}},
      {"analyze_out_is_a_file", "analyze {g}/run.h5 --out {g}/notes.txt --quiet", 2, {"notes.txt", "Not a directory"}},
      {"render_frames_on_packing", "render {g}/packing.h5 --frames --out {d}/out --quiet", 2, {"--frames", "packing.h5"}},
      {"render_missing", "render {d}/none.h5 --out {d}/out --quiet", 2, {"none.h5"}},
      {"render_size", "render {g}/run.h5 --out {d}/out --quiet --size 5x5", 2, {"--size"}},
      {"render_fps", "render {g}/run.h5 --out {d}/out --quiet --fps 0", 2, {"--fps"}},
      {"render_field", "render {g}/run.h5 --out {d}/out --quiet --field bogus", 2, {"--field", "bogus"}},
      {"render_garbage", "render {g}/garbage.h5 --out {d}/out --quiet", 2, {"garbage.h5"}},
      {"render_threads", "render {g}/run.h5 --out {d}/out --quiet --threads -1", 2, {"--threads"}},
      {"figures_missing", "figures {d}/none.h5 --out {d}/out", 2, {"none.h5"}},
      {"figures_garbage", "figures {g}/garbage.h5 --out {d}/out", 2, {"garbage.h5"}},
      {"figures_no_python", "figures {g}/run.h5 --out {d}/out --python {d}/no_python", 2,
       {"granwave: error:", "no_python", "apt-get install python3-matplotlib"}},
      {"figures_no_matplotlib", "figures {g}/run.h5 --out {d}/out --python {g}/bare_python", 2,
       {"granwave: error:", "module", "bare_python"}},
      {"analyze_threads", "analyze {g}/run.h5 --out {d}/out --quiet --threads -1", 2, {"granwave: error:", "--threads"}},
      {"elastic_nu", "elastic --problem layer --height 10 --width 20 --nu 0.7 --out {d}/out", 2, {"--nu"}},
      {"elastic_out_is_a_file", "elastic --problem layer --height 10 --width 20 --out {g}/notes.txt", 2,
       {"--out", "notes.txt"}},
      {"elastic_height", "elastic --problem layer --height -1 --width 20 --out {d}/out", 2, {"--height"}},
      // grids whose size is known up front: 1e6 grew to GB, 1e300 overflowed the depths, the
      // others ended in std::bad_alloc
      {"elastic_height_1e6", "elastic --problem layer --height 1e6 --width 20 --out {d}/out", 2,
       {"--height", "grid points", "GB"}},
      {"elastic_height_1e300", "elastic --problem layer --height 1e300 --width 20 --out {d}/out", 2,
       {"--height", "integer depths"}},
      {"elastic_width_1e300", "elastic --problem layer --height 10 --width 1e300 --out {d}/out", 2,
       {"--width", "points in x"}},
      {"elastic_step_1e-9", "elastic --problem layer --height 10 --width 20 --step 1e-9 --out {d}/out", 2,
       {"--step", "points in x"}},
      {"elastic_out_dangling_link", "elastic --problem layer --height 10 --width 20 --out {g}/dangling", 2,
       {"--out", "does not exist"}},
      {"green_realizations", "green {s} --realizations -1 --out {d}/out --quiet", 2, {"--realizations", "100000"}},
      {"info_garbage", "info {g}/garbage.h5", 2, {"garbage.h5"}},
      {"info_other_h5", "info {g}/other.h5", 2, {"other.h5", "not one of granwave's"}},
      {"render_set_run_key", "render {g}/run.h5 --out {d}/out --quiet --set run.friction=0.1", 2,
       {"run.friction", "render reads only"}},
      {"analyze_set_packing_key", "analyze {g}/run.h5 --out {d}/out --quiet --set packing.pressure=1", 2,
       {"packing.pressure", "analyze reads only"}},
      {"info_set_on_a_file", "info {g}/packing.h5 --set packing.pressure=1", 2, {"--set", "packing.h5"}},
      {"info_unknown_set", "info {s} --set packing.bogus=1", 2, {"packing.bogus"}},
      {"unknown_command", "bogus {s}", 2, {"'bogus'", "prepare"}},
      {"unknown_flag", P + "--no-such-flag", 2, {"granwave: error:", "--no-such-flag", "granwave prepare --help"}},
  };
}

TEST(BadInputCli, EveryCaseExitsWithItsCodeNamesTheCauseAndWritesNothing) {
  const Inputs in = make_inputs();
  ASSERT_GE(in.rattler, 0) << "the tiny packing has no mobile rattler";
  ASSERT_GE(in.wall, 0);
  const std::string notes = slurp(in.g / "notes.txt");
  const std::string good_run = slurp(in.g / "run.h5");
  const auto cases = table(in);
  EXPECT_GE(cases.size(), 40u);
  for (const Case& c : cases) {
    SCOPED_TRACE("case " + c.name + ": granwave " + c.args);
    const fs::path d = granwave::test::fresh_dir("bad_input", "case_" + c.name);
    if (c.keep_earlier) {
      fs::create_directories(d / "out");
      fs::copy_file(in.g / "run.h5", d / "out" / "run.h5");
    }
    std::string args = replace_all(c.args, "{s}", (in.g / "tiny.toml").string());
    args = replace_all(replace_all(args, "{d}", d.string()), "{g}", in.g.string());
    const Result r = run(d, in.g / "logs", args);
    EXPECT_EQ(r.code, c.code) << r.err;
    for (const auto& s : c.says) EXPECT_NE(r.err.find(s), std::string::npos) << "no '" << s << "' in:\n" << r.err;
    for (const auto& s : c.never) EXPECT_EQ(r.err.find(s), std::string::npos) << "'" << s << "' in:\n" << r.err;
    for (const auto& f : files_under(d))
      EXPECT_NE(std::find(c.allowed.begin(), c.allowed.end(), f), c.allowed.end()) << "wrote " << f;
    if (c.keep_earlier) {
      EXPECT_TRUE(slurp(d / "out" / "run.h5") == good_run) << "the earlier run.h5 changed";
    }
  }
  EXPECT_EQ(slurp(in.g / "notes.txt"), notes);  // --out on a file left it alone
  EXPECT_FALSE(fs::exists(in.g / "nowhere"));    // nor made the target of a dangling link
}

// Legal but suspicious inputs go on with a warning on stderr that names the file and the figure.
TEST(BadInputCli, WarnsOnAnEmptySceneAndOnOverlapsPastHertz) {
  const fs::path d = granwave::test::fresh_dir("bad_input", "warnings");
  write(d / "tiny.toml", kScene);
  write(d / "empty.toml", "# nothing set\n");
  Result r = run(d, d, "info empty.toml");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: empty.toml: the scene file sets no key"), std::string::npos) << r.err;
  r = run(d, d, "info tiny.toml");
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  // p = 1e5 N/m: w/R ~ 0.06 (w/R grows as p^(2/3); 0.005 at the default 2e3 N/m), past 0.05.
  r = run(d, d, "prepare tiny.toml --out hp --quiet --set packing.pressure=1e5");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: hp/packing.h5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("w/R = 0.0"), std::string::npos) << r.err;
  r = run(d, d, "run tiny.toml --packing hp/packing.h5 --out hp --quiet --set 'run.method=\"static\"'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: hp/packing.h5: <f>"), std::string::npos) << r.err;
  r = run(d, d, "prepare tiny.toml --out lp --quiet");
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

}  // namespace
