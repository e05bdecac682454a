// granwave render: pictures of a packing.h5 or run.h5 — force chains, force changes, static
// response fields — and, with --frames, one picture per stored snapshot (the film of the wave).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "cli/commands.h"
#include "cli/common.h"
#include "core/process.h"
#include "core/progress.h"
#include "run/scene.h"
#include "analysis/options.h"
#include "analysis/run_data.h"
#include "analysis/statics.h"
#include "io/folder_lock.h"
#include "io/granwave_file.h"
#include "io/result_set.h"
#include "io/text_file.h"
#include "render/colormap.h"
#include "render/field_map.h"
#include "render/force_chains.h"
#include "render/png_io.h"
#include "render/run_reader.h"
#include "render/ticks.h"
#include "core/errors.h"
#include "core/interrupt.h"

namespace granwave::cli {

namespace fs = std::filesystem;
using namespace granwave::render;

namespace {

struct RenderOptions {
  CommonOptions common;  // input, --set (render.* keys), --out, --threads, --quiet
  bool frames = false;
  bool movie = false;
  std::string field;  // empty: all three static components, σ_yy for the frames
  std::string size;   // "WxH"; empty: the scene's render.width × render.height
  double fps = 25.0;
  bool grains = false;  // the reference grains and chains under the fields
};

struct Size {
  int width = 0, height = 0;
};

// "1024x1024" → {1024, 1024}; the limits are those of the scene keys render.width/height.
Size parse_size(const std::string& text) {
  auto bad = [&] {
    return InputError("--size '" + text + "': expected WIDTHxHEIGHT in pixels, each from 16 to 16384 (e.g. 1024x1024)");
  };
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) throw bad();
  Size s;
  for (auto [part, out] : {std::pair{text.substr(0, x), &s.width}, std::pair{text.substr(x + 1), &s.height}}) {
    if (part.find_first_not_of("0123456789") != std::string::npos || part.size() > 6) throw bad();
    *out = std::stoi(part);
    if (*out < 16 || *out > 16384) throw bad();
  }
  return s;
}

// Render settings: the scene stored in the file (so a run is drawn as its scene says), with
// --set applied on top. A stored scene this version cannot read falls back to the defaults.
RenderSpec render_settings(const std::string& stored_scene, const std::string& origin,
                           const std::vector<std::string>& sets, std::vector<std::string>& notes) {
  check_set_sections(sets, {"render"}, "render");
  if (!stored_scene.empty()) {
    try {
      return parse_scene(stored_scene, origin + " (stored scene)", sets).render;
    } catch (const InputError& e) {
      notes.push_back(std::string("the stored scene is not readable here (") + e.what() + "); render defaults used");
    }
  }
  return parse_scene("", "--set", sets).render;  // a bad --set is the user's error: let it through
}

// What the analysis reads from a run besides the series: the force, l, the walls and the probes.
// With it the fields are drawn as the analysis states them (σ·l/f, wall rows masked); without
// (an interrupted run has no /static) they stay in N/m and unmasked.
struct RunGeometry {
  double per_unit = 1.0;          // [m/N] l/|f|: σ [N/m] × per_unit = σ·l/f [1]
  double fx = 0.0, fy = -1.0;     // [N] the point force
  double cell = 0.0;              // [m] l
  analysis::Geometry body;        // the walls, in l relative to the force
  double margin = 0.0;            // [l] analysis::inside_body's wall margin
  std::vector<double> probe_x, probe_y;                     // [l] relative to the force
};

std::optional<RunGeometry> run_geometry(const std::string& path, std::string& why_not) {
  try {
    const analysis::RunData d = analysis::read_run(path);
    RunGeometry g;
    g.per_unit = d.info.cell / d.info.force();
    g.fx = d.info.force_x;
    g.fy = d.info.force_y;
    g.cell = d.info.cell;
    g.body = analysis::geometry_of(d.info, AnalysisSpec{}.elastic_nu);  // only its walls are used
    g.margin = analysis::AnalysisOptions{}.wall_margin;
    g.probe_x = d.probe_x;
    g.probe_y = d.probe_y;
    if (!(g.per_unit > 0) || !std::isfinite(g.per_unit)) throw InputError("the point force is zero");
    return g;
  } catch (const InputError& e) {
    why_not = e.what();
    return std::nullopt;
  }
}

// The field of `values` [N/m] on the run's grid, per unit force with the wall rows masked (the
// rows the analysis leaves out, analysis::inside_body).
CellField run_field(const ResponseGrid& grid, std::vector<double> values, const std::optional<RunGeometry>& g) {
  CellField f = grid.field(std::move(values));
  if (!g) return f;
  for (double& v : f.values) v *= g->per_unit;
  f.masked.assign(f.values.size(), 0);
  for (int iy = 0; iy < f.ny; ++iy) {
    if (!analysis::inside_body(grid.iy_min + iy, g->body, g->margin))
      std::fill_n(f.masked.begin() + static_cast<std::ptrdiff_t>(iy) * f.nx, f.nx, std::uint8_t{1});
  }
  return f;
}

// Axes in mm from the loaded grain (a run) or from the box corner (a packing), with a scale bar;
// on a run also the force arrow and the probe cells.
Marks picture_marks(double origin_x, double origin_y, const std::optional<RunGeometry>& g, bool probes) {
  Marks m;
  m.axes = AxisScale{origin_x, origin_y, 1e-3, "mm"};
  m.scale_bar = true;
  if (g) {
    const double f = std::hypot(g->fx, g->fy);
    m.force = ForceArrow{origin_x, origin_y, g->fx, g->fy, "f = " + with_minus_sign(format_compact(f, f * 5e-3)) + " N"};
    if (probes)
      for (std::size_t p = 0; p < g->probe_x.size(); ++p) {
        const double cx = origin_x + g->probe_x[p] * g->cell, cy = origin_y + g->probe_y[p] * g->cell;
        m.cells.push_back(WorldRect{cx - g->cell / 2, cy - g->cell / 2, cx + g->cell / 2, cy + g->cell / 2});
      }
  }
  return m;
}

std::string field_title(StressComponent c, bool per_unit) {
  return per_unit ? component_symbol(c) + "\xC2\xB7l/f, response per unit force [1]" : component_title(c);
}

// Front level: this fraction of the film's colour range.
constexpr double front_fraction = 0.1;

// Drawing can only fail on a too small image (layout) once the data are read: say so.
template <class Draw>
Image draw_checked(const Size& size, Draw&& draw) {
  try {
    return draw();
  } catch (const std::invalid_argument& e) {
    throw InputError("--size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                     " is too small for the picture: " + e.what());
  }
}

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the folder: " + ec.message());
}

// Frame numbers with five digits (a film of up to 100 000 frames sorts by name).
std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05zu.png", k);
  return buf;
}

// Decimals of the µs time stamp: enough to tell consecutive snapshots apart.
int time_decimals(const std::vector<double>& times) {
  double step = HUGE_VAL;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (times[k] > times[k - 1]) step = std::min(step, (times[k] - times[k - 1]) * 1e6);
  if (!std::isfinite(step)) return 2;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
}

// The robust fixed scale of a film: the percentile of |value| over every frame. Above 2^24
// values a deterministic regular subsample is used (the percentile barely moves; memory does).
double film_range(const RunReader& run, StressComponent c, double percentile, const std::optional<RunGeometry>& g,
                  std::size_t* sampled) {
  const std::size_t frames = run.snapshot_count(), cells = run.grid().size();
  const std::size_t budget = std::size_t{1} << 24;
  const std::size_t total = frames * cells;
  const std::size_t stride = std::max<std::size_t>(1, (total + budget - 1) / budget);
  std::vector<double> sample, row;
  sample.reserve(std::min(total, budget) + 1);
  std::size_t index = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    throw_if_interrupted();
    run.read_snapshot_values(k, c, row);
    const CellField f = run_field(run.grid(), std::move(row), g);
    for (std::size_t i = 0; i < f.values.size(); ++i) {
      if (index++ % stride == 0 && std::isfinite(f.values[i]) && !f.is_masked(i)) sample.push_back(f.values[i]);
    }
    row = f.values;
  }
  *sampled = sample.size();
  return symmetric_range(sample, percentile);
}

// frame_NNNNN.png left by an earlier, longer film: superseded by this one, so the folder holds
// this film only once it is committed.
int supersede_stale_frames(const fs::path& dir, std::size_t frames, io::ResultSet& set) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    unsigned long k = 0;
    char tail[8] = {0};
    if (name.size() == 15 && std::sscanf(name.c_str(), "frame_%5lu.%3s", &k, tail) == 2 && std::string(tail) == "png" &&
        k >= frames) {
      set.supersede(entry.path().string());
      ++removed;
    }
  }
  return removed;
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    auto end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const fs::path candidate =
        fs::path(dirs.substr(start, end - start).empty() ? "." : dirs.substr(start, end - start)) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate.string();
    start = end + 1;
  }
  return {};
}


// PNG encoding is about 60 % of a frame's cost (libpng filters + zlib), so frames are encoded
// on worker threads while the main thread, which owns the OSMesa context, draws the next one.
// Each frame goes to its own file, so the bytes do not depend on the threads.
class PngWriters {
 public:
  /// `threads` encoders; 0 encodes in push() itself.
  PngWriters(int threads, std::size_t queue_limit) : limit_(std::max<std::size_t>(1, queue_limit)) {
    for (int k = 0; k < threads; ++k) workers_.emplace_back([this] { work(); });
  }
  ~PngWriters() {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (!finished_) queue_.clear();  // unwinding (error, interrupt): drop what is not written yet
      closing_ = true;
    }
    ready_.notify_all();
    for (auto& t : workers_) t.join();
  }
  PngWriters(const PngWriters&) = delete;
  PngWriters& operator=(const PngWriters&) = delete;

  /// Queues one picture; waits while the queue is full. Rethrows a worker's failure.
  void push(std::string path, Image image) {
    if (workers_.empty()) return write_png(path, image);
    std::unique_lock<std::mutex> lock(m_);
    space_.wait(lock, [&] { return queue_.size() < limit_ || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.emplace_back(std::move(path), std::move(image));
    ready_.notify_one();
  }
  /// Waits until every queued picture is written. Rethrows a worker's failure.
  void finish() {
    std::unique_lock<std::mutex> lock(m_);
    finished_ = true;
    space_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || error_; });
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void work() {
    for (;;) {
      std::pair<std::string, Image> job;
      {
        std::unique_lock<std::mutex> lock(m_);
        ready_.wait(lock, [&] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
        ++busy_;
      }
      space_.notify_all();
      std::exception_ptr failure;
      try {
        write_png(job.first, job.second);
      } catch (...) {
        failure = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(m_);
        --busy_;
        if (failure && !error_) error_ = failure;
      }
      space_.notify_all();
    }
  }

  std::size_t limit_;
  std::mutex m_;
  std::condition_variable ready_, space_;
  std::deque<std::pair<std::string, Image>> queue_;
  int busy_ = 0;
  bool closing_ = false, finished_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> workers_;
};

struct Written {
  std::vector<std::string> pictures;
  std::string frames_first, frames_last;
  std::size_t frames = 0;
  std::string movie;
};

/// Writes one picture into the result set and lists it.
using SavePicture = std::function<void(const fs::path&, const Image&)>;

// The final perturbation on the contacts (the δf detail of Fig. 3b).
void draw_force_changes_picture(const RunReader& run, const Packing2D& packing, const std::optional<RunGeometry>& geometry,
                                double percentile, const Size& size, const fs::path& pictures, const SavePicture& save) {
  ChangeStyle style;
  style.percentile = percentile;
  style.forced_grain = run.force_grain();
  if (style.forced_grain && *style.forced_grain >= packing.x.size()) style.forced_grain.reset();
  style.header = "final contact force change after the point force";
  style.marks = picture_marks(run.grid().origin_x, run.grid().origin_y, geometry, false);
  auto changes = run.force_changes();
  if (geometry) {
    // Per unit force, as the fields are σ·l/f: δf_n/f is the fraction of the point force.
    const double f = std::hypot(geometry->fx, geometry->fy);
    for (ContactChange& c : changes) c.dfn /= f;
    style.symbol = "\xCE\xB4" "f_{n}/f";
    style.title = "force change " + style.symbol;
    style.unit = "";
  }
  save(pictures / "force_changes.png",
       draw_checked(size, [&] { return draw_force_changes(packing, changes, style, size.width, size.height); }));
}

// The static response field (Fig. 3b), each component on its own robust symmetric scale.
void draw_static_pictures(const RunReader& run, const Packing2D& packing, const std::vector<StressComponent>& components,
                          bool grains, const std::optional<RunGeometry>& geometry, double percentile, const Size& size,
                          const fs::path& pictures, const SavePicture& save) {
  for (auto c : components) {
    FieldStyle style;
    style.percentile = percentile;
    style.title = field_title(c, geometry.has_value());
    style.units = geometry ? "" : "N/m";
    style.header = "static response " + component_symbol(c) + ", cells of l = " +
                   format_compact(run.grid().cell * 1e3, 1e-6) + " mm" +
                   (geometry ? ", grey rows: walls (not measured), squares: probes" : "");
    style.marks = picture_marks(run.grid().origin_x, run.grid().origin_y, geometry, true);
    if (grains) style.underlay = &packing;
    const CellField field = run_field(run.grid(), run.static_field(c).values, geometry);
    save(pictures / ("static_" + std::string(component_name(c)) + ".png"),
         draw_checked(size, [&] { return draw_field(field, style, size.width, size.height); }));
  }
}

// One picture per stored snapshot into <dir>/frames, on one fixed colour scale for the film.
void draw_film(const RunReader& run, const Packing2D& packing, const RenderOptions& o, StressComponent film_component,
               const std::optional<RunGeometry>& geometry, double percentile, const Size& size, const fs::path& dir,
               io::ResultSet& set, Progress& log, Written& written) {
  const fs::path frames_dir = dir / "frames";
  make_dir(frames_dir);
  const std::size_t frames = run.snapshot_count();
  const int removed = supersede_stale_frames(frames_dir, frames, set);
  if (removed) log.note("removing " + std::to_string(removed) + " frames left by a longer earlier film");
  std::size_t sampled = 0;
  double range = film_range(run, film_component, percentile, geometry, &sampled);
  std::string scale_note;
  if (!(range > 0)) {
    range = 1.0;
    scale_note = " (every value is zero)";
  }
  FieldStyle style;
  style.range = range;
  style.title = field_title(film_component, geometry.has_value());
  const std::string unit = geometry ? "" : " N/m";
  style.caption = "scale: fixed symmetric \xC2\xB1" + format_compact(range, range * 5e-3) + unit + ", " +
                  format_compact(percentile, 1e-3) + "th percentile of |value| over all " + std::to_string(frames) +
                  " frames" + scale_note + "; circle: front (|value| \xE2\x89\xA5 " +
                  format_compact(front_fraction * range, range * 5e-4) + unit + ")";
  style.marks = picture_marks(run.grid().origin_x, run.grid().origin_y, geometry, true);
  if (o.grains) style.underlay = &packing;
  const auto& times = run.snapshot_times();
  const int decimals = time_decimals(times);
  Progress bar("frames", !o.common.quiet);
  const auto start = std::chrono::steady_clock::now();
  // Encoders: the threads allowed but the drawing one (one thread: it encodes too), at least one
  // when there are several cores.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int threads = o.common.threads > 0 ? o.common.threads : static_cast<int>(cores);
  PngWriters writers(threads <= 1 ? 0 : threads - 1, 2 * static_cast<std::size_t>(threads));
  std::vector<double> values;
  for (std::size_t k = 0; k < frames; ++k) {
    throw_if_interrupted();
    run.read_snapshot_values(k, film_component, values);
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "t = %.*f \xC2\xB5s", decimals, times[k] * 1e6);
    const CellField field = run_field(run.grid(), values, geometry);
    style.marks.front_radius = front_radius(field, run.grid().origin_x, run.grid().origin_y, front_fraction * range);
    const std::string front = style.marks.front_radius
                                  ? "front " + format_compact(*style.marks.front_radius * 1e3, 5e-3) + " mm from the force"
                                  : "no front yet";
    style.header = std::string(stamp) + "   " + front + "   frame " + std::to_string(k + 1) + "/" + std::to_string(frames);
    Image image = draw_checked(size, [&] { return draw_field(field, style, size.width, size.height); });
    writers.push(set.stage((frames_dir / frame_name(k)).string()), std::move(image));
    bar.update(static_cast<double>(k + 1) / static_cast<double>(frames),
               "frame " + std::to_string(k + 1) + "/" + std::to_string(frames) + ", " + stamp);
  }
  writers.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char rate[160];
  std::snprintf(rate, sizeof rate, "%zu frames of %dx%d in %.2f s: %.1f frames/s", frames, size.width, size.height,
                seconds, seconds > 0 ? static_cast<double>(frames) / seconds : 0.0);
  bar.finish();
  std::printf("frames          %s (colour scale \xC2\xB1%s%s from %zu values)\n", rate,
              format_compact(range, range * 5e-3).c_str(), geometry ? " (\xCF\x83\xC2\xB7l/f)" : " N/m", sampled);
  written.frames = frames;
  written.frames_first = (frames_dir / frame_name(0)).string();
  written.frames_last = (frames_dir / frame_name(frames - 1)).string();
}

// pictures/movie.mp4 from the committed frames with ffmpeg, if it is installed.
void make_movie(const fs::path& dir, const fs::path& pictures, double fps_value, Written& written) {
  const fs::path frames_dir = dir / "frames";
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    std::printf("note            ffmpeg is not installed (not on PATH): movie.mp4 not made; the frames are in %s\n",
                frames_dir.string().c_str());
    return;
  }
  // From the committed frames, into a temporary name renamed when ffmpeg succeeded.
  const std::string movie = (pictures / "movie.mp4").string(), tmp = io::temporary_name(movie);
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", fps_value);
  const int rc = run_program({ffmpeg, "-y", "-loglevel", "error", "-framerate", fps, "-i",
                              (frames_dir / "frame_%05d.png").string(), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                              "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", tmp});
  if (rc != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("ffmpeg failed (exit status " + std::to_string(rc) + ") making " + movie);
  }
  io::commit_file(tmp, movie);
  written.movie = movie;
}

void print_written(const Size& size, double percentile, const Written& written) {
  std::printf("size            %dx%d px, colour scales from the %sth percentile\n", size.width, size.height,
              format_compact(percentile, 1e-3).c_str());
  for (const auto& p : written.pictures) std::printf("wrote           %s\n", p.c_str());
  if (written.frames)
    std::printf("wrote           %s ... %s (%zu frames)\n", written.frames_first.c_str(),
                fs::path(written.frames_last).filename().c_str(), written.frames);
  if (!written.movie.empty()) std::printf("wrote           %s\n", written.movie.c_str());
}

void run_render(const RenderOptions& o) {
  // Flags first, so a bad flag is reported before any work.
  const bool all_components = o.field.empty();
  const StressComponent film_component = all_components ? StressComponent::yy : parse_component(o.field);
  std::optional<Size> size_flag;
  if (!o.size.empty()) size_flag = parse_size(o.size);
  if (!(o.fps > 0) || !std::isfinite(o.fps)) throw InputError("--fps must be a positive number of frames per second");
  const bool want_frames = o.frames || o.movie;

  const std::string& input = o.common.input;
  const fs::path dir = o.common.out.empty()
                           ? (fs::path(input).parent_path().empty() ? fs::path(".") : fs::path(input).parent_path())
                           : fs::path(o.common.out);
  make_dir(dir);
  lock_folder_for_process(dir.string(), "render");
  // Every picture and frame is one result set: all replace the earlier ones together, or none does.
  io::ResultSet set(dir.string());
  const FileKind kind = detect_file_kind(input);
  std::vector<std::string> notes;
  // Every dataset once, those not drawn too: a damaged file is refused, not half drawn.
  notes.push_back("checksums of all " + std::to_string(io::verify_checksums(input)) + " datasets of " +
                  input + " verified");

  std::optional<RunReader> run;
  std::string scene_text;
  if (kind == FileKind::run) {
    run.emplace(input);
    scene_text = run->scene_text();
    const std::string status = run->status();
    if (!status.empty() && status != "complete")
      notes.push_back("run status is '" + status + "': drawing what the file holds");
    if (want_frames && run->snapshot_count() == 0)
      throw InputError(input +
                       ": no snapshots stored, so no frames to draw (run again with --set probes.snapshot_every=N)");
  } else {
    if (want_frames)
      throw InputError(input + ": --frames and --movie need a run.h5 with snapshots; this is a packing.h5");
    scene_text = io::read_provenance(input).scene_text.value_or("");
  }
  const RenderSpec settings = render_settings(scene_text, input, o.common.sets, notes);
  const Size size = size_flag ? *size_flag : Size{settings.width, settings.height};
  const double percentile = settings.percentile;

  const fs::path pictures = dir / "pictures";
  make_dir(pictures);
  Progress log("render", !o.common.quiet);
  std::optional<RunGeometry> geometry;
  if (run) {
    std::string why_not;
    geometry = run_geometry(input, why_not);
    if (!geometry)
      notes.push_back("fields in N/m, wall rows and probes not marked: the analysis cannot read the run (" + why_not +
                      ")");
  }
  for (const auto& n : notes) log.note(n);
  Written written;
  auto save = [&](const fs::path& path, const Image& image) {
    write_png(set.stage(path.string()), image);
    written.pictures.push_back(path.string());
  };

  // Force chains of the reference packing (the paper's Fig. 1).
  std::string box_note;
  const Packing2D packing = run ? run->reference(&box_note) : read_packing_picture(input);
  if (!box_note.empty() && box_note.rfind("box from /", 0) != 0) log.note(box_note);  // only when not stated
  {
    ChainStyle style;
    style.percentile = percentile;
    style.header = "reference force chains, " + std::to_string(packing.x.size()) + " grains, " +
                   std::to_string(packing.contacts.size()) + " contacts";
    style.marks = run ? picture_marks(run->grid().origin_x, run->grid().origin_y, geometry, false)
                      : picture_marks(packing.x0, packing.y0, std::nullopt, false);
    save(pictures / "force_chains.png",
         draw_checked(size, [&] { return draw_force_chains(packing, style, size.width, size.height); }));
  }

  if (run) {
    if (run->has_force_changes())
      draw_force_changes_picture(*run, packing, geometry, percentile, size, pictures, save);
    else
      log.note("no /static/dfn in " + input + ": force_changes.png skipped");
    if (run->has_static_field()) {
      std::vector<StressComponent> components{StressComponent::xx, StressComponent::yy, StressComponent::xy};
      if (!all_components) components = {film_component};
      draw_static_pictures(*run, packing, components, o.grains, geometry, percentile, size, pictures, save);
    } else {
      log.note("no /static field in " + input + ": static_*.png skipped");
    }
  }

  if (want_frames) draw_film(*run, packing, o, film_component, geometry, percentile, size, dir, set, log, written);
  set.commit();
  if (o.movie) make_movie(dir, pictures, o.fps, written);
  print_written(size, percentile, written);
}

}  // namespace

void register_render(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand(
      "render",
      "Draw a packing.h5 or run.h5 as PNG into <out>/pictures/: force_chains.png (reference packing); from a "
      "run.h5 also force_changes.png (final contact force changes, diverging map) and static_sigma_*.png (the "
      "static response field). --frames draws every stored snapshot into <out>/frames/ on one fixed colour "
      "scale. Works without a display (Mesa's software OpenGL: OSMesa or EGL).");
  cmd->add_option("input", opts->common.input, "run.h5 or packing.h5")->required();
  cmd->add_flag("--frames", opts->frames,
                "one PNG per stored snapshot, frames/frame_00000.png ..., with a time stamp [us] and one symmetric "
                "colour scale for the whole film (render.percentile of |value| over all frames)");
  cmd->add_option("--field", opts->field,
                  "stress component: sigma_yy, sigma_xx or sigma_xy (static pictures: only this one, default all "
                  "three; frames: default sigma_yy)");
  cmd->add_option("--size", opts->size,
                  "picture size WIDTHxHEIGHT [px] (default: the scene's render.width x "
                  "render.height, 1024x1024)");
  cmd->add_flag("--movie", opts->movie, "also encode the frames to pictures/movie.mp4 with ffmpeg (implies --frames)");
  cmd->add_flag("--grains", opts->grains,
                "draw the reference grains and force chains under the response fields (static pictures and frames)");
  cmd->add_option("--fps", opts->fps, "frames per second of the movie")->capture_default_str();
  cmd->add_option("--set", opts->common.sets,
                  "override a render key of the stored scene, e.g. --set render.percentile=95 (repeatable)");
  cmd->add_option("--out", opts->common.out, "output folder (default: the input file's folder)");
  cmd->add_option("--threads", opts->common.threads,
                  "threads for the frames: one draws, the others encode PNG (default: all cores)")
      ->check(thread_count());
  cmd->add_flag("--quiet", opts->common.quiet, "no progress bar or notes");
  cmd->footer(
      "Keys read: render.width, render.height [px], render.percentile [%] (from the scene stored in the "
      "file, then --set).");
  cmd->callback([opts] { run_render(*opts); });
}

}  // namespace granwave::cli
