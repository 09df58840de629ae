#include "case.hpp"

#include <cctype>

namespace dynstab::app {

namespace {
// Sections that later stages will own; until they exist a case may not set them, so a
// user never believes a parameter took effect when nothing read it.
void reject_unbuilt(const CaseFile& f, std::string_view section, std::string_view stage) {
  if (f.section(section).present())
    throw InputError(f.file() + ": section [" + std::string(section) + "] is read by the " +
                     std::string(stage) + " stage, which this version of dynstab does not have yet");
}
}  // namespace

Case load_case(const std::filesystem::path& path, const std::filesystem::path& out_override) {
  Case c{CaseFile::load(path), {}, {}, {}, {}};
  c.file.check_sections({"case", "geometry", "mesh", "flow", "solver", "motion", "derive", "sweep"});

  Section meta = c.file.section("case");
  c.name = meta.string("name", path.stem().string());
  for (char ch : c.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      meta.fail("name", "a name of letters, digits, '_', '-' or '.' (it names the output folder)");
  c.description = meta.string("description", "");
  meta.finish();

  c.geometry = geometry::GeometryConfig::from_section(c.file.section("geometry"));

  reject_unbuilt(c.file, "mesh", "mesh");
  reject_unbuilt(c.file, "flow", "solve");
  reject_unbuilt(c.file, "solver", "solve");
  reject_unbuilt(c.file, "motion", "solve");
  reject_unbuilt(c.file, "derive", "derive");
  reject_unbuilt(c.file, "sweep", "run");

  c.out_dir = out_override.empty() ? std::filesystem::path("runs") / c.name : out_override;
  return c;
}

}  // namespace dynstab::app
