#include "experiments/report/report_writer.hpp"

#include <filesystem>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace tagalong::report {

namespace {
#include "report_template.inc"  // kReportTemplate, generated from reports/report_template.md

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}
}  // namespace

const std::string& default_template() {
  static const std::string t = kReportTemplate;
  return t;
}

std::string render_report(const std::string& tmpl, const std::string& template_name, const ReportMeta& meta,
                          const std::vector<ReportSection>& sections) {
  if (tmpl.find("{{sections}}") == std::string::npos)
    throw InputError(template_name, "{{sections}}", "the template has no place for the sections");
  std::ostringstream inputs, body;
  for (const auto& s : sections) inputs << "- " << s.kind << ": `" << s.input << "`\n";
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const auto& s = sections[i];
    body << (i ? "\n" : "") << "## " << s.title << "\n\n_From `" << s.input << "`._\n\n" << s.markdown;
  }
  std::string out = tmpl;
  // Sections last: their text may itself contain braces.
  replace_all(out, "{{title}}", meta.title);
  replace_all(out, "{{version}}", meta.version);
  replace_all(out, "{{generated}}", meta.generated);
  replace_all(out, "{{inputs}}", inputs.str());
  replace_all(out, "{{sections}}", body.str());
  return out;
}

std::string write_report(const std::string& out_dir, const std::string& markdown,
                         const std::vector<ReportSection>& sections) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RuntimeError("cannot create " + out_dir + ": " + ec.message());
  for (const auto& s : sections)
    for (const auto& im : s.images) {
      fs::copy_file(im.source_path, fs::path(out_dir) / im.name, fs::copy_options::overwrite_existing, ec);
      if (ec) throw RuntimeError("cannot copy " + im.source_path + " to " + out_dir + ": " + ec.message());
    }
  const fs::path path = fs::path(out_dir) / "report.md";
  write_file_atomically(path.string(), markdown);
  return path.string();
}

}  // namespace tagalong::report
