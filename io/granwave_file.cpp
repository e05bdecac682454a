#include "io/granwave_file.h"

#include "io/h5.h"

namespace granwave::io {

FileKind file_kind(const std::string& path) {
  const h5::File f = h5::File::open(path);
  if (f.exists("/grains/x")) return FileKind::packing;
  if (f.exists("/reference/x")) return FileKind::run;
  if (f.exists("/statics")) return FileKind::analysis;
  return FileKind::other;
}

StoredProvenance read_provenance(const std::string& path) {
  const h5::File f = h5::File::open(path);
  StoredProvenance p;
  for (auto [name, dst] : {std::pair{"granwave_version", &p.granwave_version}, {"git_hash", &p.git_hash},
                           {"scene_name", &p.scene_name}, {"scene", &p.scene_text}, {"command", &p.command}})
    if (f.has_attr("/", name)) *dst = f.read_attr_string("/", name);
  if (f.has_attr("/", "seed")) p.seed = f.read_attr_double("/", "seed");
  return p;
}

std::vector<DatasetEntry> list_datasets(const std::string& path) {
  const h5::File f = h5::File::open(path);
  std::vector<DatasetEntry> out;
  for (const std::string& name : f.dataset_names()) {
    DatasetEntry e{name, f.shape(name), f.type_class(name), "", "", f.dimension_scales(name)};
    if (f.has_attr(name, "unit")) e.unit = f.read_attr_string(name, "unit");
    if (f.has_attr(name, "description")) e.description = f.read_attr_string(name, "description");
    out.push_back(std::move(e));
  }
  return out;
}

std::size_t verify_checksums(const std::string& path) { return h5::File::open(path).verify_all_datasets(); }

}  // namespace granwave::io
